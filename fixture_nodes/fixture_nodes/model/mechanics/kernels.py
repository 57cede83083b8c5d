"""Compiled inner loops (numba) of the predictor: the modal recursion of the streaming
integrator, the running worst values of the stability criteria, and :func:`predict`, the
whole predictor of one batch (eq. 3.9 -> 3.8 -> 5.1 -> 3.1) in one call; and of the static
model: :func:`kkt_solve`, the active-set Newton on the KKT conditions of eq. 3.19 that
:mod:`statics` runs (one call per solve; statics prepares its arguments and words its
outcome).

The recursion and the worst values are sequential loops over the samples of a batch that
numpy can only express as many whole-array operations (the prefix scan of :mod:`dynamics`,
the (N, n) arrays of :meth:`StabilityCriteria.values`); compiled, each is one pass over
the data. The dense products (modal input, outputs, criteria projection) stay BLAS calls,
made from inside the compiled code in :func:`predict` (numba calls scipy's BLAS), which
runs a batch in chunks of :data:`CHUNK` samples so that its work arrays stay in cache;
it exists because at a few hundred samples per batch the cost was the Python and numpy
calls around the kernels, not arithmetic (docs/performance.md); so did the static Newton's
steps (about 25 numpy calls each for a system of 30-40 unknowns). Compiled once per
machine (``cache=True`` keeps the machine code beside this file, or in numba's user cache
when that is not writable); docs/performance.md weighs the dependency.
"""

from __future__ import annotations

import math

import numba
from numba import types
import numpy as np

THESIS, FORCE, HERTZ = 0, 1, 2     # criterion codes of :func:`worst_margins`


@numba.njit(cache=True, nogil=True)
def modal_recursion(b, coefficients, first, load, out):
    """z_k = e^(lambda h) z_(k-1) + gamma0 b_(k-1) + gamma1 b_k per mode (the exact
    first-order-hold step), z_0 = z_first + gamma_first b_0.

    ``b`` (N, m) complex modal inputs, ``coefficients`` (3, m) the rows e^(lambda h),
    gamma0, gamma1, ``first`` (2, m) the rows z_first, gamma_first, ``load`` (N, 6);
    writes [Re z_i, Im z_i ..., load] into the rows of ``out`` (N, 2m + 6), the operand
    of one output product.
    """
    n, m = b.shape
    z = np.empty(m, dtype=np.complex128)
    for i in range(m):
        z[i] = first[0, i] + first[1, i] * b[0, i]
        out[0, 2 * i] = z[i].real
        out[0, 2 * i + 1] = z[i].imag
    for k in range(1, n):
        for i in range(m):
            z[i] = (coefficients[0, i] * z[i] + coefficients[1, i] * b[k - 1, i]
                    + coefficients[2, i] * b[k, i])
            out[k, 2 * i] = z[i].real
            out[k, 2 * i + 1] = z[i].imag
    for k in range(n):
        for j in range(6):
            out[k, 2 * m + j] = load[k, j]


@numba.njit(cache=True, nogil=True)
def worst_margins(values, params, criterion, newton_steps, worst, index, status):
    """Worst lift-off and slip value per contact over the window (eq. 3.1, the forms of
    :mod:`stability`), the first sample index of each (as np.argmax: a NaN is the worst
    value) and the worst state (0 stick, 1 slip, 2 lift-off; NaN is not a stick).

    ``values`` (N, 3n): q @ [k_x S_x, k_y S_y, S_z] per contact; ``params`` (8, n) the
    rows o_x, o_y, o_z (offsets), mu k_z, mu, and for HERTZ P, delta_z, P e [N, m, m].
    Writes ``worst`` (2, n) lift-off [m] and slip [N], ``index`` (2, n), ``status`` (n,).
    """
    _start_margins(worst, index)
    _add_margins(values, values.shape[0], 0, params, criterion, newton_steps, worst, index)
    _finish_margins(worst, status)


@numba.njit(cache=True, inline='always')
def _start_margins(worst, index):
    for c in range(worst.shape[1]):
        worst[0, c] = -math.inf
        worst[1, c] = -math.inf
        index[0, c] = 0
        index[1, c] = 0


@numba.njit(cache=True, inline='always')
def _add_margins(values, n_samples, first, params, criterion, newton_steps, worst, index):
    """Fold the first ``n_samples`` rows of ``values`` (sample indices ``first`` + k) into
    the running worst values."""
    n = params.shape[1]
    for k in range(n_samples):
        for c in range(n):
            tx = values[k, c] - params[0, c]
            ty = values[k, n + c] - params[1, c]
            dz = values[k, 2 * n + c] - params[2, c]
            tangential = math.sqrt(tx * tx + ty * ty)
            if criterion == THESIS:
                slip = tangential - params[3, c] * abs(dz)
            elif criterion == FORCE:
                slip = tangential + params[3, c] * dz
            else:
                u = -dz                       # the approach left, u_0 - d_z [m]
                normal = 0.0
                p, delta_z, pe = params[5, c], params[6, c], params[7, c]
                if u > 0.0 and p > 0.0:
                    s = math.sqrt(u / delta_z)
                    for _ in range(newton_steps):
                        s = s - ((s * s * (delta_z + pe * s) - u)
                                 / (s * (2.0 * delta_z + 3.0 * pe * s)))
                    normal = p * s * s * s
                slip = tangential - params[4, c] * normal
            _track(dz, first + k, 0, c, worst, index)
            _track(slip, first + k, 1, c, worst, index)


@numba.njit(cache=True, inline='always')
def _first_sample(z, load, modal_input, first, last_load, started):
    """z at a batch's first sample from z at the previous one: e^(lambda T) z + gamma0(T)
    b(Q_last) + gamma1(T) b(Q_0); the first sample ever keeps the state as it is."""
    if not started:
        return
    for i in range(modal_input.shape[1] // 2):
        br = 0.0
        bi = 0.0
        pr = 0.0
        pi = 0.0
        for j in range(6):
            br += load[j] * modal_input[j, 2 * i]
            bi += load[j] * modal_input[j, 2 * i + 1]
            pr += last_load[j] * modal_input[j, 2 * i]
            pi += last_load[j] * modal_input[j, 2 * i + 1]
        zr, zi = z[2 * i], z[2 * i + 1]
        z[2 * i] = (first[0, i] * zr - first[1, i] * zi + first[2, i] * pr
                    - first[3, i] * pi + first[4, i] * br - first[5, i] * bi)
        z[2 * i + 1] = (first[0, i] * zi + first[1, i] * zr + first[2, i] * pi
                        + first[3, i] * pr + first[4, i] * bi + first[5, i] * br)


@numba.njit(cache=True, inline='always')
def _advance(z, decay, previous, current, out):
    """z <- e^(lambda h) z + gamma0 b_(k-1) + gamma1 b_k per mode, into ``out`` too;
    ``previous`` holds gamma0 b_(k-1) (first 2m), ``current`` gamma1 b_k (last 2m)."""
    m = decay.shape[1]
    for i in range(m):
        cr = previous[2 * i] + current[2 * m + 2 * i]
        ci = previous[2 * i + 1] + current[2 * m + 2 * i + 1]
        zr, zi = z[2 * i], z[2 * i + 1]
        zr, zi = decay[0, i] * zr - decay[1, i] * zi + cr, decay[0, i] * zi + decay[1, i] * zr + ci
        z[2 * i] = zr
        z[2 * i + 1] = zi
        out[2 * i] = zr
        out[2 * i + 1] = zi


@numba.njit(cache=True, inline='always')
def _finish_margins(worst, status):
    for c in range(worst.shape[1]):
        status[c] = 2 if not worst[0, c] <= 0.0 else 1 if not worst[1, c] <= 0.0 else 0


@numba.njit(cache=True, inline='always')
def _track(value, k, row, c, worst, index):
    """Keep the largest value and its first index, like np.argmax (a NaN wins)."""
    if worst[row, c] != worst[row, c]:
        return
    if value > worst[row, c] or value != value:
        worst[row, c] = value
        index[row, c] = k


CHUNK = 256    # samples per pass of :func:`predict`: its work arrays stay in the L1/L2 cache

# predict()'s one signature, compiled when this module loads: the inputs of any layout and
# read-only (strided, broadcast or message views need no copy), everything else C arrays.
_IN1, _IN2 = (types.Array(types.float64, d, 'A', readonly=True) for d in (1, 2))
_C1, _C2 = types.float64[::1], types.float64[:, ::1]
_PREDICT = types.void(
    _IN2, types.boolean, _IN2, _IN1,                       # wrench, has_torque, points, CG
    _C2, _C2, _C2, _C2, types.complex128[:, ::1], _C2, _C2,  # system
    _C1, _C1, types.boolean,                               # state, last_load, started
    _IN1, _IN2, _C2, _C2, types.int64, types.int64,        # sensor, criteria
    _C2, _C2, _C2, _C2, _C2,                               # work arrays
    _C2, _C2, _C2, types.int64[:, ::1], types.uint8[::1])  # outputs


@numba.njit(_PREDICT, cache=True, nogil=True)
def predict(wrench, has_torque, points, center, modal_input, forcing, decay, first, w_inv,
            combined, outputs, state, last_load, started, sensor, rotation, projection,
            params, criterion, newton_steps, operand, load, b, q, values, out, accel, worst,
            index, status):
    """One batch of the whole predictor in one call: Q (eq. 3.9) -> modal inputs -> the
    exact first-order-hold recursion (as :func:`modal_recursion`) -> [q, q', q''] ->
    accelerometer signal (eq. 5.1) -> worst margins (eq. 3.1, as :func:`worst_margins`).

    Inputs: ``wrench`` (N, >= 3) force [N] (columns 3:6 the torque about the machining
    point [N m] when ``has_torque``), ``points`` (N, 3) or (1, 3) the machining point [m],
    ``center`` (3,) the CG [m]; the system (:class:`dynamics.StreamingIntegrator`):
    ``modal_input`` (6, 2m) b = Q @ modal_input (Re, Im of each mode), ``forcing`` (6, 4m)
    the same for gamma0 b and gamma1 b, ``decay`` (2, m) Re and Im of e^(lambda h),
    ``first`` (6, m) Re and Im of e^(lambda T), gamma0, gamma1 for the interval T to the
    first sample, ``w_inv`` (m, 12) complex, ``combined`` (2m + 6, 18) the outputs product,
    ``outputs`` the matrix of the product written to ``out`` (``combined`` or its first 6
    columns). ``state`` (12,) [q, q'] at the last sample and ``last_load`` (6,) Q there
    are read (``last_load`` only when ``started``) and overwritten with the batch's last.
    ``sensor`` (3,) and ``rotation`` (3, 3) the accelerometer position [m] and sensor-to-
    fixture rotation, used when ``accel`` has rows ((N, 3) [m/s^2], sensor frame; needs
    ``out`` with 18 columns); ``projection`` (6, 3n), ``params`` (8, n), ``criterion`` as
    :func:`worst_margins`, skipped when n = 0. Work arrays (CHUNK rows): ``operand``
    (2m + 6), ``load`` (6), ``b`` (4m), ``q`` (6), ``values`` (3n). Writes ``out`` (N, 6 or
    18), ``accel``, ``worst``, ``index``, ``status``.
    """
    n = wrench.shape[0]
    m2 = modal_input.shape[1]
    m = m2 // 2
    chunk = operand.shape[0]
    width = out.shape[1]
    n_contacts = params.shape[1]
    one_point = points.shape[0] == 1
    z = np.empty(m2)        # [Re z_i, Im z_i] at the previous sample
    carry = np.empty(m2)    # gamma0 b there, across chunks
    for i in range(m):
        re = 0.0
        im = 0.0
        for j in range(12):
            re += w_inv[i, j].real * state[j]
            im += w_inv[i, j].imag * state[j]
        z[2 * i] = re
        z[2 * i + 1] = im
    if n_contacts:
        _start_margins(worst, index)
    rx, ry, rz = 0.0, 0.0, 0.0
    for c0 in range(0, n, chunk):
        rows = min(chunk, n - c0)
        for k in range(rows):                                  # Q = (F, T + r_m x F)
            p = 0 if one_point else c0 + k
            if k == 0 or not one_point:
                rx = points[p, 0] - center[0]
                ry = points[p, 1] - center[1]
                rz = points[p, 2] - center[2]
            fx, fy, fz = wrench[c0 + k, 0], wrench[c0 + k, 1], wrench[c0 + k, 2]
            load[k, 0] = fx
            load[k, 1] = fy
            load[k, 2] = fz
            load[k, 3] = ry * fz - rz * fy
            load[k, 4] = rz * fx - rx * fz
            load[k, 5] = rx * fy - ry * fx
            if has_torque:
                load[k, 3] += wrench[c0 + k, 3]
                load[k, 4] += wrench[c0 + k, 4]
                load[k, 5] += wrench[c0 + k, 5]
        # gamma0 b_k and gamma1 b_k, so that z_k = e^(lambda h) z_(k-1) + c_k with
        # c_k = gamma0 b_(k-1) + gamma1 b_k: one product, and a short dependency chain
        np.dot(load[:rows], forcing, b[:rows])
        for k in range(rows):
            if c0 + k == 0:
                _first_sample(z, load[0], modal_input, first, last_load, started)
                for i in range(m2):
                    operand[0, i] = z[i]
            else:
                _advance(z, decay, carry if k == 0 else b[k - 1], b[k], operand[k])
            for j in range(6):
                operand[k, m2 + j] = load[k, j]
        for i in range(m2):
            carry[i] = b[rows - 1, i]
        block = out[c0:c0 + rows]
        np.dot(operand[:rows], outputs, block)                 # [q, q', q''] or q
        if accel.shape[0]:                                     # eq. 5.1, sensor frame
            sx = sensor[0] - center[0]
            sy = sensor[1] - center[1]
            sz = sensor[2] - center[2]
            for k in range(rows):
                wx, wy, wz = block[k, 9], block[k, 10], block[k, 11]
                ax, ay, az = block[k, 15], block[k, 16], block[k, 17]
                ux = wy * sz - wz * sy                 # omega x r
                uy = wz * sx - wx * sz
                uz = wx * sy - wy * sx
                gx = block[k, 12] + ay * sz - az * sy + wy * uz - wz * uy
                gy = block[k, 13] + az * sx - ax * sz + wz * ux - wx * uz
                gz = block[k, 14] + ax * sy - ay * sx + wx * uy - wy * ux
                for j in range(3):
                    accel[c0 + k, j] = (gx * rotation[0, j] + gy * rotation[1, j]
                                        + gz * rotation[2, j])
        if n_contacts:
            if width == 6:
                np.dot(block, projection, values[:rows])
            else:
                for k in range(rows):
                    for j in range(6):
                        q[k, j] = block[k, j]
                np.dot(q[:rows], projection, values[:rows])
            _add_margins(values, rows, c0, params, criterion, newton_steps, worst, index)
    if n_contacts:
        _finish_margins(worst, status)
    last = n - 1 - (n - 1) // chunk * chunk        # the last sample's row in the work arrays
    for j in range(12):
        if width == 18:
            state[j] = out[n - 1, j]
        else:
            acc = 0.0
            for i in range(m2):
                acc += operand[last, i] * combined[i, j]
            state[j] = acc
    for j in range(6):
        last_load[j] = operand[last, m2 + j]


_WINDOWS = types.int64(
    _IN2, types.Array(types.int64, 1, 'A', readonly=True), types.int64, types.int64,
    _C2, _C2, types.int64, types.int64,                    # projection, params, criterion
    types.int64[::1], types.int64[::1], types.int64[::1],  # window, first and last row
    types.float64[:, :, ::1], types.int64[:, :, ::1])      # worst values, their rows


@numba.njit(_WINDOWS, cache=True, nogil=True)
def window_margins(motion, stamps, half, window, projection, params, criterion,
                   newton_steps, segment, first_row, last_row, worst, index):
    """Worst lift-off and slip values (as :func:`worst_margins`) of each run of samples
    that fall in one window of data time: sample k is in window (stamps[k] + half) //
    window [ns]. ``motion`` (N, 6) q, any layout. Writes, per run s in order,
    ``segment[s]`` the window, ``first_row[s]`` .. ``last_row[s]`` its rows,
    ``worst[s]`` (2, n) and ``index[s]`` (2, n) the worst values and their rows; returns
    the number of runs (the arrays have room for one per window the stamps span)."""
    n = motion.shape[0]
    values = np.empty((CHUNK, projection.shape[1]))
    q = np.empty((CHUNK, 6))
    runs = 0
    for c0 in range(0, n, CHUNK):
        rows = min(CHUNK, n - c0)
        for k in range(rows):
            for j in range(6):
                q[k, j] = motion[c0 + k, j]
        np.dot(q[:rows], projection, values[:rows])
        a = 0
        while a < rows:
            key = (stamps[c0 + a] + half) // window
            if runs == 0 or key != segment[runs - 1]:
                segment[runs] = key
                first_row[runs] = c0 + a
                _start_margins(worst[runs], index[runs])
                runs += 1
            b = a + 1
            while b < rows and (stamps[c0 + b] + half) // window == key:
                b += 1
            _add_margins(values[a:b], b - a, c0 + a, params, criterion, newton_steps,
                         worst[runs - 1], index[runs - 1])
            last_row[runs - 1] = c0 + b - 1
            a = b
    return runs


# modal_margins()'s one signature, compiled when this module loads.
_MODAL = types.void(
    _C2, types.float64, _C1, _C1, _C2,                     # load, dt, omega, zeta, shapes
    _C2, _C2, types.int64, types.int64,                    # criteria
    _C2, _C2, _C2,                                         # work arrays
    _C2, types.int64[:, ::1], types.uint8[::1])            # outputs


@numba.njit(_MODAL, cache=True, nogil=True)
def modal_margins(load, dt, omega, zeta, shapes, projection, params, criterion,
                  newton_steps, b, eta, values, worst, index, status):
    """Worst margins (eq. 3.1, as :func:`worst_margins`) of the response from rest to the
    generalised force ``load`` (N, 6) sampled every ``dt`` [s] of a system whose modes
    decouple it: [dM/dt] = 0 and modal damping (eq. 3.8 in the undamped modes, eta'' +
    2 zeta w eta' + w^2 eta = phi^T Q). ``omega`` (6,) natural angular frequencies [rad/s],
    ``zeta`` (6,) damping ratios (< 1), ``shapes`` (6, 6) the M-normalised mode shapes
    (columns); the criteria as :func:`predict`'s. Each mode is the exact first-order-hold
    recursion of :func:`modal_recursion` for the state matrix's eigenvalue lambda = -zeta w
    + i w sqrt(1 - zeta^2) (one of its conjugate pair: eta = 2 Re z), so the numbers are
    :class:`dynamics.StreamingIntegrator`'s to rounding. Work arrays (CHUNK rows): ``b``
    (6) the modal forces, ``eta`` (6), ``values`` (3n). Writes ``worst`` (2, n), ``index``
    (2, n) and ``status`` (n,)."""
    n = load.shape[0]
    chunk = b.shape[0]
    nv = projection.shape[1]
    decay = np.empty(6, dtype=np.complex128)
    g0 = np.empty(6, dtype=np.complex128)
    g1 = np.empty(6, dtype=np.complex128)
    for i in range(6):
        wd = omega[i] * math.sqrt(1.0 - zeta[i] * zeta[i])
        x = complex(-zeta[i] * omega[i], wd) * dt
        decay[i] = np.exp(x)
        if abs(x) < 1e-2:                  # the series of dynamics._phi
            phi1 = 1 + x / 2 + x ** 2 / 6 + x ** 3 / 24 + x ** 4 / 120
            phi2 = 0.5 + x / 6 + x ** 2 / 24 + x ** 3 / 120 + x ** 4 / 720
        else:                              # e^x - 1 without cancellation (as np.expm1)
            half = math.sin(0.5 * x.imag)
            e = complex(math.expm1(x.real) * math.cos(x.imag) - 2.0 * half * half,
                        math.exp(x.real) * math.sin(x.imag))
            phi1 = e / x
            phi2 = (e - x) / (x * x)
        c = complex(0.0, -0.5 / wd)        # z' = lambda z + b / (lambda - conj(lambda))
        g0[i] = dt * (phi1 - phi2) * c
        g1[i] = dt * phi2 * c
    modal = np.zeros((6, nv))              # values = eta @ (Phi^T projection)
    for i in range(6):
        for j in range(6):
            for c in range(nv):
                modal[i, c] += shapes[j, i] * projection[j, c]
    z = np.zeros(6, dtype=np.complex128)
    previous = np.zeros(6)                 # b at the previous sample
    _start_margins(worst, index)
    for c0 in range(0, n, chunk):
        rows = min(chunk, n - c0)
        np.dot(load[c0:c0 + rows], shapes, b[:rows])
        for k in range(rows):
            for i in range(6):
                if c0 + k == 0:            # from rest: z_0 = 0
                    z[i] = 0.0
                else:
                    z[i] = decay[i] * z[i] + g0[i] * previous[i] + g1[i] * b[k, i]
                previous[i] = b[k, i]
                eta[k, i] = 2.0 * z[i].real
        np.dot(eta[:rows], modal, values[:rows])
        _add_margins(values, rows, c0, params, criterion, newton_steps, worst, index)
    _finish_margins(worst, status)


_WARM = False


def warm_up() -> None:
    """Load (or compile) the kernels now, on a one-sample problem, so that the first
    batch of a stream does not pay for it (about 0.4 s per process; more when the machine
    code is not cached yet)."""
    global _WARM
    if _WARM:
        return
    out = np.empty((1, 8))
    modal_recursion(np.zeros((1, 1), dtype=np.complex128), np.zeros((3, 1), dtype=np.complex128),
                    np.zeros((2, 1), dtype=np.complex128), np.zeros((1, 6)), out)
    worst, index, status = (np.empty((2, 1)), np.empty((2, 1), dtype=np.int64),
                            np.empty(1, dtype=np.uint8))
    worst_margins(np.zeros((1, 3)), np.zeros((8, 1)), THESIS, 1, worst, index, status)
    _WARM = True                # predict() has its signature: compiled at import



# --- Newton on the KKT conditions of the static model (eq. 3.19): statics._kkt_solve -------
#
# The active-set Newton of :mod:`statics` in one compiled call per solve: at 8-12 contacts
# a step in numpy was about 25 calls (25-45 us of call overhead) for a system of 30-40
# unknowns. Force vectors are (3n,) [kN] (contact i: Q_x, Q_y, P at 3i..3i+2), energies
# [mJ]; the tolerances are statics' (the ``tolerances`` vector, indexed by the T_ names).
# numpy's error model: a division by zero is inf or NaN, as in the numpy code, which the
# checks then see (a non-finite step, a failed verification), not an exception.

# How :func:`kkt_solve` ended (statics words each): before the verification (not converged)
UNSOLVABLE, NOT_CONVERGED, NOT_ROUNDED, FINISH_LIFTS_OFF = 1, 2, 3, 4
# and the verification's verdicts (0: the KKT conditions hold).
NOT_FINITE, STATIONARITY, EQUILIBRIUM, CONE_LEFT, CONE_REACHED, LIFTS_OFF, YIELD, PRESSED, \
    UNLOADS, ENERGY = range(5, 15)
# ``tolerances``: Newton's step [of the load], the finish's grid [of the load and of the
# largest nu], its stationarity target, the verification's stationarity (also the set
# correction's nu < 0), equilibrium, feasibility [of the load] and conic energy gap.
T_STEP, T_GRID, T_ROUNDING, T_STATIONARITY, T_EQUILIBRIUM, T_FEASIBILITY, T_GAP = range(7)



@numba.njit(cache=True, nogil=True, error_model='numpy')
def energy_derivatives(f, normal, tangential, spring2, dead, hessian, grad, hess):
    """Gradient (n, 3) and Hessian blocks (n, 9: row-major 3 x 3) of the energy [mJ, kN]
    N P^(5/3) + T |Q|^2 P^(-1/3) + sum_j (1/2) spring2_j f_j^2 at forces f (n, 3) (eq.
    3.11-3.13 per contact), into ``grad`` and (with ``hessian``) ``hess``. ``dead`` (n,)
    marks contacts with P = 0 = Q (lifted; their ``normal`` and ``tangential`` must be 0):
    their rows are the springs' (zero)."""
    for i in range(f.shape[0]):
        qx, qy, p0 = f[i, 0], f[i, 1], f[i, 2]
        p = 1.0 if dead[i] else p0
        q2 = qx * qx + qy * qy
        p13 = np.cbrt(p)
        a2 = 2.0 * tangential[i] / p13             # 2 T P^(-1/3)
        b = a2 / p                                  # 2 T P^(-4/3)
        hxx = a2 + spring2[i, 0]
        hyy = a2 + spring2[i, 1]
        bq2 = b * q2
        grad[i, 0] = hxx * qx
        grad[i, 1] = hyy * qy
        grad[i, 2] = 5.0 / 3.0 * normal[i] * p13 * p13 - bq2 / 6.0 + spring2[i, 2] * p0
        if hessian:
            hess[i, 0] = hxx
            hess[i, 1] = hess[i, 3] = 0.0
            hess[i, 2] = hess[i, 6] = b * qx / -3.0
            hess[i, 4] = hyy
            hess[i, 5] = hess[i, 7] = b * qy / -3.0
            hess[i, 8] = 10.0 / 9.0 * normal[i] / p13 + 2.0 / 9.0 * bq2 / p + spring2[i, 2]


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _system(configuration, free, mu, cone, lifted, at_yield):
    """The Newton system's structure on one active set: the variables v (the free
    components less the lifted contacts and the P at their yield limit), the active cones,
    the rows of v that are a P, the cones' Q_x and Q_y rows, and the constant part of the
    matrix (equilibrium rows and columns [S]_v, the cones' -mu at their P)."""
    n = mu.size
    var = np.zeros(3 * n, dtype=np.bool_)
    for k in free:
        var[k] = True
    for i in range(n):
        if lifted[i]:
            var[3 * i] = var[3 * i + 1] = var[3 * i + 2] = False
        if at_yield[i]:
            var[3 * i + 2] = False
    v = np.flatnonzero(var)
    cones = np.flatnonzero(cone)
    nv, m = v.size, cones.size
    pos = np.full(3 * n, -1, dtype=np.int64)
    for r in range(nv):
        pos[v[r]] = r
    p_rows = np.flatnonzero(v % 3 == 2)
    template = np.zeros((nv + 6 + m, nv + 6 + m))
    for r in range(nv):
        for j in range(6):
            template[r, nv + j] = template[nv + j, r] = configuration[j, v[r]]
    c_qx, c_qy = np.empty(m, dtype=np.int64), np.empty(m, dtype=np.int64)
    for j in range(m):
        i = cones[j]
        c_qx[j], c_qy[j] = pos[3 * i], pos[3 * i + 1]
        p = pos[3 * i + 2]
        if p >= 0:
            template[nv + 6 + j, p] = template[p, nv + 6 + j] = -mu[i]
    return v, cones, p_rows, c_qx, c_qy, template


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _equilibrium(configuration, x, wrench):
    """[S] x + w (6,)."""
    out = np.empty(6)
    for j in range(6):
        acc = 0.0
        for k in range(x.size):
            acc += configuration[j, k] * x[k]
        out[j] = acc + wrench[j]
    return out


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _separation(configuration, lam, i):
    """([S]^T lambda) of contact i: (x, y, z)."""
    gx, gy, gz = 0.0, 0.0, 0.0
    for r in range(6):
        gx += configuration[r, 3 * i] * lam[r]
        gy += configuration[r, 3 * i + 1] * lam[r]
        gz += configuration[r, 3 * i + 2] * lam[r]
    return gx, gy, gz


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _gradient_scale(grad, lifted):
    """The largest energy gradient component of the live contacts [mJ/kN] (>= 1e-300)."""
    scale = 0.0
    for i in range(lifted.size):
        if not lifted[i]:
            for j in range(3):
                scale = max(scale, abs(grad[i, j]))
    return max(scale, 1e-300)


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _stationarity(configuration, f, grad, lam, nu, cones, mu, v, lifted, g):
    """The Lagrangian's gradient into g (n, 3) at forces f with multipliers lambda and nu
    (m,), and its largest component on the variables v relative to the energy gradient's
    scale."""
    for i in range(f.shape[0]):
        gx, gy, gz = _separation(configuration, lam, i)
        g[i, 0] = grad[i, 0] + gx
        g[i, 1] = grad[i, 1] + gy
        g[i, 2] = grad[i, 2] + gz
    for j in range(cones.size):
        i = cones[j]
        qn = math.hypot(f[i, 0], f[i, 1])
        g[i, 0] += nu[j] * f[i, 0] / qn
        g[i, 1] += nu[j] * f[i, 1] / qn
        g[i, 2] -= nu[j] * mu[i]
    residual = 0.0
    for r in range(v.size):
        residual = max(residual, abs(g[v[r] // 3, v[r] % 3]))
    return residual / _gradient_scale(grad, lifted)


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _solve(k, rhs):
    """k x = rhs by LAPACK's dgesv (numba calls scipy's, as statics did); empty when k is
    singular or a number is not finite."""
    for value in rhs:
        if not np.isfinite(value):
            return np.empty(0)
    try:
        sol = np.linalg.solve(k, rhs)
    except Exception:       # singular, or k not finite
        return np.empty(0)
    for value in sol:
        if not np.isfinite(value):
            return np.empty(0)
    return sol


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _gauss(a, b, size, columns):
    """a[:size, :size] x = b[:size, :columns] in place by Gaussian elimination with
    partial pivoting (the solution in b); False at a zero pivot or a number not finite."""
    for c in range(size):
        p = c
        for r in range(c + 1, size):
            if abs(a[r, c]) > abs(a[p, c]):
                p = r
        pivot = a[p, c]
        if pivot == 0.0 or not math.isfinite(pivot):
            return False
        if p != c:
            for j in range(size):
                a[c, j], a[p, j] = a[p, j], a[c, j]
            for j in range(columns):
                b[c, j], b[p, j] = b[p, j], b[c, j]
        for r in range(c + 1, size):
            f = a[r, c] / pivot
            if f != 0.0:
                for j in range(c + 1, size):
                    a[r, j] -= f * a[c, j]
                for j in range(columns):
                    b[r, j] -= f * b[c, j]
    for c in range(size - 1, -1, -1):
        for j in range(columns):
            acc = b[c, j]
            for k in range(c + 1, size):
                acc -= a[c, k] * b[k, j]
            b[c, j] = acc / a[c, c]
            if not math.isfinite(b[c, j]):
                return False
    return True


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _schur_solve(k, rhs, v, cones, n):
    """The Newton system k sol = rhs of :func:`_step` by its structure: the Hessian and
    the active cone rows couple only the variables of one contact, so each contact's block
    [H_i C_i^T; C_i 0] (at most 4 x 4) is eliminated and the 6 x 6 Schur complement on the
    equilibrium rows gives lambda (the same solution as the dense LU to rounding, in a
    fraction of its O((nv + 6 + m)^3) work). Empty where a pivot is 0 or a number not
    finite (the caller then solves densely)."""
    nv, m = v.size, cones.size
    n_total = rhs.size
    cone_of = np.empty(n, dtype=np.int64)         # contact (of n) -> its cone's row
    cone_of[:] = -1
    for j in range(m):
        cone_of[cones[j]] = j
    schur = np.zeros((6, 7))                # [sum B L^-1 r | sum B L^-1 B^T]
    local = np.empty((4, 4))
    right = np.empty((4, 7))
    starts = np.empty(nv + 1, dtype=np.int64)
    groups = 0
    seen = 0
    r = 0
    while r < nv:                           # v ascending: a contact's variables adjacent
        starts[groups] = r
        i = v[r] // 3
        while r < nv and v[r] // 3 == i:
            r += 1
        groups += 1
    starts[groups] = nv
    solved = np.empty((n_total, 7))         # per group: L^-1 [r | B^T]
    for g in range(groups):
        r0, r1 = starts[g], starts[g + 1]
        s = r1 - r0
        j = cone_of[v[r0] // 3]
        size = s + (1 if j >= 0 else 0)
        for a in range(s):
            for b in range(s):
                local[a, b] = k[r0 + a, r0 + b]
            right[a, 0] = rhs[r0 + a]
            for c in range(6):
                right[a, 1 + c] = k[r0 + a, nv + c]
        if j >= 0:
            row = nv + 6 + j
            seen += 1
            for a in range(s):
                local[s, a] = k[row, r0 + a]
                local[a, s] = k[r0 + a, row]
            local[s, s] = 0.0
            right[s, 0] = rhs[row]
            for c in range(6):
                right[s, 1 + c] = 0.0
        if not _gauss(local, right, size, 7):
            return np.empty(0)
        for a in range(size):
            for c in range(7):
                solved[r0 + a if a < s else nv + 6 + j, c] = right[a, c]
        for c in range(6):                  # the equilibrium rows' columns of the group
            for a in range(s):
                e = k[nv + c, r0 + a]
                for d in range(7):
                    schur[c, d] += e * right[a, d]
    if seen != m:                           # a cone without variables: not this structure
        return np.empty(0)
    lam = np.empty((6, 1))
    a6 = np.empty((6, 6))
    for c in range(6):
        lam[c, 0] = schur[c, 0] - rhs[nv + c]
        for d in range(6):
            a6[c, d] = schur[c, 1 + d]
    if not _gauss(a6, lam, 6, 1):
        return np.empty(0)
    sol = np.empty(n_total)
    for c in range(6):
        sol[nv + c] = lam[c, 0]
    for r in range(nv):
        acc = solved[r, 0]
        for c in range(6):
            acc -= solved[r, 1 + c] * lam[c, 0]
        sol[r] = acc
    for j in range(m):
        row = nv + 6 + j
        acc = solved[row, 0]
        for c in range(6):
            acc -= solved[row, 1 + c] * lam[c, 0]
        sol[row] = acc
    for value in sol:
        if not math.isfinite(value):
            return np.empty(0)
    return sol


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _multipliers(x, normal, tangential, spring2, lifted, cones, v, c_qx, c_qy, template,
                 grad, hess):
    """nu (m,) of the active cones that best satisfy stationarity at x (least squares with
    lambda, by the normal equations): the start of Newton, not a result (its Hessian holds
    the cones' curvature)."""
    m, nv = cones.size, v.size
    if m == 0:
        return np.zeros(0)
    f = x.reshape((x.size // 3, 3))
    energy_derivatives(f, normal, tangential, spring2, lifted, False, grad, hess)
    jac = template[:nv, nv:].copy()
    for j in range(m):
        i = cones[j]
        qn = math.hypot(f[i, 0], f[i, 1])
        if qn <= 0.0:
            return np.zeros(m)
        jac[c_qx[j], 6 + j] = f[i, 0] / qn
        jac[c_qy[j], 6 + j] = f[i, 1] / qn
    g_v = np.empty(nv)
    for r in range(nv):
        g_v[r] = -grad[v[r] // 3, v[r] % 3]
    sol = _solve(np.dot(jac.T, jac), np.dot(jac.T, g_v))
    if sol.size == 0:
        return np.zeros(m)
    return np.maximum(sol[6:], 0.0)


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _step(configuration, wrench, x, nu, normal, tangential, spring2, lifted, mu, cones, v,
          c_qx, c_qy, template, grad, hess, structured):
    """One Newton step at (x, nu): the solution [dx on the variables, lambda, nu (m,) of
    the active cones] of stationarity, equilibrium and the active cones linearised; empty
    when the system is singular or not finite."""
    m, nv = cones.size, v.size
    f = x.reshape((x.size // 3, 3))
    energy_derivatives(f, normal, tangential, spring2, lifted, True, grad, hess)
    k = template.copy()
    rhs = np.empty(nv + 6 + m)
    for j in range(m):
        i = cones[j]
        qx, qy = f[i, 0], f[i, 1]
        qn = math.hypot(qx, qy)
        if qn <= 0.0:
            return np.empty(0)
        ux, uy = qx / qn, qy / qn
        # Curvature of the active cone |Q_i| - mu P_i: nu_i (I - u u^T) / |Q_i|.
        w = nu[j] / qn
        hess[i, 0] += w * uy * uy
        hess[i, 4] += w * ux * ux
        hess[i, 1] = hess[i, 3] = -w * ux * uy
        row = nv + 6 + j
        k[row, c_qx[j]] = k[c_qx[j], row] = ux
        k[row, c_qy[j]] = k[c_qy[j], row] = uy
        rhs[row] = mu[i] * f[i, 2] - qn
    for r in range(nv):                 # the Hessian block of each contact's variables
        i, a = v[r] // 3, v[r] % 3
        for c in range(max(r - 2, 0), min(r + 3, nv)):
            if v[c] // 3 == i:
                k[r, c] = hess[i, 3 * a + v[c] % 3]
        rhs[r] = -grad[i, a]
    residual = _equilibrium(configuration, x, wrench)
    for j in range(6):
        rhs[nv + j] = -residual[j]
    if structured:
        sol = _schur_solve(k, rhs, v, cones, lifted.size)
        if sol.size:
            return sol
    return _solve(k, rhs)


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _newton(configuration, wrench, x, nu, normal, tangential, spring2, lifted, mu, cones,
            v, p_rows, c_qx, c_qy, template, grad, hess, tolerance, max_iterations):
    """Newton from (x, nu) until the largest step is below ``tolerance`` [kN], each step
    cut so that every live P stays > 0: (x, lambda, nu, iterations, converged)."""
    nv = v.size
    lam = np.zeros(6)
    for it in range(1, max_iterations + 1):
        sol = _step(configuration, wrench, x, nu, normal, tangential, spring2, lifted, mu,
                    cones, v, c_qx, c_qy, template, grad, hess, True)
        if sol.size == 0:
            return x, lam, nu, it, False
        lam, nu = sol[nv:nv + 6], sol[nv + 6:]
        step = 1.0
        largest = 0.0
        for r in range(nv):
            largest = max(largest, abs(sol[r]))
        for r in p_rows:
            if sol[r] < 0:
                step = min(step, 0.9 * (x[v[r]] / -sol[r]))
        x = x.copy()
        for r in range(nv):
            x[v[r]] += step * sol[r]
        if step == 1.0 and largest <= tolerance:
            return x, lam, nu, it, True
    return x, lam, nu, max_iterations, False


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _start(x, free, x_fixed, clamp_mask, lifted, at_yield, yield_force, load):
    """x (3n,) [kN] with the fixed components, the active bounds and P > 0 imposed."""
    out = x_fixed.copy()
    for k in free:
        out[k] = x[k]
    floor = 1e-6 * load
    for i in range(clamp_mask.size):
        if lifted[i]:
            out[3 * i] = out[3 * i + 1] = out[3 * i + 2] = 0.0
        if at_yield[i]:
            out[3 * i + 2] = yield_force[i]
        if not lifted[i] and not clamp_mask[i] and out[3 * i + 2] < floor:
            out[3 * i + 2] = floor
    return out


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _snap(values, scale, grid):
    """``values`` rounded to 2^floor(log2(grid x scale)) (half to even, as np.round)."""
    if not scale > 0 or not np.isfinite(scale):
        return values.copy()
    h = 2.0 ** np.floor(np.log2(grid * scale))
    return np.rint(values / h) * h


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _live(coefficient, lifted):
    out = coefficient.copy()
    for i in range(lifted.size):
        if lifted[i]:
            out[i] = 0.0
    return out


@numba.njit(cache=True, nogil=True, error_model='numpy')
def kkt_correct(configuration, mu, no_friction, clamp_mask, x, lam, nu, active, load,
                tolerances, new):
    """The active set (rows cone, lifted, at yield of ``active`` (3, n)) after Newton
    converged at x (3n,) [kN] with multipliers lambda (6,) and nu (n,): cones with nu_i < 0
    released, cones exceeded added, lifted locators that [S]^T lambda presses (outside the
    dual cone) put back in contact; into ``new`` (3, n). False when nothing changes."""
    n = mu.size
    g_tol = 0.0
    for i in range(n):
        g_tol = max(g_tol, abs(nu[i]))
    g_tol = tolerances[T_STATIONARITY] * max(g_tol, 1e-300)
    tol = tolerances[T_FEASIBILITY] * load
    changed = False
    for i in range(n):
        cone, lifted = active[0, i], active[1, i]
        c = cone and not nu[i] < -g_tol
        q = math.hypot(x[3 * i], x[3 * i + 1])
        if not no_friction[i] and not lifted and q - mu[i] * x[3 * i + 2] > tol:
            c = True
        lift = lifted
        if lifted and not clamp_mask[i]:
            gx, gy, gz = _separation(configuration, lam, i)
            gq = 0.0 if no_friction[i] else math.hypot(gx, gy)
            lift = mu[i] * gq <= gz
        new[0, i], new[1, i], new[2, i] = c, lift, active[2, i]
        changed |= c != cone or lift != lifted
    return changed


@numba.njit(cache=True, nogil=True, error_model='numpy')
def _verify(configuration, wrench, x, lam, nu, grad, g_lagr, stationarity, active, mu,
            no_friction, clamp_mask, yield_force, normal, tangential, spring2, load,
            reference_energy, tolerances, info, values):
    """0 when x satisfies the KKT conditions of (3.19) (so it is the optimum: the problem
    is convex), else the verdict (``info[0]`` the contact, ``values`` the numbers the
    message gives): stationarity on the variables (``g_lagr`` (n, 3) the Lagrangian's
    gradient, ``stationarity`` its largest relative to the energy gradient ``grad``),
    equilibrium, nu_i >= 0 on the active cones, the inactive cones and bounds strictly
    satisfied, the dual cone at a lifted locator ([S]^T lambda separates it), the sign at
    the yield limit, and the energy not above ``reference_energy`` [mJ] (the conic
    solution's; NaN: none) beyond the certified gap."""
    n = mu.size
    cone, lifted, at_yield = active[0], active[1], active[2]
    for value in x:
        if not np.isfinite(value):
            return NOT_FINITE
    for value in lam:
        if not np.isfinite(value):
            return NOT_FINITE
    if not np.isfinite(stationarity):
        return NOT_FINITE
    values[0] = stationarity
    if stationarity > tolerances[T_STATIONARITY]:
        return STATIONARITY
    residual = _equilibrium(configuration, x, wrench)
    values[0] = math.sqrt(np.sum(residual * residual)) / load
    if values[0] > tolerances[T_EQUILIBRIUM]:
        return EQUILIBRIUM
    g_tol = tolerances[T_STATIONARITY] * _gradient_scale(grad, lifted)
    tol = tolerances[T_FEASIBILITY] * load
    worst, info[0] = math.inf, -1          # the first smallest nu of the active cones
    for i in range(n):
        if cone[i] and nu[i] < worst:
            worst, info[0] = nu[i], i
    if info[0] >= 0 and worst < -g_tol:
        return CONE_LEFT
    worst, info[0] = -math.inf, -1         # the inactive cones: the first largest excess
    for i in range(n):
        if not cone[i] and not lifted[i] and not no_friction[i]:
            over = math.hypot(x[3 * i], x[3 * i + 1]) - mu[i] * x[3 * i + 2]
            if over > worst:
                worst, info[0] = over, i
    if info[0] >= 0 and worst > tol:
        return CONE_REACHED
    worst, info[0] = math.inf, -1          # the live free normal forces: P > 0, P <= P_y
    above = -math.inf
    for i in range(n):
        if not clamp_mask[i] and not lifted[i] and not at_yield[i]:
            if x[3 * i + 2] < worst:
                worst, info[0] = x[3 * i + 2], i
            above = max(above, x[3 * i + 2] - yield_force[i])
    if info[0] >= 0 and worst <= 0.0:
        return LIFTS_OFF
    if above > tol:
        return YIELD
    for i in range(n):                     # a lifted locator: [S]^T lambda in the dual cone
        if lifted[i] and not clamp_mask[i]:
            gx, gy, gz = _separation(configuration, lam, i)
            gq = 0.0 if no_friction[i] else math.hypot(gx, gy)
            if mu[i] * gq > gz + g_tol:
                info[0] = i
                return PRESSED
    for i in range(n):
        if at_yield[i] and g_lagr[i, 2] > g_tol:
            return UNLOADS
    if not np.isnan(reference_energy):     # the energy as statics._energy_and_gradient's
        energy = 0.0
        for i in range(n):
            qx, qy, p = x[3 * i], x[3 * i + 1], max(x[3 * i + 2], 1e-12)
            p13 = np.cbrt(p)
            energy += (normal[i] * p * (p13 * p13) + tangential[i] * (qx * qx + qy * qy) / p13
                       + 0.5 * spring2[i, 0] * qx * qx + 0.5 * spring2[i, 1] * qy * qy
                       + 0.5 * spring2[i, 2] * x[3 * i + 2] * x[3 * i + 2])
        values[1] = energy
        if energy > reference_energy + tolerances[T_GAP] * max(abs(reference_energy), 1e-12):
            return ENERGY
    return 0


@numba.njit(cache=True, nogil=True, error_model='numpy')
def kkt_solve(configuration, wrench, free, x_fixed, normal, tangential, spring2, mu,
              no_friction, clamp_mask, yield_force, load, x, active, max_changes,
              max_iterations, finish_steps, reference_energy, tolerances, x_out, lam_out,
              nu_out, active_out, info, values):
    """Newton on the KKT conditions of (3.19) from x (3n,) [kN] on ``active`` (3, n: rows
    cone, lifted, at yield), as statics._kkt_solve describes: Newton (at most
    ``max_iterations`` steps, from least-squares cone multipliers); where the converged
    point has a cone multiplier < 0, a cone exceeded or a lifted locator pressed, up to
    ``max_changes`` corrected active sets (:func:`kkt_correct`), Newton going on from that
    point; then the canonical finish (the point and multipliers rounded to the grid, at
    most ``finish_steps`` steps until stationarity is at rounding) and the verification
    (:func:`_verify`). The problem: [S] (6, 3n), the weight wrench [kN, kN m], the free
    components, the fixed ones in ``x_fixed``, the energy coefficients, friction, the
    clamps, yield limits [kN] (inf: none), the applied load [kN]. Writes the point, lambda
    (6,), nu (n,) and the final active set, ``info`` (3,) = (contact of the verdict,
    iterations, set changes), ``values`` (2,) the verdict's numbers; returns the outcome
    (0: verified; the codes above)."""
    n = mu.size
    x_out[:] = x
    lam_out[:] = 0.0
    nu_out[:] = 0.0
    info[:] = 0
    values[:] = 0.0
    cone, lifted, at_yield = active[0].copy(), active[1].copy(), active[2].copy()
    grad, hess, g = np.empty((n, 3)), np.empty((n, 9)), np.zeros((n, 3))
    v, cones, p_rows, c_qx, c_qy, template = _system(configuration, free, mu, cone, lifted,
                                                     at_yield)
    if v.size < 6 + cones.size:        # a square system needs as many variables as equations
        return UNSOLVABLE
    x1 = _start(x, free, x_fixed, clamp_mask, lifted, at_yield, yield_force, load)
    normal_l, tangential_l = _live(normal, lifted), _live(tangential, lifted)
    correct = np.empty((3, n), dtype=np.bool_)
    while True:
        nu1 = _multipliers(x1, normal_l, tangential_l, spring2, lifted, cones, v, c_qx, c_qy,
                           template, grad, hess)
        x1, lam1, nu1, it, ok = _newton(configuration, wrench, x1, nu1, normal_l,
                                        tangential_l, spring2, lifted, mu, cones, v, p_rows,
                                        c_qx, c_qy, template, grad, hess,
                                        tolerances[T_STEP] * load, max_iterations)
        info[1] += it
        if not ok:
            x_out[:] = x1
            nu_out[:] = 0.0
            return NOT_CONVERGED
        nu_out[:] = 0.0
        nu_out[cones] = nu1
        if info[2] >= max_changes:
            break
        active_out[0], active_out[1], active_out[2] = cone, lifted, at_yield
        if not kkt_correct(configuration, mu, no_friction, clamp_mask, x1, lam1, nu_out,
                           active_out, load, tolerances, correct):
            break
        info[2] += 1
        cone, lifted = correct[0].copy(), correct[1].copy()
        v, cones, p_rows, c_qx, c_qy, template = _system(configuration, free, mu, cone,
                                                         lifted, at_yield)
        if v.size < 6 + cones.size:
            x_out[:] = x1
            lam_out[:] = lam1
            return UNSOLVABLE
        x1 = _start(x1, free, x_fixed, clamp_mask, lifted, at_yield, yield_force, load)
        normal_l, tangential_l = _live(normal, lifted), _live(tangential, lifted)
    # The canonical finish: from the converged point rounded to the grid.
    x2 = _start(_snap(x1, load, tolerances[T_GRID]), free, x_fixed, clamp_mask, lifted,
                at_yield, yield_force, load)
    largest = 0.0
    for value in nu1:
        largest = max(largest, abs(value))
    nu2 = _snap(nu1, largest, tolerances[T_GRID])
    nv = v.size
    lam = np.zeros(6)
    stationarity = math.inf
    it2 = 0
    for it2 in range(1, finish_steps + 1):
        sol = _step(configuration, wrench, x2, nu2, normal_l, tangential_l, spring2, lifted,
                    mu, cones, v, c_qx, c_qy, template, grad, hess, False)
        if sol.size == 0:
            info[1] += it2
            nu_out[:] = 0.0
            x_out[:] = x2
            return NOT_ROUNDED
        lam, nu2 = sol[nv:nv + 6], sol[nv + 6:]
        x2 = x2.copy()
        for r in range(nv):
            x2[v[r]] += sol[r]
        for i in range(n):
            if not clamp_mask[i] and not lifted[i] and not at_yield[i] and x2[3 * i + 2] <= 0:
                info[1] += it2
                nu_out[:] = 0.0
                x_out[:] = x2
                lam_out[:] = lam
                return FINISH_LIFTS_OFF
        f = x2.reshape((n, 3))
        energy_derivatives(f, normal_l, tangential_l, spring2, lifted, False, grad, hess)
        stationarity = _stationarity(configuration, f, grad, lam, nu2, cones, mu, v, lifted, g)
        if stationarity <= tolerances[T_ROUNDING]:
            break
    info[1] += it2
    x_out[:] = x2
    lam_out[:] = lam
    nu_out[:] = 0.0
    nu_out[cones] = nu2
    active_out[0], active_out[1], active_out[2] = cone, lifted, at_yield
    return _verify(configuration, wrench, x_out, lam_out, nu_out, grad, g, stationarity,
                   active_out, mu, no_friction, clamp_mask, yield_force, normal, tangential,
                   spring2, load, reference_energy, tolerances, info, values)


@numba.njit(cache=True, nogil=True, error_model='numpy')
def kkt_guess(x, clamp_mask, no_friction, mu, yield_force, load, tolerance, lift, out):
    """The active set of a point x (3n,) [kN] into ``out`` (3, n: cone, lifted, at yield),
    as statics._Kkt.guess says: cones with |Q| >= (1 - tolerance) mu P (and |Q| > 0),
    free normal forces at most ``lift`` x the load [kN] lifted (a clamp with P <= 0 too)
    or within ``tolerance`` of the yield limit P_y."""
    for i in range(mu.size):
        p = x[3 * i + 2]
        q = math.hypot(x[3 * i], x[3 * i + 1])
        if clamp_mask[i]:
            lifted = p <= 0.0
            out[2, i] = False
        else:
            lifted = p <= lift * load
            out[2, i] = not lifted and p >= (1.0 - tolerance) * yield_force[i]
        out[1, i] = lifted
        out[0, i] = (not no_friction[i] and not lifted and q >= (1.0 - tolerance) * mu[i] * p
                     and q > 0)


@numba.njit(cache=True, nogil=True, error_model='numpy')
def static_solution(forces, residual, radius, modulus, element, mu, yield_force, normal,
                    tangential, spring, applied, residual_tolerance, p_out, q_out,
                    element_out, friction_out, roots, values):
    """The checks every static solution passes (statics._acceptable: finite, equilibrium
    ``residual`` |S f + w| [N] <= ``residual_tolerance`` x max(``applied``, 1 N),
    compression P >= -tol and the friction cone |Q| - mu P <= tol, tol = 1e-6 x max(applied,
    1 N)) and the StaticSolution fields of ``forces`` (3n,) [N] but the cube roots: P (n,)
    (clipped at 0), Q (n, 2), the element deflection f / k_f (n, 3) [m], |Q| / (mu P) (0
    where P = 0), and ``roots`` (3, n) the radicands of the contact radius a = (3 P R /
    4 E*)^(1/3), the Hertz approach (eq. 3.10) and the yield utilisation (P / P_y)^(1/3):
    the caller takes np.cbrt of them (numba's cube root is not numpy's to the last bit);
    ``values[0]`` the complementary energy [mJ] (statics._energy_and_gradient's, to
    rounding). Returns whether the checks hold."""
    n = mu.size
    scale = max(applied, 1.0)
    tol = 1e-6 * scale
    ok = np.isfinite(residual) and residual <= residual_tolerance * scale
    energy = 0.0
    for i in range(n):
        qx, qy, pz = forces[3 * i], forces[3 * i + 1], forces[3 * i + 2]
        if not (np.isfinite(qx) and np.isfinite(qy) and np.isfinite(pz)):
            ok = False
        q_norm = math.hypot(qx, qy)
        if not (pz >= -tol and q_norm - mu[i] * pz <= tol):
            ok = False
        # The energy in solver units (kN, mJ), as statics._energy_and_gradient's terms.
        xq, yq, zp = qx / 1.0e3, qy / 1.0e3, pz / 1.0e3
        pc = max(zp, 1e-12)
        p13 = np.cbrt(pc)
        energy += (normal[i] * pc * (p13 * p13) + tangential[i] * (xq * xq + yq * yq) / p13
                   + spring[i, 0] * xq * xq + spring[i, 1] * yq * yq + spring[i, 2] * zp * zp)
        p = max(pz, 0.0)
        p_out[i] = p
        q_out[i, 0], q_out[i, 1] = qx, qy
        friction_out[i] = q_norm / (mu[i] * p) if p > 0 else 0.0
        roots[0, i] = 0.75 * p * radius[i] / modulus[i]
        roots[1, i] = 9.0 * p * p / (16.0 * radius[i] * modulus[i] ** 2)
        roots[2, i] = p / yield_force[i]
        element_out[i, 0] = qx / element[i, 0]
        element_out[i, 1] = qy / element[i, 1]
        element_out[i, 2] = pz / element[i, 2]
    values[0] = energy
    return ok


def warm_up_newton() -> None:
    """Load (or compile: about 20 s once per machine, cached beside this file) the static
    Newton's kernels now, on a one-contact problem (no system to solve: only the types
    matter). They are compiled for the arrays statics passes (C-contiguous float64, int64
    and bool), on their first call otherwise."""
    n = 1
    f, b = np.ones((n, 3)), np.zeros(n, dtype=np.bool_)
    energy_derivatives(f, np.zeros(n), np.zeros(n), f, b, True, f.copy(), np.zeros((n, 9)))
    active = np.zeros((3, n), dtype=np.bool_)
    kkt_correct(np.zeros((6, 3 * n)), np.zeros(n), b, b, np.zeros(3 * n), np.zeros(6),
                np.zeros(n), active, 1.0, np.zeros(7), active.copy())
    kkt_solve(np.zeros((6, 3 * n)), np.zeros(6), np.arange(3 * n), np.zeros(3 * n),
              np.zeros(n), np.zeros(n), f, np.zeros(n), b, b, np.zeros(n), 1.0,
              np.zeros(3 * n), active, 0, 1, 1, math.nan, np.zeros(7), np.zeros(3 * n),
              np.zeros(6), np.zeros(n), active.copy(), np.zeros(3, dtype=np.int64),
              np.zeros(2))
