"""Benchmark: the geometric model (material removal) on the full Chapter 3 operation.

Run: ``make bench``. 600 passes with 10 increments per cutting pass, reporting ms per
increment and the total; against the plain approach (subtract the sweep from the solid,
then recompute the mass properties from the whole mesh at every increment), run in the
same process on the first 40 passes and extrapolated per increment. Prints only.
"""

import pathlib
import time

import numpy as np

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.toolpath import step_milling

CH3 = pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config' / \
    'deng2006_ch3.yaml'


def plain(config, path, increment):
    """Subtract each increment's sweep, then mass properties of the whole solid."""
    pts = geo.tool_points(path.tool)
    solid = geo.initial_solid(config)
    wp = path.points
    rows = 0
    for seg in range(1, len(wp)):
        if not path.cutting[seg]:
            rows += 1
            continue
        a, b = wp[seg - 1], wp[seg]
        pieces = max(1, int(np.ceil(np.linalg.norm(b - a) / increment)))
        for k in range(1, pieces + 1):
            solid = solid - geo.tool_sweep(pts, a + (b - a) * (k - 1) / pieces,
                                           a + (b - a) * k / pieces)
            geo.Moments.of(solid)
            rows += 1
    return rows


def main() -> None:
    config = load_config(CH3)
    path = step_milling(config, 0.254, 0.150, 0.0127, 0.005)
    cut_length = float(np.linalg.norm(path.points[2] - path.points[1]))
    increment = cut_length / 10 + 1e-9                  # 10 increments per cutting pass
    t0 = time.perf_counter()
    schedule = geo.build_schedule(config, path, increment=increment)
    total = time.perf_counter() - t0
    cutting = int(np.count_nonzero(path.cutting[schedule.segment]))
    print(f'geometry, Chapter 3 operation: {int(path.pass_index.max())} passes, '
          f'{len(schedule)} rows ({cutting} cutting increments), removed '
          f'{schedule.removed_fraction[-1] * 100:.2f} %')
    print(f'  incremental (chip = solid ∩ sweep, one subtraction per pass): {total:.2f} s, '
          f'{total / len(schedule) * 1e3:.3f} ms per increment (target <= 10 s)')
    short = step_milling(config, 0.254, 0.010, 0.0127, 0.005)     # first 40 passes
    t0 = time.perf_counter()
    rows = plain(config, short, increment)
    per = (time.perf_counter() - t0) / rows
    t0 = time.perf_counter()
    inc_short = geo.build_schedule(config, short, increment=increment)
    per_inc = (time.perf_counter() - t0) / len(inc_short)
    print(f'  plain (subtract, whole-mesh mass properties), first 40 passes: '
          f'{per * 1e3:.3f} ms per increment, extrapolated to the full operation '
          f'{per * len(schedule):.1f} s; incremental on the same 40 passes '
          f'{per_inc * 1e3:.3f} ms per increment; ratio {per / per_inc:.1f} x')


if __name__ == '__main__':
    main()
