"""Benchmark: static model (eq. 3.19) solve time, Newton on the KKT conditions (polishing
Clarabel cold, warm-started from the previous solution warm) against the plain conic
solve (Clarabel) and SLSQP in the same run, the clamp planner's evaluation cost and pass
time (ray method) with each (prints only).

Targets (issue #17): <= 5 ms cold and <= 2 ms warm for 8-12 contacts; clamp planning
<= 0.2 s per pass. Every line prints the target, the measured value, the baselines of the
same run and the ratio against the plain conic path: the machine is shared, the ratio is
the claim. "Warm" is a solve after a 2 % clamp change with x0 the previous solution:
Newton starts there, SLSQP too; the interior point method ignores it. Times are the
median of process time (``time.process_time``) over interleaved repetitions.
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


def _medians(fns: dict, reps: int) -> dict:
    """Median process time [s] of each callable, the calls interleaved (so that a change of
    the machine's load affects them all alike)."""
    times: dict = {k: [] for k in fns}
    for _ in range(reps):
        for k, fn in fns.items():
            t0 = time.process_time()
            fn()
            times[k].append(time.process_time() - t0)
    return {k: float(np.median(v)) for k, v in times.items()}


def solve_times() -> None:
    config = load_config(CH3)
    print('static model (eq. 3.19), median solve time [ms], cold | warm (2 % clamp change): '
          'conic (Clarabel) | conic + Newton polish | Newton warm start | SLSQP; '
          'ratio to conic (targets 5 ms cold, 2 ms warm)')
    for label, cfg in (('8 contacts (Ch. 3)', config),
                       ('12 contacts', twelve_contact_config(config))):
        base = FixtureModel(cfg, static_variant='optimum')
        for variant in statics.STATIC_VARIANTS:
            args = (base.configuration, base.law, base.clamp_mask, base.clamp_forces,
                    base.mass_state.mass * cfg.gravity, base.friction)
            kw = dict(yield_limit=base.yield_limit, variant=variant)
            try:
                first = statics.solve_static(*args, **kw)
            except statics.StaticModelError as exc:
                print(f'  {label}, {variant}: no solution ({str(exc)[:60]}...)')
                continue
            moved = (*args[:3], args[3] * 1.02, *args[4:])
            solve = statics.solve_static
            fns = {
                'conic': functools.partial(solve, *args, **kw, method='conic'),
                'polish': functools.partial(solve, *args, **kw),
                'slsqp': functools.partial(solve, *args, **kw, method='slsqp'),
                'conic warm': functools.partial(solve, *moved, **kw, method='conic',
                                                x0=first.forces),
                'newton warm': functools.partial(solve, *moved, **kw, x0=first.forces),
                'slsqp warm': functools.partial(solve, *moved, **kw, method='slsqp',
                                                x0=first.forces)}
            t = _medians(fns, 30)
            warm = fns['newton warm']()
            cold = fns['polish']()
            print(f'  {label:<19} {variant:<13} cold {t["conic"] * 1e3:5.2f} | '
                  f'{t["polish"] * 1e3:5.2f} | - | {t["slsqp"] * 1e3:6.2f} ms '
                  f'(polish {t["polish"] / t["conic"]:4.2f} x conic, {cold.method});  '
                  f'warm {t["conic warm"] * 1e3:5.2f} | - | {t["newton warm"] * 1e3:5.2f} | '
                  f'{t["slsqp warm"] * 1e3:6.2f} ms '
                  f'(Newton {t["newton warm"] / t["conic warm"]:4.2f} x conic, {warm.method}, '
                  f'{warm.iterations} iterations)')


def evaluation_cost() -> None:
    """The clamp planner's evaluations (ClampProblem.evaluate: static solve, stiffness,
    modes, response, criteria) over one default plan, with the static model solved each
    way: process time per evaluation and of the static solve in it, and how the Newton
    warm starts ended (NEWTON_STATS)."""
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / 'tests'))
    from fixture_nodes.model.clamping import optimize_clamps

    from clampcases import random_cases
    cases = random_cases(4)
    optimize_clamps(cases[0].problem(), 'ray')          # warm-up (numba, Clarabel)
    original = statics.StaticProblem.solve
    print('clamp planner evaluations (random passes 2-4, default plan), process time per '
          'evaluation | of which the static solve [ms]:')
    rows = {}
    for method in ('conic', 'newton'):
        spent = [0.0, 0]

        def timed(self, clamp_forces, x0=None, method=method, spent=spent):
            t0 = time.process_time()
            sol = original(self, clamp_forces, x0, method=method)
            spent[0] += time.process_time() - t0
            spent[1] += 1
            return sol

        statics.NEWTON_STATS.clear()
        with mock.patch.object(statics.StaticProblem, 'solve', timed):
            t0 = time.process_time()
            evaluations = sum(optimize_clamps(c.problem(), 'ray').evaluations
                              for c in cases[1:])
            total = time.process_time() - t0
        rows[method] = total / evaluations, spent[0] / spent[1]
        print(f'  {method:<7} {evaluations} evaluations, {total / evaluations * 1e3:5.2f} | '
              f'{spent[0] / spent[1] * 1e3:5.2f} ms   {statics.NEWTON_STATS.snapshot()}')
    (ec, sc), (en, sn) = rows['conic'], rows['newton']
    print(f'  ratio newton / conic: evaluation {en / ec:4.2f}, static solve {sn / sc:4.2f}')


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
    print('clamp planning, one pass, ray method [s]: Newton statics | conic | SLSQP | ratio '
          'Newton / conic (target 0.2 s)')
    original = statics.StaticProblem.solve
    # Warm-up: the first pass in a process loads numba's cached kernels and Clarabel.
    warm = ClampProblem(ch3, cases[0][2], np.array([e.force_range[0] for e in ch3.clamps]),
                        np.array([e.force_range[1] for e in ch3.clamps]), damping_ratio=0.04)
    optimize_clamps(warm, 'ray')
    for label, config, load in cases:
        lo = np.array([e.force_range[0] for e in config.clamps])
        hi = np.array([e.force_range[1] for e in config.clamps])
        took = {}
        for method in statics.METHODS:
            def solve(self, clamp_forces, x0=None, method=method):
                return original(self, clamp_forces, x0, method=method)

            with mock.patch.object(statics.StaticProblem, 'solve', solve):
                problem = ClampProblem(config, load, lo, hi, damping_ratio=0.04)
                t0 = time.perf_counter()
                plan = optimize_clamps(problem, 'ray')
                took[method] = time.perf_counter() - t0, plan
        (tn, pn), (tc, pc), (ts, ps) = took['newton'], took['conic'], took['slsqp']
        print(f'  {label:<22} {tn:6.3f} | {tc:6.3f} | {ts:6.3f} | {tn / tc:4.2f}   '
              f'({pn.evaluations} | {pc.evaluations} evaluations; |F| {pn.objective:.1f} | '
              f'{pc.objective:.1f} | {ps.objective:.1f} N)')


if __name__ == '__main__':
    solve_times()
    evaluation_cost()
    clamp_pass_times()
