"""Benchmark: streaming predict + margins throughput, and static solve time.

Run: ``make bench`` (or ``python bench/bench_dynamics.py`` in the suite's environment).
Prints measured numbers and ratios against baselines run in the same process; it asserts
nothing (speed targets are not tests).

1. Streaming: Chapter 3 fixture, 10 kHz wrench batches -> generalised force (eq. 3.9) ->
   StreamingIntegrator (exact, modal) -> stability criteria (eq. 3.1) per batch, with each
   kernel: 'compiled' (numba recursion and criteria pass, the default) and 'scan' (numpy
   prefix scan and numpy criteria, the previous default). Baseline: a plain
   implementation of the same work (real modal coordinates q = Phi eta, one
   scipy.signal.lfilter call per mode with the exact first-order-hold filter and its state
   carried between batches, both criteria per contact in numpy); the claim is the ratio.
   A second, slow baseline: the batches integrated one by one with solve_ivp (RK45,
   tolerances tightened until it matches the streaming result to 1e-6 relative).
(The static model's solve time: bench_statics.py.)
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
from scipy import integrate, signal  # noqa: E402

from fixture_nodes.model.config import load_config, parse_config  # noqa: E402
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition  # noqa: E402
from fixture_nodes.model.mechanics.dynamics import StreamingIntegrator  # noqa: E402
from fixture_nodes.model.mechanics.system import FixtureModel  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
CH3 = ROOT / 'fixture_nodes' / 'config' / 'deng2006_ch3.yaml'
RATE = 10_000.0


def wrench_stream(model: FixtureModel, seconds: float) -> tuple[np.ndarray, np.ndarray]:
    cond = MillingCondition.from_operation(model.config.operation)
    t = np.arange(int(seconds * RATE)) / RATE
    force, torque = milling_forces(cond, t, slices=8)
    return force, torque


def run_streaming(model, force, torque, point, batch, kernel='compiled'):
    integ = StreamingIntegrator(1.0 / RATE, kernel=kernel)
    integ.set_system(model.mass_matrix, model.velocity_matrix, model.stiffness_matrix)
    crit = model.criteria()
    compiled = kernel == 'compiled'
    worst = -np.inf
    out = []
    for i in range(0, len(force), batch):
        load = model.generalized_force(force[i:i + batch], torque[i:i + batch], point)
        q, _, _ = integ.step(load)
        worst = max(worst, float(crit.evaluate(q, compiled=compiled).slip.max()))
        out.append(q)
    return np.vstack(out), worst


class PlainPredictor:
    """The baseline: modal coordinates (Phi^T M Phi = I, modal damping zeta), one
    lfilter per mode (exact first-order hold, state carried), q = Phi eta, and the thesis
    criteria (eq. 3.1) per contact in plain numpy."""

    def __init__(self, model: FixtureModel, dt: float):
        modes = model.modes
        self.phi = modes.shapes
        zeta = model.damping_ratio
        self.filters = []
        for w in modes.angular:
            a = np.array([[0.0, 1.0], [-w * w, -2.0 * zeta * w]])
            disc = signal.cont2discrete((a, np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]),
                                         np.zeros((1, 1))), dt,
                                        method='foh')
            num, den = signal.ss2tf(*disc[:4])
            self.filters.append((num[0], den))
        self.zi = [np.zeros(2) for _ in self.filters]
        crit = model.criteria('thesis')
        self.s = model.configuration
        self.k = model.local_stiffness
        self.delta = model.static.contact_deformation
        self.mu = crit.mu

    def step(self, load: np.ndarray):
        u = load @ self.phi
        eta = np.empty_like(u)
        for j, (num, den) in enumerate(self.filters):
            eta[:, j], self.zi[j] = signal.lfilter(num, den, u[:, j], zi=self.zi[j])
        q = eta @ self.phi.T
        d = (q @ self.s).reshape(len(q), -1, 3) - self.delta
        liftoff = d[:, :, 2].max(axis=0)
        slip = (np.hypot(self.k[:, 0] * d[:, :, 0], self.k[:, 1] * d[:, :, 1])
                - self.mu * self.k[:, 2] * np.abs(d[:, :, 2])).max(axis=0)
        return q, liftoff, slip


def run_plain(model, force, torque, point, batch):
    plain = PlainPredictor(model, 1.0 / RATE)
    out = []
    for i in range(0, len(force), batch):
        load = model.generalized_force(force[i:i + batch], torque[i:i + batch], point)
        q, _, _ = plain.step(load)
        out.append(q)
    return np.vstack(out)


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
          f'{n} samples; samples/s (target 5e6 per core at batch 200)')
    q_plain = run_plain(model, force[:20000], torque[:20000], point, 200)
    q_check = run_streaming(model, force[:20000], torque[:20000], point, 200)[0]
    # lfilter starts from zero input history, the integrator from rest at the first sample:
    # compare the second second, where that start-up difference has decayed (zeta 3 %).
    diff = np.abs(q_plain[10000:] - q_check[10000:]).max() / np.abs(q_check).max()
    print(f'  (the plain baseline and the streaming result agree to {diff:.1e} relative '
          f'after the start-up transient)')
    print(f'  {"batch":>6} {"compiled":>10} {"scan":>10} {"plain":>10} {"compiled/plain":>15}'
          f' {"scan/plain":>11}  target')
    rates = {}
    for batch in (100, 200, 1000, 10000):
        row = {}
        # Interleaved repeats, best of each: the machine is shared.
        for _ in range(3):
            for name, fn in (('compiled', run_streaming), ('scan', functools.partial(
                    run_streaming, kernel='scan')), ('plain', run_plain)):
                fn(model, force[:batch * 3], torque[:batch * 3], point, batch)  # warm-up
                t0 = time.perf_counter()
                result = fn(model, force, torque, point, batch)
                row[name] = max(row.get(name, 0.0), n / (time.perf_counter() - t0))
                if name == 'compiled':
                    q_stream = result[0]
        rates[batch] = row['compiled']
        target = f'5e6: {row["compiled"] / 5e6:.2f} of it' if batch == 200 else ''
        print(f'  {batch:>6} {row["compiled"]:10.3e} {row["scan"]:10.3e} {row["plain"]:10.3e}'
              f' {row["compiled"] / row["plain"]:15.2f} {row["scan"] / row["plain"]:11.2f}'
              f'  {target}')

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
