"""Compiled inner loops of the predictor (numba): the modal recursion of the streaming
integrator and the running worst values of the stability criteria.

Both are sequential loops over the samples of a batch that numpy can only express as many
whole-array operations (the prefix scan of :mod:`dynamics`, the (N, n) arrays of
:meth:`StabilityCriteria.values`); compiled, each is one pass over the data. The dense
products around them (modal input, outputs) stay BLAS calls. Compiled once per machine
(``cache=True`` keeps the machine code beside this file, or in numba's user cache when
that is not writable); docs/performance.md weighs the dependency.
"""

from __future__ import annotations

import math

import numba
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
    n_samples = values.shape[0]
    n = params.shape[1]
    for c in range(n):
        worst[0, c] = -math.inf
        worst[1, c] = -math.inf
        index[0, c] = 0
        index[1, c] = 0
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
            _track(dz, k, 0, c, worst, index)
            _track(slip, k, 1, c, worst, index)
    for c in range(n):
        status[c] = 2 if not worst[0, c] <= 0.0 else 1 if not worst[1, c] <= 0.0 else 0


@numba.njit(cache=True, inline='always')
def _track(value, k, row, c, worst, index):
    """Keep the largest value and its first index, like np.argmax (a NaN wins)."""
    if worst[row, c] != worst[row, c]:
        return
    if value > worst[row, c] or value != value:
        worst[row, c] = value
        index[row, c] = k


_WARM = False


def warm_up() -> None:
    """Load (or compile) both kernels now, on a one-sample problem, so that the first
    batch of a stream does not pay for it (about 0.4 s per process; more when the machine
    code is not cached yet)."""
    global _WARM
    if _WARM:
        return
    out = np.empty((1, 8))
    modal_recursion(np.zeros((1, 1), dtype=np.complex128), np.zeros((3, 1), dtype=np.complex128),
                    np.zeros((2, 1), dtype=np.complex128), np.zeros((1, 6)), out)
    worst_margins(np.zeros((1, 3)), np.zeros((8, 1)), THESIS, 1, np.empty((2, 1)),
                  np.empty((2, 1), dtype=np.int64), np.empty(1, dtype=np.uint8))
    _WARM = True
