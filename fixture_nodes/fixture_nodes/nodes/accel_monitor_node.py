"""accel_monitor_node: measured against predicted accelerometer signal.

Subscribes ``/cell/accelerometer/accel_batch`` (measured) and
``/cell/accelerometer/predicted_batch`` (dynamics_node); pairs their samples by stamp
(within half a sample period), keeps a running window of ``window`` seconds, and publishes
``/cell/accelerometer/comparison`` (fixture_msgs/AccelComparison) every ``publish_period``
of data time (the first comparison in each period of a grid fixed in absolute time, so a
replay at any speed publishes the same ones; 0: every paired batch): RMS of each axis,
measured and predicted, the RMS of the difference and the relative error over the window.
A running RMS over 0.5 s changes little within 0.1 s: one per batch (100 Hz) was 50 per
window. WARN on ``/diagnostics`` when the relative error of an axis exceeds
``warn_relative_error`` (checked on every comparison, published or not).
The comparison is :class:`fixture_nodes.analysis.accel_comparison.AccelComparator`.
"""

from __future__ import annotations

from fixture_msgs.msg import AccelBatch, AccelComparison
from fixture_nodes.analysis.accel_comparison import AccelComparator, ComparisonWindow
from fixture_nodes.model.stream import inputs
from fixture_nodes.ros import (
    CellNode,
    ERROR,
    input_qos,
    LOSSLESS,
    OK,
    ParameterSchema,
    STREAM,
    WARN,
)
from fixture_nodes.ros.convert import MessageTemplate, seconds_parts

# The fields of an AccelComparison written per window (the frame is constant).
COMPARISON_FIELDS = {'header.stamp': 'time', 'window': 'float64', 'samples': 'uint32',
                     'rms_measured': 'float64', 'rms_predicted': 'float64',
                     'rms_error': 'float64', 'relative_error': 'float64'}

AXES = 'xyz'


class AccelMonitorNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('accel_monitor_node', 'accelerometer comparison', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.frame = None
        config = self.load_fixture_config()
        if config is None:
            return
        if 'accelerometer' not in config.sensors:
            self.diagnostics.set(ERROR, 'no accelerometer: the config declares none')
            return
        self.frame = config.sensors['accelerometer'].frame_id
        self.comparator = AccelComparator(self.window)
        self.pub = self.create_publisher(AccelComparison, 'cell/accelerometer/comparison',
                                         STREAM)
        self.create_subscription(AccelBatch, 'cell/accelerometer/accel_batch',
                                 lambda m: self.on_batch(m, self.comparator.add_measured,
                                                         'cell/accelerometer/accel_batch'),
                                 input_qos(self.accel_qos), view=True)
        self.create_subscription(AccelBatch, 'cell/accelerometer/predicted_batch',
                                 lambda m: self.on_batch(m, self.comparator.add_predicted,
                                                         'cell/accelerometer/predicted_batch'),
                                 LOSSLESS, view=True)
        # One message serialised once; each comparison's values are written into its bytes.
        comparison = AccelComparison()
        comparison.header.frame_id = self.frame
        self._comparison = MessageTemplate(comparison, COMPARISON_FIELDS)
        self._relative = None           # relative error of the latest comparison (3,)
        self._period_index = -1         # publish_period grid cell of the last publication
        self._unpaired = dict(self.comparator.unpaired)     # samples dropped, per stream
        self.diagnostics.refresh = self._values
        self.diagnostics.set(OK, 'waiting for accelerometer batches')

    def on_parameters_changed(self, names: set[str]) -> None:
        """Post-set (validated by the schema): a new window applies from the next batch, a
        new publish_period from the next comparison (the first on its grid goes out)."""
        if 'window' in names and self.frame is not None:
            self.comparator.window = self.window
        if 'publish_period' in names:
            self._period_index = -1

    def on_batch(self, msg: AccelBatch, add, topic: str) -> None:
        """A batch checked completely (:func:`inputs.accel_batch`): a WARN naming the
        topic, the field and the reason when it cannot be used."""
        try:
            batch = inputs.accel_batch(msg, self.frame, (self.min_sample_period,
                                                         self.max_sample_period))
            result = add(inputs.ns_to_seconds(batch.stamp), batch.period, batch.values)
        except ValueError as exc:       # InputError is one
            self.diagnostics.set(WARN, f'{self.resolve_topic_name(topic)}: batch ignored: '
                                 f'{exc}')
            return
        if result is not None:
            self._publish(result)
        elif self.comparator.unpaired != self._unpaired:
            self._unpaired = dict(self.comparator.unpaired)
            lonely = [k for k, v in self._unpaired.items() if v]
            other = {'measured': 'predicted', 'predicted': 'measured'}
            self.diagnostics.set(WARN, f'{" and ".join(lonely)} batches dropped after '
                                 f'{self.comparator.max_wait:g} s of data without '
                                 f'{" or ".join(other[k] for k in lonely)} samples to pair '
                                 f'with', **{f'unpaired_{k}': str(v)
                                             for k, v in self._unpaired.items()})

    def _publish(self, c: ComparisonWindow) -> None:
        sec, nanosec = seconds_parts(c.end)
        end = sec * 1_000_000_000 + nanosec
        period = round(self.publish_period * 1e9)
        index = end // period if period else end
        if index > self._period_index:
            self._period_index = index
            self.pub.publish(self._comparison.fill(
                header__stamp=end, window=c.window, samples=c.samples,
                rms_measured=c.rms_measured, rms_predicted=c.rms_predicted,
                rms_error=c.rms_error, relative_error=c.relative_error))
        rel = self._relative = c.relative_error
        worst = int(rel.argmax())
        if rel[worst] > self.warn_relative_error:
            # A fixed text per axis (values in the key-values): logged once, not per batch.
            self.diagnostics.set(WARN, f'predicted acceleration differs from the measured one '
                                 f'on {AXES[worst]} (relative RMS error above '
                                 f'{self.warn_relative_error:g})')
        else:
            self.diagnostics.set(OK, 'prediction matches the accelerometer', log=False)

    def _values(self) -> dict[str, str]:
        """The key-values of the latest comparison, formatted when they are published."""
        if self._relative is None:
            return {}
        return {f'relative_error_{a}': f'{r:.3f}'
                for a, r in zip(AXES, self._relative, strict=True)}


main = AccelMonitorNode.main


if __name__ == '__main__':
    main()
