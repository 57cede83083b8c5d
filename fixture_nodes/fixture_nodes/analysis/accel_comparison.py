"""The measured accelerometer signal against the predicted one, live: samples of the two
streams paired by stamp, and over a running window the RMS of each axis, measured and
predicted, the RMS of their difference and the relative error (what accel_monitor_node
publishes). Plain data: batches of (n, 3) accelerations [m/s^2], the first stamp and the
sample period [s]."""

from __future__ import annotations

from collections import deque
import dataclasses
import math
from types import ModuleType

import numpy as np

# [s] of data a batch waits for the other stream at most: older batches of a stream whose
# partner does not come (no dynamics node, no accelerometer) are dropped, so that the
# waiting batches stay bounded (a fast replay's predicted stream lags the measured one by
# a few seconds of data at most).
MAX_WAIT = 30.0


@dataclasses.dataclass(frozen=True)
class ComparisonWindow:
    """The comparison over the last ``window`` [s] of paired samples, up to ``end`` [s]
    (the stamp of the last pair). Per axis (3,): RMS [m/s^2] of the measured and the
    predicted signal, RMS of measured - predicted, and that over the measured RMS
    (inf on an axis whose measured RMS is 0)."""

    end: float
    window: float
    samples: int
    rms_measured: np.ndarray
    rms_predicted: np.ndarray
    rms_error: np.ndarray
    relative_error: np.ndarray


class AccelComparator:
    """Pairs measured and predicted samples by stamp and keeps the running comparison.

    A predicted sample is paired with the measured sample nearest in time, within half the
    measured sample period (none in a gap of the measured stream). Each stream must arrive
    in stamp order, the two in any order relative to each other: a batch waits until the
    other stream has reached its end, and samples that found no partner by then are
    dropped; so is a batch that has waited ``max_wait`` [s] of data (the newest batch of
    its stream that much later) for the other stream (counted in :attr:`unpaired`, samples
    per stream). ``window`` [s] (> 0) may be changed at any time (it applies from the next
    pair).

    The pairing and the window's sums are one compiled call per batch pair
    (:mod:`accel_kernels`); the paired samples live in arrays of this object, grown or
    compacted as the window needs.
    """

    def __init__(self, window: float, max_wait: float = MAX_WAIT):
        self.window = window
        self.max_wait = float(max_wait)
        self.unpaired = {'measured': 0, 'predicted': 0}
        # Batches not yet paired: (t0 [s], dt [s], (n, 3), stamp of the last sample [s]).
        self._measured: deque = deque()
        self._predicted: deque = deque()
        self._kernels = _kernels()
        k = self._kernels
        # The paired samples (stamps, squares) and their chunks, one per batch pair that
        # paired (rows [first, end) of the samples, and their sums): see accel_kernels.
        self._t = np.empty(1024)
        self._sq = np.empty((1024, 9))
        self._chunks = np.empty((64, 2), dtype=np.int64)
        self._sums = np.empty((64, 9))
        self._state = np.zeros(4, dtype=np.int64)
        self._result = np.empty(k.RESULT)

    @property
    def window(self) -> float:
        """[s] the length of the running window."""
        return self._window

    @window.setter
    def window(self, value: float) -> None:
        value = float(value)
        if not (math.isfinite(value) and value > 0):
            raise ValueError(f'window {value!r} s is not > 0')
        self._window = value

    def add_measured(self, t0: float, dt: float, accel: np.ndarray) -> ComparisonWindow | None:
        """A measured batch from ``t0`` [s] every ``dt`` [s]: the comparison if new pairs
        were found, else None. ValueError names what is wrong with the batch."""
        return self._add(self._measured, t0, dt, accel, 'measured')

    def add_predicted(self, t0: float, dt: float,
                      accel: np.ndarray) -> ComparisonWindow | None:
        """A predicted batch, as :meth:`add_measured`."""
        return self._add(self._predicted, t0, dt, accel, 'predicted')

    def _add(self, queue: deque, t0: float, dt: float, accel,
             stream: str) -> ComparisonWindow | None:
        a = np.asarray(accel, dtype=float)
        if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] == 0:
            raise ValueError(f'need (n, 3) accelerations, got {a.shape}')
        flags = a.flags
        if not (flags.c_contiguous and flags.writeable):
            a = np.array(a, order='C')      # the one layout the kernels are compiled for
        if not self._kernels.all_finite(a):
            raise ValueError('NaN/inf samples')
        if not dt > 0:
            raise ValueError(f'sample period {dt:g} s is not > 0')
        t0, dt = float(t0), float(dt)
        newest = t0 + dt * (len(a) - 1)
        queue.append((t0, dt, a, newest))
        result = self._pair()
        while queue and newest - queue[0][3] > self.max_wait:
            self.unpaired[stream] += len(queue.popleft()[2])
        return result

    def _pair(self) -> ComparisonWindow | None:
        """Match samples of the two streams by time; drop unmatched older ones."""
        paired = False
        measured, predicted = self._measured, self._predicted
        while measured and predicted:
            tm0, dtm, am, tm_end = measured[0]
            tp0, dtp, ap, tp_end = predicted[0]
            # Any predicted sample whose nearest measured index (rounded) is in the batch?
            # Never a pair outside these bounds; the kernel decides within them.
            if ((tp_end - tm0) / dtm >= -0.5 and (tp0 - tm0) / dtm <= len(am) - 0.5
                    and self._pair_heads(tm0, dtm, am, tp0, dtp, ap)):
                paired = True
            # Whichever batch ends first is done.
            if tm_end <= tp_end:
                measured.popleft()
            else:
                predicted.popleft()
        return self._comparison() if paired else None

    def _pair_heads(self, tm0: float, dtm: float, am: np.ndarray, tp0: float, dtp: float,
                    ap: np.ndarray) -> int:
        """The pairs of two batches into the store (one compiled call): how many."""
        while True:
            n = self._kernels.pair_batches(tm0, dtm, am, tp0, dtp, ap, self._window, self._t,
                                           self._sq, self._chunks, self._sums, self._state,
                                           self._result)
            if n >= 0:
                return n
            self._reserve(len(ap))

    def _reserve(self, n: int) -> None:
        """Room for n more samples and one more chunk: what is still in the window moved to
        the front of the store, which doubles when that is more than half full."""
        k = self._kernels
        state = self._state
        head, tail, end = int(state[k.HEAD]), int(state[k.TAIL]), int(state[k.END])
        first = int(self._chunks[head, 0]) if head < tail else end
        rows, chunks = end - first, tail - head
        if 2 * (rows + n) > len(self._t):
            size = 2 * max(len(self._t), rows + n)
            t, sq = np.empty(size), np.empty((size, 9))
        else:
            t, sq = self._t, self._sq
        t[:rows], sq[:rows] = self._t[first:end], self._sq[first:end]
        self._t, self._sq = t, sq
        if 2 * (chunks + 1) > len(self._chunks):
            size = 2 * max(len(self._chunks), chunks + 1)
            spans, sums = np.empty((size, 2), dtype=np.int64), np.empty((size, 9))
        else:
            spans, sums = self._chunks, self._sums
        spans[:chunks] = self._chunks[head:tail] - first
        sums[:chunks] = self._sums[head:tail]
        self._chunks, self._sums = spans, sums
        state[k.HEAD], state[k.TAIL], state[k.END] = 0, chunks, rows

    def _comparison(self) -> ComparisonWindow:
        """The window's statistics the last pairing wrote."""
        r = self._result.copy()
        return ComparisonWindow(float(r[0]), self._window, int(self._state[self._kernels.COUNT]),
                                r[2:5], r[5:8], r[8:11], r[11:14])


_KERNELS: ModuleType | None = None


def _kernels() -> ModuleType:
    """The compiled kernels, loaded (numba) and warmed up on first use."""
    global _KERNELS
    if _KERNELS is None:
        from fixture_nodes.analysis import accel_kernels
        accel_kernels.warm_up()
        _KERNELS = accel_kernels
    return _KERNELS
