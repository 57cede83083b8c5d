"""The measured accelerometer signal against the predicted one, live: samples of the two
streams paired by stamp, and over a running window the RMS of each axis, measured and
predicted, the RMS of their difference and the relative error (what accel_monitor_node
publishes). Plain data: batches of (n, 3) accelerations [m/s^2], the first stamp and the
sample period [s]."""

from __future__ import annotations

from collections import deque
import dataclasses

import numpy as np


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
    dropped. ``window`` [s] may be changed at any time (it applies from the next pair).
    """

    def __init__(self, window: float):
        self.window = float(window)
        self._measured: deque = deque()     # (t (n,) [s], dt [s], (n, 3)) not yet paired
        self._predicted: deque = deque()
        # Paired samples in chunks (one per matched batch pair): (t (k,), m^2 (k, 3),
        # p^2 (k, 3), (m - p)^2 (k, 3)), and each chunk's sums over its samples (9 floats),
        # computed once.
        self._chunks: deque = deque()
        self._sums: deque = deque()

    def add_measured(self, t0: float, dt: float, accel: np.ndarray) -> ComparisonWindow | None:
        """A measured batch from ``t0`` [s] every ``dt`` [s]: the comparison if new pairs
        were found, else None. ValueError names what is wrong with the batch."""
        return self._add(self._measured, t0, dt, accel)

    def add_predicted(self, t0: float, dt: float,
                      accel: np.ndarray) -> ComparisonWindow | None:
        """A predicted batch, as :meth:`add_measured`."""
        return self._add(self._predicted, t0, dt, accel)

    def _add(self, queue: deque, t0: float, dt: float, accel) -> ComparisonWindow | None:
        a = np.asarray(accel, dtype=float)
        if a.ndim != 2 or a.shape[1] != 3 or a.shape[0] == 0:
            raise ValueError(f'need (n, 3) accelerations, got {a.shape}')
        if not np.all(np.isfinite(a)):
            raise ValueError('NaN/inf samples')
        if not dt > 0:
            raise ValueError(f'sample period {dt:g} s is not > 0')
        queue.append((float(t0) + dt * np.arange(len(a)), float(dt), a))
        return self._pair()

    def _pair(self) -> ComparisonWindow | None:
        """Match samples of the two streams by time; drop unmatched older ones."""
        paired = False
        while self._measured and self._predicted:
            tm, dtm, am = self._measured[0]
            tp, _, ap = self._predicted[0]
            # The nearest measured sample of the batch (so within half its period).
            im = np.round((tp - tm[0]) / dtm).astype(int)
            ok = (im >= 0) & (im < len(tm))
            if np.any(ok):
                m, p = am[im[ok]], ap[ok]
                chunk = (tp[ok], m * m, p * p, (m - p) ** 2)
                self._chunks.append(chunk)
                self._sums.append(self._chunk_sums(chunk))
                paired = True
            # Whichever batch ends first is done.
            if tm[-1] <= tp[-1]:
                self._measured.popleft()
            else:
                self._predicted.popleft()
        return self._result() if paired else None

    @staticmethod
    def _chunk_sums(chunk: tuple) -> list[float]:
        """Sums over a chunk's samples of m^2, p^2 and (m - p)^2, 3 axes each (9)."""
        return np.concatenate([chunk[k].sum(axis=0) for k in (1, 2, 3)]).tolist()

    def _result(self) -> ComparisonWindow:
        t_end = float(self._chunks[-1][0][-1])
        start = t_end - self.window
        while self._chunks and self._chunks[0][0][-1] < start:
            self._chunks.popleft()
            self._sums.popleft()
        first = self._chunks[0]
        if first[0][0] < start:                 # trim the oldest chunk to the window
            keep = first[0] >= start
            self._chunks[0] = tuple(a[keep] for a in first)
            self._sums[0] = self._chunk_sums(self._chunks[0])
        count = sum(len(c[0]) for c in self._chunks)
        # Added up chunk after chunk, as numpy adds the chunks' (3,) sums: the same floats.
        totals = [0.0] * 9
        for chunk_sums in self._sums:
            for j, v in enumerate(chunk_sums):
                totals[j] += v
        sums = np.array(totals).reshape(3, 3)
        rms_m, rms_p, rms_e = (np.sqrt(v / count) for v in sums)
        with np.errstate(divide='ignore', invalid='ignore'):
            rel = np.where(rms_m > 0, rms_e / rms_m, np.inf)
        return ComparisonWindow(t_end, self.window, count, rms_m, rms_p, rms_e, rel)
