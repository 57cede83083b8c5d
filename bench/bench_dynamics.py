"""Benchmark: streaming predict + margins throughput, and static solve time.

Run: ``make bench`` (or ``python bench/bench_dynamics.py`` in the suite's environment).
Prints measured numbers and ratios against baselines run in the same process; it asserts
nothing (speed targets are not tests).

1. Streaming: Chapter 3 fixture, 10 kHz wrench batches -> generalised force (eq. 3.9) ->
   StreamingIntegrator (exact, modal, prefix scan) -> stability criteria (eq. 3.1) per
   batch. Baseline: the same batches integrated one by one with scipy.integrate.solve_ivp
   (RK45, linearly interpolated load, tolerances tightened until it matches the streaming
   result to 1e-6 relative), plus the same criteria.
2. Static model (eq. 3.19) solve time for 8 and 12 contacts, cold and warm-started.
"""

import argparse
import functools
import os
import pathlib
import time

# "Per core": one BLAS thread, set before numpy loads (small matrices only lose by threading).
os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import numpy as np  # noqa: E402
from scipy import integrate  # noqa: E402

from fixture_nodes.model.config import load_config, parse_config  # noqa: E402
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition  # noqa: E402
from fixture_nodes.model.mechanics.statics import solve_static  # noqa: E402
from fixture_nodes.model.mechanics.system import FixtureModel  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
CH3 = ROOT / 'fixture_nodes' / 'config' / 'deng2006_ch3.yaml'
RATE = 10_000.0


def wrench_stream(model: FixtureModel, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    cond = MillingCondition.from_operation(model.config.operation)
    t = np.arange(int(seconds * RATE)) / RATE
    force, torque = milling_forces(cond, t, slices=8)
    return force, torque


def run_streaming(model, force, torque, point, batch):
    integ = model.integrator(1.0 / RATE)
    crit = model.criteria()
    worst = -np.inf
    out = []
    for i in range(0, len(force), batch):
        load = model.generalized_force(force[i:i + batch], torque[i:i + batch], point)
        q, _, _ = integ.step(load)
        worst = max(worst, float(crit.evaluate(q).slip.max()))
        out.append(q)
    return np.vstack(out), worst


def run_naive(model, force, torque, point, batch, rtol, atol):
    m_inv = np.linalg.inv(model.mass_matrix)
    c, k = model.velocity_matrix, model.stiffness_matrix
    crit = model.criteria()
    dt = 1.0 / RATE
    state = np.zeros(12)
    prev = None
    out = []
    for i in range(0, len(force), batch):
        load = model.generalized_force(force[i:i + batch], torque[i:i + batch], point)
        if prev is not None:          # the interval from the previous batch's last sample
            load_ext, t0 = np.vstack((prev, load)), -dt
        else:
            load_ext, t0 = load, 0.0
        times = t0 + np.arange(len(load_ext)) * dt

        def rhs(t, x, times=times, load_ext=load_ext):
            u = np.array([np.interp(t, times, load_ext[:, j]) for j in range(6)])
            return np.concatenate((x[6:], m_inv @ (u - c @ x[6:] - k @ x[:6])))
        sol = integrate.solve_ivp(rhs, (times[0], times[-1]), state, t_eval=times,
                                  rtol=rtol, atol=atol, method='RK45')
        x = sol.y.T
        if prev is not None:
            x = x[1:]
        state = x[-1]
        prev = load[-1:]
        crit.evaluate(x[:, :6])
        out.append(x[:, :6])
    return np.vstack(out)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--seconds', type=float, default=20.0,
                        help='signal length for the streaming run [s] (default 20)')
    args = parser.parse_args()
    config = load_config(CH3)
    model = FixtureModel(config, damping_ratio=0.03)
    point = config.operation.machining_point
    force, torque = wrench_stream(model, args.seconds)
    n = len(force)
    print(f'streaming predict + margins, Chapter 3 fixture, {RATE / 1e3:g} kHz, '
          f'{n} samples')
    rates = {}
    for batch in (100, 200, 1000, 10000):
        run_streaming(model, force[:batch * 3], torque[:batch * 3], point, batch)  # warm-up
        t0 = time.perf_counter()
        q_stream, _ = run_streaming(model, force, torque, point, batch)
        rates[batch] = n / (time.perf_counter() - t0)
        print(f'  batch {batch:>6}: {rates[batch]:12.3e} samples/s '
              f'({rates[batch] / RATE:,.0f} x real time)')

    # Baseline on a shorter stretch: tighten solve_ivp until it matches to 1e-6.
    m = 40 * 200
    ref = q_stream[:m] if len(q_stream) >= m else run_streaming(model, force[:m], torque[:m],
                                                                point, 200)[0]
    scale = np.abs(ref).max()
    for rtol in (1e-6, 1e-8, 1e-10):
        t0 = time.perf_counter()
        q_naive = run_naive(model, force[:m], torque[:m], point, 200, rtol, rtol * scale)
        elapsed = time.perf_counter() - t0
        err = np.abs(q_naive - ref).max() / scale
        if err <= 1e-6:
            break
    naive = m / elapsed
    print(f'  naive solve_ivp per batch of 200 (rtol {rtol:g}, max rel. difference '
          f'{err:.1e}): {naive:10.3e} samples/s')
    print(f'  ratio streaming / naive at batch 200: {rates[200] / naive:,.0f} x '
          f'(target >= 100 x); at batch 1000: {rates[1000] / naive:,.0f} x')
    print(f'  target >= 5e6 samples/s per core: batch 200 {rates[200] / 5e6:.2f} of target, '
          f'batch 10000 {rates[10000] / 5e6:.2f}')

    print('static model (eq. 3.19) solve time (solve_static alone; model = FixtureModel with '
          '[K] and modes)')
    twelve = twelve_contact_config(config)
    for label, cfg in (('8 contacts (Ch. 3)', config), ('12 contacts', twelve)):
        base = FixtureModel(cfg)
        args_ = (base.configuration, base.law, base.clamp_mask, base.clamp_forces,
                 base.mass_state.mass * cfg.gravity, base.friction)
        kw = dict(yield_limit=base.yield_limit)
        reps = 50
        cold = _best(functools.partial(solve_static, *args_, **kw), reps)
        moved = (base.configuration, base.law, base.clamp_mask, base.clamp_forces * 1.02,
                 *args_[4:])
        warm = _best(functools.partial(solve_static, *moved, x0=base.static.forces, **kw), reps)
        whole = _best(functools.partial(FixtureModel, cfg), 10)
        print(f'  {label:<20} cold {cold * 1e3:6.2f} ms ({base.static.iterations} SLSQP '
              f'iterations), warm start after a 2 % clamp change {warm * 1e3:6.2f} ms, '
              f'whole model {whole * 1e3:6.2f} ms (target <= 5 ms)')


def _best(fn, reps: int) -> float:
    """Median of ``reps`` timings [s] (the machine is shared: the median is steadier)."""
    times = []
    for _ in range(reps):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def twelve_contact_config(config):
    """Chapter 3 layout plus four more clamps (12 contacts), for the timing only."""
    import yaml
    data = yaml.safe_load(CH3.read_text().replace('e9', 'e+9').replace('e6', 'e+6'))
    extra = [([0.15, 0.1, 0.05], [-1, 0, 0]), ([0.15, -0.1, 0.05], [-1, 0, 0]),
             ([0.1, -0.15, 0.05], [0, 1, 0]), ([-0.1, -0.15, 0.05], [0, 1, 0])]
    for i, (pos, normal) in enumerate(extra):
        data['elements'].append({'name': f'C{i + 3}', 'role': 'clamp', 'type': 'standard',
                                 'position': pos, 'normal': normal, 'force': 2000.0,
                                 'force_range': [1000.0, 10000.0]})
    del data['operation']['clamp_forces_by_pass']
    return parse_config(data, CH3)


if __name__ == '__main__':
    main()
