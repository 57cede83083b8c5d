"""The measured accelerometer signal against the predicted one, live: samples of the two
streams paired by stamp, and over a running window the RMS of each axis, measured and
predicted, the RMS of their difference and the relative error (what accel_monitor_node
publishes). Plain data: batches of (n, 3) accelerations [m/s^2], the first stamp and the
sample period [s]."""

from __future__ import annotations

from collections import deque
import dataclasses
import math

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
    per stream). ``window`` [s] may be changed at any time (it applies from the next
    pair).
    """

    def __init__(self, window: float, max_wait: float = MAX_WAIT):
        self.window = float(window)
        self.max_wait = float(max_wait)
        self.unpaired = {'measured': 0, 'predicted': 0}
        self._measured: deque = deque()     # (t (n,) [s], dt [s], (n, 3)) not yet paired
        self._predicted: deque = deque()
        # Paired samples in chunks (one per matched batch pair): (t (k,), squares (k, 9):
        # m^2, p^2 and (m - p)^2 per axis), and each chunk's sums over its samples, computed
        # once, as the rows [head, tail) of one array (the window's totals are one numpy
        # reduction over them, row after row: the same floats as adding the chunks' sums
        # one by one).
        self._chunks: deque = deque()
        self._sums = np.empty((64, 9))
        self._head = self._tail = 0
        self._count = 0                     # samples in the chunks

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
        if not np.isfinite(a).all():
            raise ValueError('NaN/inf samples')
        if not dt > 0:
            raise ValueError(f'sample period {dt:g} s is not > 0')
        queue.append((float(t0) + dt * np.arange(len(a)), float(dt), a))
        result = self._pair()
        newest = queue[-1][0][-1] if queue else None
        while queue and newest - queue[0][0][-1] > self.max_wait:
            self.unpaired[stream] += len(queue.popleft()[0])
        return result

    def _pair(self) -> ComparisonWindow | None:
        """Match samples of the two streams by time; drop unmatched older ones."""
        paired = False
        while self._measured and self._predicted:
            tm, dtm, am = self._measured[0]
            tp, _, ap = self._predicted[0]
            # The nearest measured sample of the batch (so within half its period); the
            # stamps increase, so the indices do and the matched ones are one range.
            im = np.round((tp - tm[0]) / dtm).astype(int)
            lo = 0 if im[0] >= 0 else int(np.searchsorted(im, 0))
            hi = len(im) if im[-1] < len(tm) else int(np.searchsorted(im, len(tm)))
            if lo < hi:
                self._append(tp[lo:hi], am[im[lo:hi]], ap[lo:hi])
                paired = True
            # Whichever batch ends first is done.
            if tm[-1] <= tp[-1]:
                self._measured.popleft()
            else:
                self._predicted.popleft()
        return self._result() if paired else None

    def _append(self, t: np.ndarray, m: np.ndarray, p: np.ndarray) -> None:
        """A chunk of k pairs: stamps (k,) [s], measured and predicted (k, 3)."""
        x = np.concatenate((m, p, m - p), axis=1)
        squares = x * x
        self._chunks.append((t, squares))
        if self._tail == len(self._sums):          # full: move the rows down, or grow
            rows = self._tail - self._head
            buffer = (self._sums if 2 * rows <= len(self._sums)
                      else np.empty((2 * len(self._sums), 9)))
            buffer[:rows] = self._sums[self._head:self._tail]
            self._sums, self._head, self._tail = buffer, 0, rows
        self._sums[self._tail] = squares.sum(axis=0)
        self._tail += 1
        self._count += len(t)

    def _result(self) -> ComparisonWindow:
        t_end = float(self._chunks[-1][0][-1])
        start = t_end - self.window
        chunks = self._chunks
        while chunks and chunks[0][0][-1] < start:
            self._count -= len(chunks.popleft()[0])
            self._head += 1
        t, squares = chunks[0]
        if t[0] < start:        # trim the oldest chunk to the window (its stamps increase)
            i = int(np.searchsorted(t, start, side='left'))
            chunks[0] = (t[i:], squares[i:])
            self._sums[self._head] = squares[i:].sum(axis=0)
            self._count -= i
        count = self._count
        # Nine numbers: Python floats (IEEE, as numpy's) cost less than numpy calls.
        sums = self._sums[self._head:self._tail].sum(axis=0).tolist()
        rms = [math.sqrt(v / count) for v in sums]
        rel = [e / m if m > 0 else math.inf for m, e in zip(rms[:3], rms[6:], strict=True)]
        return ComparisonWindow(t_end, self.window, count, np.array(rms[:3]),
                                np.array(rms[3:6]), np.array(rms[6:]), np.array(rel))
