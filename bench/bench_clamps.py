"""Benchmark: clamp force planning per pass, both methods in one run (prints only).

Chapter 3 fixture with a 0.1 mm/tooth cut (first pass); the Chapter 7 fixture's last pass
of a 215.9 x 125 mm step (29.9 % removed), with 4 % damping and undamped; the Chapter 7
first and last passes with a quarter of the preset's cutting coefficients. PSO with seed 0.
Targets of the ray search: <= 1/10 of PSO's evaluations, objective no worse than 0.5 %,
<= 2 s per pass.
"""

import dataclasses
import os
import pathlib
import time

# One BLAS thread, set before numpy loads (as scripts/env.sh): with the default threading a
# static solve is ~30x slower on a shared machine.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load  # noqa: E402
from fixture_nodes.model.config import load_config  # noqa: E402
from fixture_nodes.model.machining import geometry as geo  # noqa: E402
from fixture_nodes.model.machining.milling import CuttingCoefficients, MillingCondition  # noqa: E402
from fixture_nodes.model.machining.toolpath import step_milling  # noqa: E402

CONFIGS = pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config'


def cases():
    """(label, config, load, damping ratio)."""
    ch3 = load_config(CONFIGS / 'deng2006_ch3.yaml')
    cond3 = MillingCondition.from_operation(ch3.operation, feed_per_tooth=1e-4)
    yield 'Ch. 3 first pass (0.1 mm/tooth)', ch3, pass_load(ch3, cond3, 1), 0.04
    ch7 = load_config(CONFIGS / 'deng2006_ch7.yaml')
    cond7 = MillingCondition.from_operation(ch7.operation)
    path = step_milling(ch7, 0.2159, 0.125, cond7.radial_depth, cond7.axial_depth)
    schedule = geo.build_schedule(ch7, path, increment=1.0)
    last = int(schedule.pass_index.max())
    yield f'Ch. 7 last pass ({last})', ch7, pass_load(ch7, cond7, last, schedule), 0.04
    yield f'Ch. 7 last pass ({last}), undamped', ch7, pass_load(ch7, cond7, last,
                                                                  schedule), 0.0
    # A quarter of the preset's coefficients (the thesis gives none): other optima, on
    # the lower bounds of two clamps (a multimodal landscape for the local phase).
    quarter = dataclasses.replace(cond7, coefficients=CuttingCoefficients(
        *(cond7.coefficients.as_array() * 0.25)))
    yield 'Ch. 7 first pass, 1/4 coefficients', ch7, pass_load(ch7, quarter, 1), 0.04
    yield f'Ch. 7 last pass ({last}), 1/4 coefficients', ch7, pass_load(
        ch7, quarter, last, schedule), 0.04


def main() -> None:
    ratios, gaps, times = [], [], []
    for label, config, load, damping in cases():
        lo = np.array([e.force_range[0] for e in config.clamps])
        hi = np.array([e.force_range[1] for e in config.clamps])
        res = {}
        for method in ('pso', 'ray'):
            problem = ClampProblem(config, load, lo, hi, damping_ratio=damping)
            t0 = time.perf_counter()
            plan = optimize_clamps(problem, method)
            res[method] = (plan, time.perf_counter() - t0)
        (p, tp), (r, tr) = res['pso'], res['ray']
        ratios.append(r.evaluations / p.evaluations)
        gaps.append(100 * (r.objective / p.objective - 1))
        times.append(tr)
        print(f'{label}: pso |F| {p.objective:.1f} N, {p.evaluations} evaluations, {tp:.2f} s;'
              f' ray |F| {r.objective:.1f} N, {r.evaluations} evaluations, {tr:.2f} s; '
              f'evaluations ratio {ratios[-1]:.2f}, objective {gaps[-1]:+.2f} %, '
              f'time ratio {tr / tp:.2f}')
    print(f'worst over {len(ratios)} passes: evaluations ratio {max(ratios):.2f} (target <= '
          f'0.1), objective {max(gaps):+.2f} % (target <= +0.5 %), ray {max(times):.2f} s '
          f'per pass (target <= 2 s)')


if __name__ == '__main__':
    main()
