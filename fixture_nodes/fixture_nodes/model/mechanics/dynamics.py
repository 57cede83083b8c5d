"""The dynamic model (thesis Section 3.3, eq. 3.3-3.9) and its solution.

[M] q'' + ([dM/dt] + [C]) q' + [K] q = Q(t), q = (dx, dy, dz, rx, ry, rz) the rigid-body
motion of the workpiece at its CG in fixture axes [m, rad]. [C] is optional modal damping
(the thesis neglects damping; measured ratios were 3-9 %).

Two integrators:

- :func:`newmark`: Newmark-beta (average acceleration), as the thesis used in Chapters 4
  and 5; the reference.
- :class:`StreamingIntegrator`: exact discretisation of the state equation for
  piecewise-constant matrices and an input that is linear between samples (first-order
  hold), in complex modal coordinates, batch by batch with the state carried across
  batches. Each mode is a first-order recursion z_k = e^(lambda h) z_(k-1) + c_k, run by a
  compiled loop (:mod:`kernels`, the default) or, with ``kernel='scan'``, evaluated for a
  whole batch by a parallel prefix scan in numpy (log2 N vector operations; no compiler).
  docs/performance.md has the measurements that chose the default.
  :meth:`StreamingIntegrator.predict` runs a whole batch from the wrench (eq. 3.9, the
  recursion, q, q', q'', the accelerometer signal of eq. 5.1 and the margins of eq. 3.1)
  in one compiled call: the stream core's path; ``step`` is the same integration from Q.
"""

from __future__ import annotations

import dataclasses
from typing import Any, NamedTuple

import numpy as np
from scipy import linalg
from scipy.linalg import lapack

from fixture_nodes.model.mechanics.stability import Margins, NEWTON_STEPS, StabilityCriteria


def mass_matrix(mass: float, inertia: np.ndarray) -> np.ndarray:
    """[M] = diag(m U3, [I]) (eq. 3.3); ``inertia`` [kg m^2] about the CG, fixture axes."""
    m = np.zeros((6, 6))
    m[:3, :3] = mass * np.eye(3)
    m[3:, 3:] = inertia
    return m


def mass_rate_matrix(mass_rate: float, inertia_rate: np.ndarray) -> np.ndarray:
    """[dM/dt] = diag(dm/dt U3, d[I]/dt) (eq. 3.6) [kg/s, kg m^2/s]."""
    return mass_matrix(mass_rate, np.asarray(inertia_rate, dtype=float).reshape(3, 3))


def box_inertia(mass: float, size: np.ndarray) -> np.ndarray:
    """Centroidal inertia tensor [kg m^2] of a homogeneous box with edges ``size`` [m]."""
    a, b, c = np.asarray(size, dtype=float) ** 2
    return mass / 12.0 * np.diag([b + c, a + c, a + b])


def system_stiffness(configuration: np.ndarray, local_stiffness: np.ndarray) -> np.ndarray:
    """[K] = [S][K_C][S]^T (eq. 3.26); ``local_stiffness`` is (n, 3) k_x, k_y, k_z [N/m]."""
    kc = np.asarray(local_stiffness, dtype=float).ravel()
    k = (configuration * kc) @ configuration.T
    return 0.5 * (k + k.T)


@dataclasses.dataclass(frozen=True)
class Modes:
    """Undamped modes of (K, M): frequencies [Hz] ascending and M-normalised shapes."""

    frequencies: np.ndarray     # (6,) [Hz]
    shapes: np.ndarray          # (6, 6) columns: mode shapes with Phi^T M Phi = I

    @property
    def angular(self) -> np.ndarray:
        """(6,) natural angular frequencies [rad/s]."""
        return 2.0 * np.pi * self.frequencies


def modal_analysis(stiffness: np.ndarray, mass: np.ndarray) -> Modes:
    """Solve K phi = omega^2 M phi (generalised symmetric eigenproblem): LAPACK's dsygvd,
    what scipy.linalg.eigh(K, M) calls (the same numbers), called directly for finite
    float matrices (the clamp planner solves one per evaluation: eigh's argument handling
    was about 2/3 of its cost at 6 x 6); other input through eigh (its errors)."""
    k = np.asarray(stiffness)
    m = np.asarray(mass)
    if (k.dtype == m.dtype == np.float64 and k.ndim == 2 and k.shape == m.shape
            and k.shape[0] == k.shape[1] and np.isfinite(k).all() and np.isfinite(m).all()):
        eigenvalues, shapes, info = _SYGVD(k, m)
        if info != 0:       # not positive definite [M], or no convergence: eigh's words
            eigenvalues, shapes = linalg.eigh(k, m)
    else:
        eigenvalues, shapes = linalg.eigh(stiffness, mass)
    if eigenvalues[0] <= 0:
        raise ValueError(f'[K] is not positive definite (smallest eigenvalue '
                         f'{eigenvalues[0]:.3g}): the fixture does not restrain every DOF')
    return Modes(np.sqrt(eigenvalues) / (2.0 * np.pi), shapes)


_SYGVD = lapack.dsygvd    # w, v, info = dsygvd(a, b) (itype 1, jobz 'V', uplo 'L': eigh's)


def modal_damping(stiffness: np.ndarray, mass: np.ndarray, ratio,
                  modes: Modes | None = None) -> np.ndarray:
    """[C] with modal damping ratio(s) ``ratio`` (scalar or per mode): M Phi diag(2 zeta w)
    Phi^T M; ``modes`` the :func:`modal_analysis` of (K, M) when already solved."""
    modes = modes or modal_analysis(stiffness, mass)
    zeta = np.broadcast_to(np.asarray(ratio, dtype=float), (6,))
    mp = mass @ modes.shapes
    return (mp * (2.0 * zeta * modes.angular)) @ mp.T


def generalized_force(force: np.ndarray, torque: np.ndarray | None,
                      machining_point: np.ndarray, center_of_mass: np.ndarray) -> np.ndarray:
    """Q(t) = (F, Gamma + r_m x F) (eq. 3.9), (N, 6) from (N, 3) force [N], torque [N m]
    about the machining point and the machining point M [m] ((3,) or (N, 3))."""
    force = np.atleast_2d(np.asarray(force, dtype=float))
    r_m = np.asarray(machining_point, dtype=float) - np.asarray(center_of_mass, dtype=float)
    if r_m.ndim == 1:       # one point for the batch: Q = F @ [U3, skew(r)^T], one BLAS call
        x, y, z = r_m.tolist()
        arm = _FORCE_ROWS.copy()
        arm[0, 4], arm[0, 5], arm[1, 3], arm[1, 5], arm[2, 3], arm[2, 4] = z, -y, -z, x, y, -x
        out = force @ arm
    else:
        out = np.empty((force.shape[0], 6))
        out[:, :3] = force
        out[:, 3:] = _cross(np.broadcast_to(r_m, force.shape), force)
    if torque is not None and np.size(torque):
        out += np.atleast_2d(torque) @ _TORQUE_ROWS       # contiguous, unlike out[:, 3:]
    return out


_FORCE_ROWS = np.hstack((np.eye(3), np.zeros((3, 3))))
_TORQUE_ROWS = np.hstack((np.zeros((3, 3)), np.eye(3)))


def harmonic_response(stiffness: np.ndarray, mass: np.ndarray, damping: np.ndarray,
                      omega: np.ndarray, load: np.ndarray) -> np.ndarray:
    """Complex steady-state amplitude (len(omega), 6) of q for Q(t) = Re(load e^(i w t))."""
    omega = np.atleast_1d(omega)
    out = np.empty((omega.size, 6), dtype=complex)
    for j, w in enumerate(omega):
        dyn = stiffness - w * w * mass + 1j * w * damping
        out[j] = np.linalg.solve(dyn, load[j] if np.ndim(load) == 2 else load)
    return out


def periodic_response(stiffness: np.ndarray, mass: np.ndarray, damping: np.ndarray,
                      period: float, load: np.ndarray, derivatives: bool = False):
    """Steady-state response q (N, 6) to a periodic generalised force sampled uniformly
    over one ``period`` [s] ((N, 6), N samples), by superposing its Fourier harmonics.
    With ``derivatives`` it returns (q, q', q''), the velocity and acceleration of the
    same harmonics (i w and -w^2 times the amplitude)."""
    n = load.shape[0]
    spectrum = np.fft.rfft(load, axis=0)
    omega = 2.0 * np.pi * np.arange(spectrum.shape[0]) / period
    response = np.empty_like(spectrum)
    for k, w in enumerate(omega):
        response[k] = np.linalg.solve(stiffness - w * w * mass + 1j * w * damping, spectrum[k])
    q = np.fft.irfft(response, n=n, axis=0)
    if not derivatives:
        return q
    return (q, np.fft.irfft(1j * omega[:, None] * response, n=n, axis=0),
            np.fft.irfft(-(omega ** 2)[:, None] * response, n=n, axis=0))


def newmark(mass: np.ndarray, damping: np.ndarray, stiffness: np.ndarray, load: np.ndarray,
            dt: float, q0: np.ndarray | None = None, v0: np.ndarray | None = None,
            substeps: int = 1, beta: float = 0.25, gamma: float = 0.5):
    """Newmark-beta integration (average acceleration by default) of eq. 3.8.

    ``load`` (N, 6) is sampled every ``dt`` [s] and interpolated linearly for the
    ``substeps`` inner steps. Returns (q, v, a), each (N, 6), at the sample times.
    """
    load = np.asarray(load, dtype=float)
    h = dt / substeps
    q = np.zeros(6) if q0 is None else np.array(q0, dtype=float)
    v = np.zeros(6) if v0 is None else np.array(v0, dtype=float)
    a = np.linalg.solve(mass, load[0] - damping @ v - stiffness @ q)
    eff = mass + gamma * h * damping + beta * h * h * stiffness
    lu = linalg.lu_factor(eff)
    out_q, out_v, out_a = [np.empty_like(load) for _ in range(3)]
    out_q[0], out_v[0], out_a[0] = q, v, a
    for k in range(1, load.shape[0]):
        for s in range(1, substeps + 1):
            f = load[k - 1] + (load[k] - load[k - 1]) * (s / substeps)
            q_pred = q + h * v + (0.5 - beta) * h * h * a
            v_pred = v + (1.0 - gamma) * h * a
            a = linalg.lu_solve(lu, f - damping @ v_pred - stiffness @ q_pred)
            q = q_pred + beta * h * h * a
            v = v_pred + gamma * h * a
        out_q[k], out_v[k], out_a[k] = q, v, a
    return out_q, out_v, out_a


def _phi(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """phi1 = (e^x - 1)/x and phi2 = (e^x - 1 - x)/x^2, with series where |x| is small."""
    small = np.abs(x) < 1e-2
    if not small.any():             # as a rule (|lambda h| is about 0.1-1 here)
        e = np.expm1(x)
        return e / x, (e - x) / (x * x)
    xs = np.where(small, 1.0, x)
    e = np.expm1(xs)
    phi1 = np.where(small, 1 + x / 2 + x ** 2 / 6 + x ** 3 / 24 + x ** 4 / 120, e / xs)
    phi2 = np.where(small, 0.5 + x / 6 + x ** 2 / 24 + x ** 3 / 120 + x ** 4 / 720,
                    (e - xs) / (xs * xs))
    return phi1, phi2


def _prefix_scan(c: np.ndarray, decay: np.ndarray, block: int = 32) -> np.ndarray:
    """y_k = sum_(j<=k) decay^(k-j) c_j along axis 0, for all columns at once.

    Two levels: a Hillis-Steele scan inside blocks of ``block`` samples (log2(block)
    vector operations on the whole batch), the same scan over the block totals, and one
    operation that adds each block's carry-in. |decay| <= 1, so every power is bounded.
    """
    n, m = c.shape
    if n <= block:
        return _hillis_steele(c.copy(), decay)
    nb = -(-n // block)
    y = np.zeros((nb * block, m), dtype=c.dtype)
    y[:n] = c
    y = y.reshape(nb, block, m)
    power = decay.copy()
    shift = 1
    while shift < block:
        y[:, shift:] += power * y[:, :-shift]
        power = power * power
        shift *= 2
    totals = _hillis_steele(y[:, -1].copy(), power)      # power = decay^block
    carry_in = decay ** np.arange(1, block + 1)[:, None]  # (block, m)
    y[1:] += carry_in[None] * totals[:-1, None, :]
    return y.reshape(-1, m)[:n]


def _hillis_steele(y: np.ndarray, decay: np.ndarray) -> np.ndarray:
    power = decay.copy()
    shift = 1
    while shift < y.shape[0]:
        y[shift:] += power * y[:-shift]
        power = power * power
        shift *= 2
    return y


class Prediction(NamedTuple):
    """One batch of :meth:`StreamingIntegrator.predict`: (N, 6) q [m, rad], q' and q''
    (None without the derivatives), (N, 3) accelerometer signal [m/s^2] in the sensor frame
    (None without a sensor) and the batch's margins (None without criteria)."""

    motion: np.ndarray
    velocity: np.ndarray | None
    acceleration: np.ndarray | None
    accelerometer: np.ndarray | None
    margins: Margins | None


def _kernels():
    """The compiled kernels, loaded (numba) and warmed up on first use."""
    from fixture_nodes.model.mechanics import kernels
    kernels.warm_up()
    return kernels


def _real_rows(rows: np.ndarray) -> np.ndarray:
    """(k, m) complex -> (2k, m) real: Re and Im of each row in turn."""
    out = np.empty((2 * rows.shape[0], rows.shape[1]))
    out[0::2], out[1::2] = rows.real, rows.imag
    return out


def _interleave(a: np.ndarray) -> np.ndarray:
    """(r, m) complex -> (r, 2m) real with the columns Re, Im of each in turn."""
    out = np.empty((a.shape[0], 2 * a.shape[1]))
    out[:, 0::2], out[:, 1::2] = a.real, a.imag
    return out


_NO_SENSOR = (np.zeros(3), np.eye(3), np.empty((0, 3)))
_NO_CRITERIA = (np.zeros((6, 0)), np.zeros((8, 0)), 0, np.empty((1, 0)))
_NO_MARGINS = (np.empty((2, 0)), np.empty((2, 0), dtype=np.int64), np.empty(0, dtype=np.uint8))


class StreamingIntegrator:
    """Exact streaming solution of eq. 3.8 for batches of samples.

    Set the matrices with :meth:`set_system` (again whenever [M], [dM/dt], [K] or [C]
    change; the state carries over), then feed :meth:`step` consecutive batches of the
    generalised force Q (N, 6) sampled every ``dt``. Between two samples Q is taken as
    linear; the result is exact for that input and constant matrices.

    ``kernel`` is how the modal recursion runs: ``'compiled'`` (numba, :mod:`kernels`) or
    ``'scan'`` (numpy prefix scan); both give the same result to rounding.
    """

    KERNELS = ('compiled', 'scan')

    def __init__(self, dt: float, kernel: str = 'compiled'):
        if not dt > 0:
            raise ValueError(f'sample period must be > 0 s, got {dt}')
        if kernel not in self.KERNELS:
            raise ValueError(f'kernel must be one of {", ".join(self.KERNELS)}, got {kernel!r}')
        self.dt = float(dt)
        self.kernel = kernel
        if kernel == 'compiled':        # numba loads here, not with the package
            self._recursion = _kernels().modal_recursion    # warmed up: not in a batch
        self._system: dict[str, Any] | None = None
        self._fused_system: tuple | None = None   # predict()'s arguments for the system
        self._values: dict[int, np.ndarray] = {}  # its work array of criteria values, by n
        self.reset()

    def reset(self, state: np.ndarray | None = None) -> None:
        """Start again: the first sample of the next batch has the given (q, q') state."""
        self.state = np.zeros(12) if state is None else np.asarray(state, dtype=float).copy()
        self.last_load: np.ndarray | None = None   # Q at the last processed sample

    def set_system(self, mass: np.ndarray, damping: np.ndarray, stiffness: np.ndarray) -> None:
        """Use new matrices from now on: [M], [dM/dt] + [C] (velocity term), [K].

        They apply from the last processed sample on (the interval to the next batch's
        first sample already uses them).
        """
        m_inv = np.linalg.inv(mass)
        a = np.zeros((12, 12))
        a[:6, 6:] = np.eye(6)
        a[6:, :6] = -m_inv @ stiffness
        a[6:, 6:] = -m_inv @ damping
        lam, w = np.linalg.eig(a)
        sv = np.linalg.svd(w, compute_uv=False)     # cond(w) = sv[0] / sv[-1]
        if sv[0] > 1e8 * sv[-1]:
            raise ValueError('the state matrix is (nearly) defective; modal integration would '
                             'lose accuracy')
        w_inv = np.linalg.inv(w)
        upper = lam.imag > 0
        if np.count_nonzero(upper) == 6:
            # Oscillatory modes come in conjugate pairs: integrate one of each and take
            # x = 2 Re(W z); half the work.
            keep, factor = np.flatnonzero(upper), 2.0
        else:                                    # overdamped modes: keep all twelve
            keep, factor = np.arange(12), 1.0
        lam, w, w_inv = lam[keep], w[:, keep], w_inv[keep]
        h = self.dt
        decay = np.exp(lam * h)
        phi1, phi2 = _phi(lam * h)
        modal_input = w_inv[:, 6:] @ m_inv                 # b = modal_input @ Q
        # Real matrices acting on interleaved (re, im) columns, so that every product of
        # the batch loop is a real BLAS call: b = Q @ input_ri viewed as complex, and
        # x = z.view(float) @ output_ri.
        input_ri = np.empty((6, 2 * keep.size))
        input_ri[:, 0::2] = modal_input.real.T
        input_ri[:, 1::2] = modal_input.imag.T
        output_ri = np.empty((2 * keep.size, 12))
        output_ri[0::2] = factor * w.real.T
        output_ri[1::2] = -factor * w.imag.T
        # q'' = M^-1 (Q - D q' - K q) = Q @ acc_load + x @ acc_state
        acc_load = m_inv.T
        acc_state = -np.vstack((stiffness.T, damping.T)) @ m_inv.T
        # All outputs in one product: [Re z, Im z ..., Q] @ combined = [q, q', q''].
        combined = np.zeros((2 * keep.size + 6, 18))
        combined[:-6, :12] = output_ri
        combined[:-6, 12:] = output_ri @ acc_state
        combined[-6:, 12:] = acc_load
        gamma0, gamma1 = h * (phi1 - phi2), h * phi2
        # What step() uses; predict()'s own arrays are made on its first call (_fuse).
        self._system = dict(
            mass=mass, damping=damping, stiffness=stiffness, eigenvalues=lam, w_inv=w_inv,
            decay=decay, gamma0=gamma0, gamma1=gamma1, modal_input=modal_input,
            input_ri=input_ri, output_ri=output_ri, acc_load=acc_load, acc_state=acc_state,
            combined=combined, no_gamma=np.zeros(keep.size, dtype=complex),
            coefficients=np.vstack((decay, gamma0, gamma1)))
        self._fused_system = None

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the state matrix that are integrated (one per conjugate pair)."""
        if self._system is None:
            raise RuntimeError('set_system() first')
        return self._system['eigenvalues']

    def step(self, load: np.ndarray, first_interval: float | None = None):
        """Integrate one batch; returns (q, v, a), each (N, 6), at the batch's samples.

        ``first_interval`` [s] is the time from the previous batch's last sample to this
        batch's first one when it is not ``dt`` (a gap); the load is taken as linear across
        it too.
        """
        sys_ = self._system
        if sys_ is None:
            raise RuntimeError('set_system() first')
        load = np.ascontiguousarray(load, dtype=float)
        if load.ndim != 2 or load.shape[0] == 0:
            raise ValueError(f'a batch is (N >= 1, 6) generalised forces, got {load.shape}')
        b = (load @ sys_['input_ri']).view(complex)                 # (N, modes)
        z_state = sys_['w_inv'] @ self.state
        # z_0 = z_first + gamma_first b_0
        if self.last_load is None:      # first sample ever: it carries the initial state
            z_first, gamma_first = z_state, sys_['no_gamma']
        else:
            decay0, gamma0, gamma1 = sys_['decay'], sys_['gamma0'], sys_['gamma1']
            if first_interval is not None and abs(first_interval - self.dt) > 1e-12 * self.dt:
                decay0, gamma0, gamma1 = self._first_coefficients(first_interval)
            z_first = decay0 * z_state + gamma0 * (sys_['modal_input'] @ self.last_load)
            gamma_first = gamma1
        if self.kernel == 'compiled':
            operand = np.empty((load.shape[0], 2 * b.shape[1] + 6))
            self._recursion(b, sys_['coefficients'], np.vstack((z_first, gamma_first)), load,
                            operand)
            out = operand @ sys_['combined']
            x, acc = out[:, :12], out[:, 12:]
        else:
            c = np.empty_like(b)
            c[1:] = sys_['gamma0'] * b[:-1]
            c[1:] += sys_['gamma1'] * b[1:]
            c[0] = z_first + gamma_first * b[0]
            z = _prefix_scan(c, sys_['decay'])
            x = z.view(float) @ sys_['output_ri']
            acc = load @ sys_['acc_load'] + x @ sys_['acc_state']
        self.state = x[-1].copy()
        self.last_load = load[-1].copy()
        return x[:, :6], x[:, 6:], acc

    def predict(self, wrench: np.ndarray, machining_point: np.ndarray,
                center_of_mass: np.ndarray, first_interval: float | None = None, *,
                derivatives: bool = True, criteria: StabilityCriteria | None = None,
                sensor: tuple[np.ndarray, np.ndarray] | None = None) -> Prediction:
        """The whole predictor for one batch in one compiled call (:func:`kernels.predict`):
        the generalised force (eq. 3.9, as :func:`generalized_force`), :meth:`step`, the
        accelerometer signal (eq. 5.1) and the criteria's worst values (eq. 3.1, as
        :meth:`StabilityCriteria.evaluate`), the same numbers to rounding.

        ``wrench`` (N, 3) force [N] or (N, 6) force and torque [N m] about the machining
        point, fixture frame; ``machining_point`` M [m], (3,) or (N, 3); ``center_of_mass``
        (3,) [m]. ``derivatives`` False leaves out q' and q'' (only q is formed);
        ``criteria`` adds the margins of the batch; ``sensor`` (position [m], rotation
        sensor -> fixture) adds the accelerometer signal in the sensor frame (needs the
        derivatives). ``first_interval`` as in :meth:`step`.
        """
        fused = self._fused_system or self._fuse()
        wrench = np.asarray(wrench, dtype=float)
        if wrench.ndim != 2 or wrench.shape[0] == 0 or wrench.shape[1] not in (3, 6):
            raise ValueError(f'a batch is (N >= 1, 3 or 6) force (and torque), got '
                             f'{np.shape(wrench)}')
        n = wrench.shape[0]
        points = np.asarray(machining_point, dtype=float)
        if points.ndim == 1:
            points = points.reshape(1, 3)
        elif points.shape != (n, 3):
            raise ValueError(f'machining points are (3,) or ({n}, 3), got {points.shape}')
        started = self.last_load is not None
        first = fused[2]
        if started:
            if first_interval is not None and abs(first_interval - self.dt) > 1e-12 * self.dt:
                first = _real_rows(self._first_coefficients(first_interval))
        else:
            self.last_load = np.zeros(6)
        if sensor is None:
            position, rotation, accel = _NO_SENSOR
        elif not derivatives:
            raise ValueError('the accelerometer signal needs the derivatives')
        else:
            position, rotation = sensor
            accel = np.empty((n, 3))
        out = np.empty((n, 18)) if derivatives else np.empty((n, 6))
        if criteria is None:
            projection, params, code, values = _NO_CRITERIA
            worst, index, status = _NO_MARGINS
        else:
            projection, params, code = criteria.compiled_form()
            nc = params.shape[1]
            if nc not in self._values:
                self._values[nc] = np.empty((self._kernels.CHUNK, 3 * nc))
            values = self._values[nc]
            worst, index = np.empty((2, nc)), np.empty((2, nc), dtype=np.int64)
            status = np.empty(nc, dtype=np.uint8)
        self._kernels.predict(
            wrench, wrench.shape[1] == 6, points, np.asarray(center_of_mass, dtype=float),
            fused[0], fused[1], fused[3], first, fused[4], fused[5],
            fused[5] if derivatives else fused[6], self.state, self.last_load, started,
            np.asarray(position, dtype=float), np.asarray(rotation, dtype=float), projection,
            params, code, NEWTON_STEPS, *fused[7], values, out, accel, worst, index, status)
        margins = (None if criteria is None else
                   Margins(worst[0], worst[1], status, index[0], index[1]))
        if derivatives:
            return Prediction(out[:, :6], out[:, 6:12], out[:, 12:],
                              None if sensor is None else accel, margins)
        return Prediction(out, None, None, None, margins)

    def _fuse(self) -> tuple:
        """predict()'s arguments for the current system, and its work arrays."""
        sys_ = self._system
        if sys_ is None:
            raise RuntimeError('set_system() first')
        self._kernels = k = _kernels()
        combined, modal_input = sys_['combined'], sys_['modal_input']
        size = combined.shape[0]        # 2m + 6
        work = (np.empty((k.CHUNK, size)), np.empty((k.CHUNK, 6)),
                np.empty((k.CHUNK, 2 * (size - 6))), np.empty((k.CHUNK, 6)))
        forcing = np.hstack((_interleave(modal_input.T * sys_['gamma0']),
                             _interleave(modal_input.T * sys_['gamma1'])))
        self._fused_system = (sys_['input_ri'], forcing, _real_rows(sys_['coefficients']),
                              _real_rows(sys_['decay'][None, :]),
                              np.ascontiguousarray(sys_['w_inv'], dtype=complex), combined,
                              np.ascontiguousarray(combined[:, :6]), work)
        return self._fused_system

    def _first_coefficients(self, interval: float) -> np.ndarray:
        """(3, m) e^(lambda T), gamma0, gamma1 for an interval T [s] other than dt."""
        if not interval > 0:
            raise ValueError(f'interval to the batch must be > 0 s, got {interval}')
        lam_h = self.eigenvalues * interval
        phi1, phi2 = _phi(lam_h)
        return np.vstack((np.exp(lam_h), interval * (phi1 - phi2), interval * phi2))


def decoupled(mass_rate: np.ndarray, damping_ratio) -> bool:
    """Whether eq. 3.8 decouples in the undamped modes: no [dM/dt] and modal damping
    below critical (the system :func:`modal_margins` takes)."""
    zeta = np.asarray(damping_ratio, dtype=float)
    return not np.any(mass_rate) and bool(np.all((zeta >= 0) & (zeta < 1)))


# modal_margins' checked (6,) damping ratios of a scalar ratio (never written: the kernel
# reads them; the planner passes the same ratio for every evaluation of a pass).
_MODAL_ZETA: dict[float, np.ndarray] = {}


def modal_margins(load: np.ndarray, dt: float, modes: Modes, damping_ratio,
                  criteria: StabilityCriteria) -> Margins:
    """The criteria's worst values (eq. 3.1) over the response from rest to the
    generalised force ``load`` (N, 6) sampled every ``dt`` [s], for a system that
    decouples in its undamped ``modes`` (:func:`decoupled`: [dM/dt] = 0, modal damping
    ``damping_ratio`` (scalar or per mode) < 1): modal superposition with the exact
    first-order-hold recursion per mode, the criteria's maxima in the same compiled call
    (:func:`kernels.modal_margins`). The numbers of :class:`StreamingIntegrator` (whose
    state matrix has the same eigenvalues and modes) and :meth:`StabilityCriteria.evaluate`
    to rounding, without their set-up (eigenvalues of the 12 x 12 state matrix, the
    output matrices): the clamp planner's evaluation."""
    k = _kernels()
    load = np.ascontiguousarray(load, dtype=float)
    if load.ndim != 2 or load.shape[0] == 0 or load.shape[1] != 6:
        raise ValueError(f'the load is (N >= 1, 6) generalised forces, got {load.shape}')
    zeta = _MODAL_ZETA.get(damping_ratio) if isinstance(damping_ratio, float) else None
    if zeta is None:
        zeta = np.asarray(damping_ratio, dtype=float)
        zeta = np.full(6, float(zeta)) if zeta.ndim == 0 else np.ascontiguousarray(
            np.broadcast_to(zeta, (6,)))
        if not ((zeta >= 0) & (zeta < 1)).all():
            raise ValueError(f'modal damping ratios must be in [0, 1), got {zeta}')
        if isinstance(damping_ratio, float) and len(_MODAL_ZETA) < 64:
            _MODAL_ZETA[damping_ratio] = zeta
    projection, params, code = criteria.compiled_form()
    nc = params.shape[1]
    worst, index = np.empty((2, nc)), np.empty((2, nc), dtype=np.int64)
    status = np.empty(nc, dtype=np.uint8)
    k.modal_margins(load, float(dt), modes.angular, zeta,
                    np.ascontiguousarray(modes.shapes), projection, params, code,
                    NEWTON_STEPS, np.empty((k.CHUNK, 6)), np.empty((k.CHUNK, 6)),
                    np.empty((k.CHUNK, 3 * nc)), worst, index, status)
    return Margins(worst[0], worst[1], status, index[0], index[1])


def accelerometer_acceleration(position: np.ndarray, center_of_mass: np.ndarray,
                               velocity: np.ndarray, acceleration: np.ndarray) -> np.ndarray:
    """a_A = a_G + alpha x r + omega x (omega x r) (eq. 5.1), (N, 3) [m/s^2] in fixture axes.

    ``velocity`` and ``acceleration`` are (N, 6) q' and q'' (small rotations, so the angular
    velocity and acceleration are their last three components); r = accelerometer position
    minus CG [m].
    """
    r = np.asarray(position, dtype=float) - np.asarray(center_of_mass, dtype=float)
    omega, alpha = velocity[:, 3:], acceleration[:, 3:]
    return acceleration[:, :3] + _cross(alpha, r) + _cross(omega, _cross(omega, r))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Row-wise a x b of (N, 3) arrays (b may be one (3,) vector); np.cross costs ~10x more
    for a batch of a hundred rows."""
    a0, a1, a2 = a[..., 0], a[..., 1], a[..., 2]
    b0, b1, b2 = b[..., 0], b[..., 1], b[..., 2]
    return np.stack((a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0), axis=-1)
