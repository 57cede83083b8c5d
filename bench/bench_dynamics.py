"""Benchmark: streaming predict + margins throughput, and static solve time.

Run: ``make bench`` (or ``python bench/bench_dynamics.py`` in the suite's environment).
Prints measured numbers and ratios against baselines run in the same process; it asserts
nothing (speed targets are not tests).

1. Streaming: Chapter 3 fixture, 10 kHz wrench batches -> generalised force (eq. 3.9) ->
   StreamingIntegrator (exact, modal) -> stability criteria (eq. 3.1) per batch:
   'fused' is the call the dynamics stream core makes per batch
   (StreamingIntegrator.predict: wrench, machining point and CG in; q, q', q'' and the
   accelerometer signal (eq. 5.1) out) with the margins formed in the same compiled call;
   'unfused' the previous path (generalized_force -> step -> evaluate: numba recursion and
   criteria pass between numpy/BLAS calls), the same-run baseline of the target; 'scan'
   the numpy prefix scan and numpy criteria. A second baseline: a plain implementation of
   the same work (real modal coordinates q = Phi eta, one scipy.signal.lfilter call per
   mode with the exact first-order-hold filter and its state carried between batches, both
   criteria per contact in numpy). Rates are per core: samples per second of this
   process's CPU time (best of 3 interleaved repeats; wall time on a shared machine counts
   the other jobs too), one BLAS thread. The timed runs drop each batch's outputs once
   used, as the stream does after publishing: keeping 20 s of outputs made every batch
   write fresh memory (page faults), which cost as much as the predictor at batch 200.
   A second, slow baseline: the batches integrated one by one with solve_ivp (RK45,
   tolerances tightened until it matches the streaming result to 1e-6 relative).
(The static model's solve time: bench_statics.py.)
"""

import argparse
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


def run_streaming(model, force, torque, point, batch, kernel='compiled', keep=False):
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
        if keep:
            out.append(q)
    return (np.vstack(out) if keep else q), worst


def run_fused(model, wrench, point, batch, keep=False):
    """The stream core's call (dynamics_stream: predict() with the (N, 6) wrench of the
    message, the accelerometer signal, q' and q'') with the margins in the same call."""
    integ = StreamingIntegrator(1.0 / RATE)
    integ.set_system(model.mass_matrix, model.velocity_matrix, model.stiffness_matrix)
    crit = model.criteria()
    sensor = model.config.sensors['accelerometer']
    mount = (sensor.position, sensor.rotation)
    cg = model.mass_state.center_of_mass
    worst = -np.inf
    out = []
    for i in range(0, len(wrench), batch):
        p = integ.predict(wrench[i:i + batch], point, cg, criteria=crit, sensor=mount)
        worst = max(worst, float(p.margins.slip.max()))
        if keep:
            out.append(p.motion)
    return (np.vstack(out) if keep else p.motion), worst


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


def run_plain(model, force, torque, point, batch, keep=False):
    plain = PlainPredictor(model, 1.0 / RATE)
    out = []
    for i in range(0, len(force), batch):
        load = model.generalized_force(force[i:i + batch], torque[i:i + batch], point)
        q, _, _ = plain.step(load)
        if keep:
            out.append(q)
    return np.vstack(out) if keep else q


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
          f'{n} samples; samples/s per core (target 5e6 at batch 200, more at larger ones)')
    q_plain = run_plain(model, force[:20000], torque[:20000], point, 200, keep=True)
    wrench = np.hstack((force, torque))
    q_check = run_fused(model, wrench[:20000], point, 200, keep=True)[0]
    # lfilter starts from zero input history, the integrator from rest at the first sample:
    # compare the second second, where that start-up difference has decayed (zeta 3 %).
    diff = np.abs(q_plain[10000:] - q_check[10000:]).max() / np.abs(q_check).max()
    print(f'  (the plain baseline and the streaming result agree to {diff:.1e} relative '
          f'after the start-up transient)')
    q_fused, worst_fused = q_check, run_fused(model, wrench[:20000], point, 200)[1]
    q_ref, worst_ref = run_streaming(model, force[:20000], torque[:20000], point, 200, keep=True)
    agree = np.abs(q_fused - q_ref).max() / np.abs(q_ref).max()
    print(f'  (fused and unfused agree to {agree:.1e} relative in q, worst slip '
          f'{worst_fused:.6g} / {worst_ref:.6g} N)')
    print(f'  {"batch":>6} {"fused":>10} {"unfused":>10} {"scan":>10} {"plain":>10}'
          f' {"fused/unfused":>14} {"fused/plain":>12}  target (per core)')
    rates = {}
    runs = (('fused', lambda k, b: run_fused(model, wrench[:k], point, b)),
            ('unfused', lambda k, b: run_streaming(model, force[:k], torque[:k], point, b)),
            ('scan', lambda k, b: run_streaming(model, force[:k], torque[:k], point, b,
                                                kernel='scan')),
            ('plain', lambda k, b: run_plain(model, force[:k], torque[:k], point, b)))
    for batch in (120, 200, 1000, 10000):
        row: dict[str, float] = {}
        wall = 0.0
        # Interleaved repeats, best of each: the machine is shared.
        for _ in range(3):
            for name, fn in runs:
                fn(batch * 3, batch)                                  # warm-up
                c0, t0 = time.process_time(), time.perf_counter()
                fn(n, batch)
                row[name] = max(row.get(name, 0.0), n / (time.process_time() - c0))
                if name == 'fused':
                    wall = max(wall, n / (time.perf_counter() - t0))
        rates[batch] = row['fused']
        target = (f'5e6: {"met" if row["fused"] >= 5e6 else "NOT met"} '
                  f'({row["fused"] / 5e6:.2f} x; wall {wall:.2e})' if batch == 200 else
                  f'more than at 200: {row["fused"] / 1e6:.2f}e6' if batch > 200 else
                  f'(the live batch; wall {wall:.2e})')
        print(f'  {batch:>6} {row["fused"]:10.3e} {row["unfused"]:10.3e} {row["scan"]:10.3e}'
              f' {row["plain"]:10.3e} {row["fused"] / row["unfused"]:14.2f}'
              f' {row["fused"] / row["plain"]:12.2f}  {target}')

    # Baseline on a shorter stretch: tighten solve_ivp until it matches to 1e-6.
    m = 40 * 200
    ref = q_check[:m]
    scale = np.abs(ref).max()
    for rtol in (1e-6, 1e-8, 1e-10):
        t0 = time.process_time()
        q_naive = run_naive(model, force[:m], torque[:m], point, 200, rtol, rtol * scale)
        elapsed = time.process_time() - t0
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
