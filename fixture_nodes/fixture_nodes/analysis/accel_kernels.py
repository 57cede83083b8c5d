"""Compiled inner loops (numba) of the live accelerometer comparison
(:mod:`fixture_nodes.analysis.accel_comparison`): the check of a batch's samples, and the
pairing of one measured with one predicted batch together with the window's statistics,
in one call per batch pair.

At 100 to 1,200 samples per batch the comparison's cost was the ~30 numpy calls per batch
around very little arithmetic (docs/performance.md, issue #17); compiled, a batch is one
pass over its samples. The floats are those of the numpy formulation they replace: the
stamps t0 + k dt, the nearest measured index round((t - t_m0) / dt_m) (half to even), the
squares (m - p)^2 after the difference, and each sum row after row in order (as numpy
reduces along the first axis), so that the comparison does not depend on how it is
computed. Compiled once per machine (``cache=True``, as the predictor's kernels).

The store of paired samples is plain arrays owned by the comparator: stamps ``t`` (cap,)
[s], squares ``sq`` (cap, 9) (m^2, p^2, (m - p)^2 per axis [m^2/s^4]), the chunks (one per
batch pair that paired) as rows [first, end) of the store in ``chunks`` (ccap, 2) with
their sums in ``sums`` (ccap, 9), and ``state`` (4,) int64: the first chunk in the window,
the chunk tail, the samples in the window, the sample tail.
"""

from __future__ import annotations

import math

import numba
import numpy as np

HEAD, TAIL, COUNT, END = 0, 1, 2, 3       # the rows of ``state``
# ``result`` (14,): the stamp of the last pair [s], the samples in the window, the RMS
# of m, p and m - p per axis [m/s^2] and the relative error per axis.
RESULT = 14
EXPONENT = np.uint64(0x7FF0000000000000)      # all ones in a float64: inf or NaN


@numba.njit(cache=True, nogil=True)
def all_finite(a):
    """No NaN or inf in the C-contiguous float64 array ``a``: no element whose exponent
    bits are all ones (an integer test over the whole array, which the compiler
    vectorises: 4 x faster than math.isfinite per element)."""
    bits = a.reshape(-1).view(np.uint64)
    bad = False
    for i in range(bits.shape[0]):
        bad |= (bits[i] & EXPONENT) == EXPONENT
    return not bad


@numba.njit(cache=True, nogil=True)
def pair_batches(tm0, dtm, am, tp0, dtp, ap, window, t, sq, chunks, sums, state, result):
    """Pair the predicted batch (first stamp ``tp0`` [s], period ``dtp`` [s], ``ap`` (n, 3))
    with the measured one (``tm0``, ``dtm``, ``am``): each predicted sample with the
    measured sample nearest in time, within half a measured period; append the pairs to
    the store as one chunk, and if there were any, drop the pairs stamped more than
    ``window`` [s] before the last one and write the window's statistics into
    ``result``. Returns the number of pairs, or -1 (nothing done) when the store has no
    room for n more samples and one more chunk."""
    n_m = am.shape[0]
    first = state[END]
    if first + ap.shape[0] > t.shape[0] or state[TAIL] >= chunks.shape[0]:
        return -1
    s = first
    for k in range(ap.shape[0]):
        tk = tp0 + dtp * k
        i = np.rint((tk - tm0) / dtm)
        if i < 0:
            continue
        if i >= n_m:
            break       # the stamps increase, so do the indices: the pairs are one range
        m_row = int(i)
        t[s] = tk
        for j in range(3):
            m = am[m_row, j]
            p = ap[k, j]
            d = m - p
            sq[s, j] = m * m
            sq[s, 3 + j] = p * p
            sq[s, 6 + j] = d * d
        s += 1
    if s == first:
        return 0
    c = state[TAIL]
    chunks[c, 0] = first
    chunks[c, 1] = s
    _sum_rows(sq, first, s, sums, c)
    state[TAIL] = c + 1
    state[END] = s
    _window(window, t, sq, chunks, sums, state, result)
    return s - first


@numba.njit(cache=True, nogil=True, inline='always')
def _sum_rows(sq, first, end, sums, row):
    """sums[row] = the rows [first, end) of ``sq`` added in order."""
    for j in range(9):
        sums[row, j] = sq[first, j]
    for r in range(first + 1, end):
        for j in range(9):
            sums[row, j] += sq[r, j]


@numba.njit(cache=True, nogil=True, inline='always')
def _window(window, t, sq, chunks, sums, state, result):
    """Drop the chunks before the window of the last pair, trim the oldest one to it
    (its sum added again over what is left), and the statistics over what remains."""
    h, c = state[HEAD], state[TAIL]
    t_end = t[chunks[c - 1, 1] - 1]
    start = t_end - window
    while h < c - 1 and t[chunks[h, 1] - 1] < start:     # (the last chunk ends at t_end)
        h += 1
    first, end = chunks[h, 0], chunks[h, 1]
    if t[first] < start:
        i = first
        while i < end - 1 and t[i] < start:     # the first stamp >= start
            i += 1
        chunks[h, 0] = i
        _sum_rows(sq, i, end, sums, h)
    state[HEAD] = h
    count = chunks[c - 1, 1] - chunks[h, 0]
    state[COUNT] = count
    result[0] = t_end
    result[1] = count
    for j in range(9):
        total = sums[h, j]
        for r in range(h + 1, c):
            total += sums[r, j]
        result[2 + j] = math.sqrt(total / count)
    for j in range(3):
        m, e = result[2 + j], result[8 + j]
        result[11 + j] = e / m if m > 0 else math.inf


def warm_up() -> None:
    """Load (or compile, a few seconds once per machine) the kernels now, for the arrays
    the comparator passes (C-contiguous float64 and int64), so that the first batch of a
    stream does not pay for it."""
    a = np.zeros((1, 3))
    all_finite(a)
    state = np.zeros(4, dtype=np.int64)
    pair_batches(0.0, 1.0, a, 0.0, 1.0, a, 1.0, np.empty(1), np.empty((1, 9)),
                 np.empty((1, 2), dtype=np.int64), np.empty((1, 9)), state,
                 np.empty(RESULT))
