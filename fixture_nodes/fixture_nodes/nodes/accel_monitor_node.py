"""accel_monitor_node: measured against predicted accelerometer signal.

Subscribes ``/cell/accelerometer/accel_batch`` (measured) and
``/cell/accelerometer/predicted_batch`` (dynamics_node); pairs their samples by stamp
(within half a sample period), keeps a running window of ``window`` seconds, and publishes
``/cell/accelerometer/comparison`` (fixture_msgs/AccelComparison): RMS of each axis,
measured and predicted, the RMS of the difference and the relative error. WARN on
``/diagnostics`` when the relative error of an axis exceeds ``warn_relative_error``.
"""

from __future__ import annotations

from collections import deque

import numpy as np

from fixture_msgs.msg import AccelBatch, AccelComparison
from fixture_nodes.ros import (
    CellNode,
    declare,
    ERROR,
    LOSSLESS,
    OK,
    on_set,
    seconds_to_stamp,
    stamp_to_seconds,
    STREAM,
    WARN,
)

AXES = 'xyz'


class AccelMonitorNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('accel_monitor_node', 'accelerometer comparison', **kwargs)
        self.window = declare(self, 'window', 0.5, 'running RMS window [s]', low=1e-3,
                              high=3600.0)
        self.warn_relative_error = declare(self, 'warn_relative_error', 0.5,
                                           'WARN above this relative RMS error', low=0.0,
                                           high=100.0)
        on_set(self, {'window': lambda v: None if v > 0 else 'must be > 0'})
        self.add_on_set_parameters_callback(self._apply)
        self.frame = None
        config = self.load_fixture_config()
        if config is None:
            return
        if 'accelerometer' not in config.sensors:
            self.diagnostics.set(ERROR, 'no accelerometer: the config declares none')
            return
        self.frame = config.sensors['accelerometer'].frame_id
        self.measured: deque = deque()      # (t [s], dt, (N, 3)) not yet paired
        self.predicted: deque = deque()
        # Paired samples in chunks (one per matched batch pair) with their sums of squares:
        # (t (k,), sum m^2 (3,), sum p^2 (3,), sum (m - p)^2 (3,)).
        self.chunks: deque = deque()
        self.pub = self.create_publisher(AccelComparison, '/cell/accelerometer/comparison',
                                         STREAM)
        self.create_subscription(AccelBatch, '/cell/accelerometer/accel_batch',
                                 lambda m: self.on_batch(m, self.measured), LOSSLESS)
        self.create_subscription(AccelBatch, '/cell/accelerometer/predicted_batch',
                                 lambda m: self.on_batch(m, self.predicted), LOSSLESS)
        self.diagnostics.set(OK, 'waiting for accelerometer batches')

    def _apply(self, params):
        from rcl_interfaces.msg import SetParametersResult
        for p in params:
            if p.name in ('window', 'warn_relative_error'):
                setattr(self, p.name, p.value)
        return SetParametersResult(successful=True)

    def on_batch(self, msg: AccelBatch, queue: deque) -> None:
        a = np.column_stack((msg.accel_x, msg.accel_y, msg.accel_z))
        if msg.header.frame_id != self.frame:
            self.diagnostics.set(WARN, f'accelerometer batch in frame {msg.header.frame_id!r} '
                                 f'ignored (config: {self.frame!r})')
            return
        if a.size == 0 or not np.all(np.isfinite(a)) or not msg.sample_period > 0:
            self.diagnostics.set(WARN, 'accelerometer batch with no samples, NaN or a bad '
                                 'sample period ignored')
            return
        t = stamp_to_seconds(msg.header.stamp) + msg.sample_period * np.arange(len(a))
        queue.append((t, float(msg.sample_period), a))
        self._pair()

    def _pair(self) -> None:
        """Match samples of the two streams by time; drop unmatched older ones."""
        paired = False
        while self.measured and self.predicted:
            tm, dtm, am = self.measured[0]
            tp, _, ap = self.predicted[0]
            im = np.round((tp - tm[0]) / dtm).astype(int)
            ok = (im >= 0) & (im < len(tm))
            ok[ok] &= np.abs(tm[im[ok]] - tp[ok]) <= 0.5 * dtm
            if np.any(ok):
                m, p = am[im[ok]], ap[ok]
                self.chunks.append((tp[ok], m * m, p * p, (m - p) ** 2))
                paired = True
            # Whichever batch ends first is done.
            if tm[-1] <= tp[-1]:
                self.measured.popleft()
            else:
                self.predicted.popleft()
        if paired:
            self._publish()

    def _publish(self) -> None:
        t_end = self.chunks[-1][0][-1]
        start = t_end - self.window
        while self.chunks and self.chunks[0][0][-1] < start:
            self.chunks.popleft()
        first = self.chunks[0]
        if first[0][0] < start:                 # trim the oldest chunk to the window
            keep = first[0] >= start
            self.chunks[0] = tuple(a[keep] for a in first)
        count = sum(len(c[0]) for c in self.chunks)
        sums = [sum(c[k].sum(axis=0) for c in self.chunks) for k in (1, 2, 3)]
        rms_m, rms_p, rms_e = (np.sqrt(v / count) for v in sums)
        with np.errstate(divide='ignore', invalid='ignore'):
            rel = np.where(rms_m > 0, rms_e / rms_m, np.inf)
        out = AccelComparison(window=float(self.window), samples=count,
                              rms_measured=rms_m.tolist(), rms_predicted=rms_p.tolist(),
                              rms_error=rms_e.tolist(), relative_error=rel.tolist())
        out.header.stamp = seconds_to_stamp(float(t_end))
        out.header.frame_id = self.frame
        self.pub.publish(out)
        worst = int(np.argmax(rel))
        values = {f'relative_error_{a}': f'{r:.3f}' for a, r in zip(AXES, rel, strict=True)}
        if rel[worst] > self.warn_relative_error:
            # A fixed text per axis (values in the key-values): logged once, not per batch.
            self.diagnostics.set(WARN, f'predicted acceleration differs from the measured one '
                                 f'on {AXES[worst]} (relative RMS error above '
                                 f'{self.warn_relative_error:g})', **values)
        else:
            self.diagnostics.set(OK, 'prediction matches the accelerometer', log=False,
                                 **values)


main = AccelMonitorNode.main


if __name__ == '__main__':
    main()
