"""Benchmark: static model (eq. 3.19) solve time, conic (Clarabel) against SLSQP in the same
run, and the clamp planning pass time (ray method) with each (prints only).

Targets (issue #17): <= 5 ms cold and <= 2 ms warm for 8-12 contacts; clamp planning
<= 0.2 s per pass. Every line prints the target, the measured value, the SLSQP baseline of
the same run and the ratio: the machine is shared, the ratio is the claim. The conic solver
has no warm start (an interior point method); its "warm" time is a solve after a 2 % clamp
change, where SLSQP starts from the previous solution.
"""

import functools
import os
import pathlib
import sys
import time
from unittest import mock

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from fixture_nodes.model.config import load_config  # noqa: E402
from fixture_nodes.model.mechanics import statics  # noqa: E402
from fixture_nodes.model.mechanics.system import FixtureModel  # noqa: E402

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from bench_dynamics import CH3, twelve_contact_config  # noqa: E402

CONFIGS = pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config'


def _median(fn, reps: int) -> float:
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def solve_times() -> None:
    config = load_config(CH3)
    print('static model (eq. 3.19), median solve time [ms]: conic (Clarabel) | SLSQP '
          'baseline | ratio')
    for label, cfg in (('8 contacts (Ch. 3)', config),
                       ('12 contacts', twelve_contact_config(config))):
        base = FixtureModel(cfg, static_variant='optimum')
        for variant in statics.STATIC_VARIANTS:
            args = (base.configuration, base.law, base.clamp_mask, base.clamp_forces,
                    base.mass_state.mass * cfg.gravity, base.friction)
            kw = dict(yield_limit=base.yield_limit, variant=variant)
            try:
                first = statics.solve_static(*args, **kw, method='slsqp')
            except statics.StaticModelError as exc:
                print(f'  {label}, {variant}: no solution ({str(exc)[:60]}...)')
                continue
            moved = (*args[:3], args[3] * 1.02, *args[4:])
            row = {}
            for method in statics.METHODS:
                cold = _median(functools.partial(statics.solve_static, *args, **kw,
                                                 method=method), 30)
                warm = _median(functools.partial(statics.solve_static, *moved, **kw,
                                                 method=method, x0=first.forces), 30)
                row[method] = cold, warm
            sol = statics.solve_static(*args, **kw)
            (cc, cw), (sc, sw) = row['conic'], row['slsqp']
            print(f'  {label:<19} {variant:<13} cold {cc * 1e3:5.2f} | {sc * 1e3:6.2f} | '
                  f'{cc / sc:4.2f} (target 5 ms);  warm {cw * 1e3:5.2f} | {sw * 1e3:6.2f} | '
                  f'{cw / sw:4.2f} (target 2 ms);  solved by {sol.method}, '
                  f'{sol.iterations} iterations')


def clamp_pass_times() -> None:
    """One clamp planning pass (ray method), with the static model solved each way."""
    from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.milling import MillingCondition
    from fixture_nodes.model.machining.toolpath import step_milling
    ch3 = load_config(CONFIGS / 'deng2006_ch3.yaml')
    cond3 = MillingCondition.from_operation(ch3.operation, feed_per_tooth=1e-4)
    ch7 = load_config(CONFIGS / 'deng2006_ch7.yaml')
    cond7 = MillingCondition.from_operation(ch7.operation)
    path = step_milling(ch7, 0.2159, 0.125, cond7.radial_depth, cond7.axial_depth)
    schedule = geo.build_schedule(ch7, path, increment=1.0)
    last = int(schedule.pass_index.max())
    cases = [('Ch. 3 first pass', ch3, pass_load(ch3, cond3, 1)),
             (f'Ch. 7 last pass ({last})', ch7, pass_load(ch7, cond7, last, schedule))]
    print('clamp planning, one pass, ray method [s]: conic statics | SLSQP statics | ratio '
          '(target 0.2 s)')
    original = statics.solve_static
    # Warm-up: the first pass in a process loads numba's cached kernels and Clarabel.
    warm = ClampProblem(ch3, cases[0][2], np.array([e.force_range[0] for e in ch3.clamps]),
                        np.array([e.force_range[1] for e in ch3.clamps]), damping_ratio=0.04)
    optimize_clamps(warm, 'ray')
    for label, config, load in cases:
        lo = np.array([e.force_range[0] for e in config.clamps])
        hi = np.array([e.force_range[1] for e in config.clamps])
        took = {}
        for method in statics.METHODS:
            solve = functools.partial(original, method=method)
            with mock.patch('fixture_nodes.model.mechanics.system.solve_static', solve):
                problem = ClampProblem(config, load, lo, hi, damping_ratio=0.04)
                t0 = time.perf_counter()
                plan = optimize_clamps(problem, 'ray')
                took[method] = time.perf_counter() - t0, plan
        (tc, pc), (ts, ps) = took['conic'], took['slsqp']
        print(f'  {label:<22} {tc:6.3f} | {ts:6.3f} | {tc / ts:4.2f}   ({pc.evaluations} '
              f'evaluations; |F| {pc.objective:.1f} N | {ps.objective:.1f} N)')


if __name__ == '__main__':
    solve_times()
    clamp_pass_times()
