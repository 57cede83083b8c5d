"""Benchmark: the 16-case Chapter 6 parameter effect study (thesis Table 6.5) on 1 and 2
local worker processes (prints only; no assertions).

The committed spec fixture_nodes/config/studies/deng2006_ch6_factorial.yaml: every one of
the 120 slot passes, 3 tool positions per pass, 4 revolutions from rest each. Target: well
under a minute on 2 cores. The ratio (1 worker / 2 workers) is measured in this process,
so machine load affects both sides; run `uptime` alongside.
"""

import os
import pathlib
import time

from fixture_nodes.model import studies as study

SPEC = (pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config' / 'studies'
        / 'deng2006_ch6_factorial.yaml')


def timed(spec, workers: int) -> tuple[float, study.StudyResult]:
    t0 = time.perf_counter()
    result = study.run_study(spec, workers=workers)
    return time.perf_counter() - t0, result


def main() -> None:
    spec = study.load_spec(SPEC)
    print(f'bench_study: {spec.name}, {len(spec.cases)} cases, passes '
          f'{spec.operation.passes}, {len(spec.operation.positions)} points per pass; '
          f'load average {os.getloadavg()[0]:.2f}')
    seconds = {}
    for workers in (1, 2):
        seconds[workers], result = timed(spec, workers)
        unstable = sum(not r.stable for r in result.results)
        print(f'  {workers} worker{"s" if workers > 1 else " "}: {seconds[workers]:6.1f} s '
              f'({seconds[workers] / len(spec.cases):.2f} s per case; {unstable} unstable)')
    print(f'  ratio 1 worker / 2 workers: {seconds[1] / seconds[2]:.2f}; load average '
          f'{os.getloadavg()[0]:.2f}')


if __name__ == '__main__':
    main()
