"""Benchmark: clamp force planning per pass, both methods in one run (prints only).

``python bench/bench_clamps.py``: the fixed passes below; ``--random`` the 20 random passes
of the optimality test (tests/clampcases.py), with the boundary search alone, the default
(boundary search + global safeguard) and PSO each on a fresh problem, each on the baseline
evaluation path (a FixtureModel per evaluation, the conic programme built per static solve,
the response through the streaming integrator: ``ClampProblem(reuse=False, modal=False)``,
``statics.CONIC_PROGRAMS.size = 0``) and the current one in the same run: evaluations,
seconds and |F| per pass (the plans the same to 1e-8 in norm, 1e-7 per clamp: the modal
response is the integrator's to rounding, and a line search that ends on the stability
boundary may take another path on the last bits), the
time to the first plan (the boundary search, ``optimize_clamps(first_plan=...)``), the
targets beside the measured values (the default plan's time per pass: the fastest of
three runs, and the single run's), and the tool's time on a pass of the Chapter 7 step
path (what the node can afford to plan the next pass ahead). ``--profile``: cProfile of one
default plan on both paths.

Chapter 3 fixture with a 0.1 mm/tooth cut (first pass); the Chapter 7 fixture's last pass
of a 215.9 x 125 mm step (29.9 % removed), with 4 % damping and undamped; the Chapter 7
first and last passes with a quarter of the preset's cutting coefficients. PSO with seed 0.
Targets of the ray search: <= 1/10 of PSO's evaluations, objective no worse than 0.5 %,
<= 2 s per pass.
"""

import contextlib
import dataclasses
import os
import pathlib
import sys
import time

# One BLAS thread, set before numpy loads (as scripts/env.sh): with the default threading a
# static solve is ~30x slower on a shared machine.
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from fixture_nodes.model.clamping import (  # noqa: E402
    ClampProblem,
    optimize_clamps,
    pass_load,
    ray_search,
)
from fixture_nodes.model.config import load_config  # noqa: E402
from fixture_nodes.model.machining import geometry as geo  # noqa: E402
from fixture_nodes.model.machining.milling import CuttingCoefficients, MillingCondition  # noqa: E402
from fixture_nodes.model.machining.toolpath import step_milling  # noqa: E402
from fixture_nodes.model.mechanics import statics  # noqa: E402

CONFIGS = pathlib.Path(__file__).resolve().parents[1] / 'fixture_nodes' / 'config'
REPEATS = 3       # runs of the default plan per pass; the fastest is the pass's cost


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


def pass_time() -> float:
    """[s] the shortest time from entering a pass to entering the next on the Ch. 7 step
    path: the time the node has to plan pass k + 1 while the tool is on pass k."""
    ch7 = load_config(CONFIGS / 'deng2006_ch7.yaml')
    cond7 = MillingCondition.from_operation(ch7.operation)
    path = step_milling(ch7, 0.2159, 0.125, cond7.radial_depth, cond7.axial_depth)
    starts = [float(path.time_from_start[np.argmax(path.pass_index == k)])
              for k in range(1, int(path.pass_index.max()) + 1)]
    return float(np.min(np.diff(starts)))


@contextlib.contextmanager
def evaluation_path(baseline: bool):
    """The reference evaluation path (``baseline``: a FixtureModel per evaluation, the
    conic programme built per static solve, as before #17 item 3; the caller sets
    ``reuse`` and ``modal``) or the current one."""
    size = statics.CONIC_PROGRAMS.size
    statics.CONIC_PROGRAMS.size = 0 if baseline else size
    statics.CONIC_PROGRAMS.clear()
    try:
        yield
    finally:
        statics.CONIC_PROGRAMS.size = size


def random_passes() -> None:
    """The 20 random passes, each method on a fresh problem, on the baseline evaluation
    path and the current one in the same run (the plans must be the same)."""
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / 'tests'))
    from clampcases import random_cases
    first_at: list[float] = []
    methods = {'ray alone': ray_search,
               'ray + safeguard': lambda p: optimize_clamps(
                   p, 'ray', first_plan=lambda _: first_at.append(time.perf_counter())),
               'pso': lambda p: optimize_clamps(p, 'pso')}
    paths = ('baseline', 'now')
    runs = {(m, path): [] for m in methods for path in paths}   # (evaluations, seconds)
    process_s: dict = {(m, path): [] for m in methods for path in paths}   # [s] CPU per run
    first: dict[str, list[float]] = {path: [] for path in paths}
    ratios = []
    cases = random_cases()
    optimize_clamps(cases[0].problem(), 'ray', safeguard_points=0)   # numba, imports
    cpu = {path: 0.0 for path in paths}      # [s] process time of all runs (load-proof)
    for case in cases:
        row = {}
        for name, run in methods.items():
            for path in paths:
                problem = case.problem()
                problem.reuse = problem.modal = path == 'now'
                with evaluation_path(path == 'baseline'):
                    first_at.clear()
                    c0, t0 = time.process_time(), time.perf_counter()
                    plan = run(problem)
                    seconds = time.perf_counter() - t0
                    process = time.process_time() - c0
                    cpu[path] += process
                if first_at:
                    first[path].append(first_at[0] - t0)
                runs[name, path].append((plan.evaluations, seconds))
                process_s[name, path].append(process)
                row[name, path] = (plan, seconds)
            a, b = row[name, 'baseline'][0], row[name, 'now'][0]
            assert a.feasible == b.feasible and np.allclose(a.forces, b.forces, rtol=1e-7) \
                and abs(a.objective - b.objective) <= 1e-8 * b.objective, (
                f'{case.label} {name}: the plan changed with the evaluation path')
        best = min((p.objective for (_, path), (p, _) in row.items()
                    if path == 'now' and p.feasible), default=np.inf)
        ratios.append(row['ray + safeguard', 'now'][0].evaluations
                      / row['pso', 'now'][0].evaluations)
        print(case.label + ': ' + '; '.join(
            f'{name} ' + (f'{p.objective:.0f} N' if p.feasible else 'infeasible')
            + f' {p.evaluations} ev {s:.2f} s (baseline {row[name, "baseline"][1]:.2f} s)'
            for (name, path), (p, s) in row.items() if path == 'now')
            + (f' (best {best:.0f} N)' if np.isfinite(best) else ''), flush=True)
    # The pass's own cost: the fastest of REPEATS runs of the default plan (process time),
    # as timeit takes the minimum: a single run's time on this shared machine moves by a
    # third with what the other tenants do to the caches (0.33-0.47 ms per evaluation).
    fastest = []
    for case, first_run in zip(cases, process_s['ray + safeguard', 'now'], strict=True):
        times = [first_run]
        for _ in range(REPEATS - 1):
            problem = case.problem()
            c0 = time.process_time()
            optimize_clamps(problem, 'ray')
            times.append(time.process_time() - c0)
        fastest.append(min(times))
    n = len(ratios)
    print(f'\nover {n} passes (mean, worst), the same plans on both paths (|F| to 1e-8):')
    for name in methods:
        ev = np.array([e for e, _ in runs[name, 'now']])
        now = np.array([s for _, s in runs[name, 'now']])
        base = np.array([s for _, s in runs[name, 'baseline']])
        print(f'  {name}: {ev.mean():.0f}, {ev.max()} evaluations; {now.mean():.3f}, '
              f'{now.max():.3f} s per pass (baseline {base.mean():.3f}, {base.max():.3f} s; '
              f'ratio {now.sum() / base.sum():.2f}); {1e3 * now.sum() / ev.sum():.2f} ms per '
              f'evaluation (baseline {1e3 * base.sum() / ev.sum():.2f} ms)')
    ev = np.array([e for e, _ in runs['ray + safeguard', 'now']])
    now = np.array([s for _, s in runs['ray + safeguard', 'now']])
    cpu_now = np.array(process_s['ray + safeguard', 'now'])
    f_now, f_base = np.array(first['now']), np.array(first['baseline'])
    worst = int(np.argmax(cpu_now))
    best = np.array(fastest)
    slowest = int(np.argmax(best))
    print(f'target: default plan <= 0.2 s per pass (process time, each pass the fastest of '
          f'{REPEATS} runs): {best.mean():.3f} s mean, {best.max():.3f} s worst '
          f'({ev[slowest]} evaluations, {1e3 * best[slowest] / ev[slowest]:.2f} ms each; '
          f'{"met" if best.max() <= 0.2 else "not met"}); a single run: {cpu_now.mean():.3f} s '
          f'mean, {cpu_now.max():.3f} s worst ({ev[worst]} evaluations, '
          f'{1e3 * cpu_now[worst] / ev[worst]:.2f} ms each; '
          f'{"met" if cpu_now.max() <= 0.2 else "not met"}), wall clock {now.mean():.3f} s '
          f'mean, {now.max():.3f} s worst; it would need {1e3 * 0.2 / ev.mean():.2f} ms per '
          f'evaluation at the mean count, {1e3 * 0.2 / ev.max():.2f} ms at the worst')
    print(f'target: first plan (boundary search, first_plan) <= 0.2 s: {f_now.mean():.3f} s '
          f'mean, {f_now.max():.3f} s worst, {np.mean(f_now <= 0.2) * 100:.0f} % of passes '
          f'within 0.2 s (baseline {f_base.mean():.3f}, {f_base.max():.3f} s)')
    print(f'process time of all runs: {cpu["now"]:.1f} s, baseline {cpu["baseline"]:.1f} s '
          f'(ratio {cpu["now"] / cpu["baseline"]:.2f}; wall-clock ratios vary with the load)')
    print(f'evaluations ratio (ray + safeguard / pso): mean {np.mean(ratios):.2f}, worst '
          f'{max(ratios):.2f}')
    print(f'time between pass entries on the Ch. 7 step path (the node plans pass k + 1 '
          f'while the tool is on pass k): at least {pass_time():.1f} s')


def profile(index: int = 1, rows: int = 45) -> None:
    """cProfile (process time) of one default plan (random pass ``index``) on each
    evaluation path; ``--profile cumulative`` sorts by cumulative time."""
    import cProfile
    import pstats
    sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[1] / 'tests'))
    from clampcases import random_cases
    case = random_cases()[index]
    optimize_clamps(case.problem(), 'ray', safeguard_points=0)     # numba, imports
    for path in ('baseline', 'now'):
        problem = case.problem()
        problem.reuse = problem.modal = path == 'now'
        with evaluation_path(path == 'baseline'):
            pr = cProfile.Profile(time.process_time)   # CPU time: robust to the load
            pr.enable()
            plan = optimize_clamps(problem, 'ray')
            pr.disable()
        print(f'--- {path}: {case.label}, {plan.evaluations} evaluations')
        order = sys.argv[2] if len(sys.argv) > 2 else 'tottime'
        pstats.Stats(pr).sort_stats(order).print_stats(rows)


if __name__ == '__main__':
    if '--profile' in sys.argv:
        profile()
    elif '--random' in sys.argv:
        random_passes()
    else:
        main()
