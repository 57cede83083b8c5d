"""Compiled inner loops of the predictor (numba): the modal recursion of the streaming
integrator, the running worst values of the stability criteria, and :func:`predict`, the
whole predictor of one batch (eq. 3.9 -> 3.8 -> 5.1 -> 3.1) in one call.

The recursion and the worst values are sequential loops over the samples of a batch that
numpy can only express as many whole-array operations (the prefix scan of :mod:`dynamics`,
the (N, n) arrays of :meth:`StabilityCriteria.values`); compiled, each is one pass over
the data. The dense products (modal input, outputs, criteria projection) stay BLAS calls,
made from inside the compiled code in :func:`predict` (numba calls scipy's BLAS), which
runs a batch in chunks of :data:`CHUNK` samples so that its work arrays stay in cache;
it exists because at a few hundred samples per batch the cost was the Python and numpy
calls around the kernels, not arithmetic (docs/performance.md). Compiled once per machine
(``cache=True`` keeps the machine code beside this file, or in numba's user cache when
that is not writable); docs/performance.md weighs the dependency.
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
