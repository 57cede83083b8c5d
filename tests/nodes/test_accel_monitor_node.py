"""accel_monitor_node in the live suite: measured and predicted acceleration paired by stamp."""

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_msgs.msg import (
    AccelBatch,
)
from fixture_nodes.model.config import load_config
from fixture_nodes.ros import seconds_to_stamp

from .probe import CH3, DT, T0, wait, wrench_batches


def test_accel_monitor_pairs_by_stamp(suite):
    from rclpy.parameter import Parameter

    cell, probe = suite
    config = load_config(CH3)
    monitor = cell.node('accel_monitor_node')      # every comparison, to see the last
    assert monitor.set_parameters([Parameter('publish_period', value=0.0)])[0].successful
    batches, _ = wrench_batches(config, 8)
    for msg in batches:
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.accel) == 8)
    # The "measured" signal is the prediction itself, sent in batches of a different
    # size and offset: the comparison must pair samples by time and find no error.
    pred = np.vstack([np.column_stack((a.accel_x, a.accel_y, a.accel_z))
                      for a in probe.accel])
    for start in range(30, len(pred) - 70, 70):
        m = AccelBatch(sample_period=DT)
        m.header.frame_id = 'accelerometer'
        m.header.stamp = seconds_to_stamp(T0 + start * DT)
        m.accel_x, m.accel_y, m.accel_z = (pred[start:start + 70, j].tolist() for j in range(3))
        probe.measured.publish(m)
    assert wait(lambda: probe.compare and probe.compare[-1].samples >= 600)
    last = probe.compare[-1]
    assert max(last.relative_error) < 1e-12
    assert_allclose(last.rms_measured, last.rms_predicted, rtol=1e-12)
    # A wrong measured signal raises a WARN.
    m = AccelBatch(sample_period=DT)
    m.header.frame_id = 'accelerometer'
    m.header.stamp = seconds_to_stamp(T0 + 800 * DT)       # the time of the next batch
    m.accel_x = m.accel_y = m.accel_z = [-(10.0 ** 4)] * 100
    probe.measured.publish(m)
    probe.wrench.publish(wrench_batches(config, 9)[0][8])
    assert wait(lambda: any('differs from the measured' in s
                            for s in probe.messages(DiagnosticStatus.WARN))), (
        probe.compare[-1], len(probe.accel))


def test_measured_batches_without_a_prediction_are_dropped_with_a_warn(ros_context):
    """No predicted stream (no dynamics node): the measured batches do not pile up; after
    ``max_wait`` of data they are dropped, and a WARN says so with the count."""
    from rclpy.parameter import Parameter

    from fixture_nodes.nodes.accel_monitor_node import AccelMonitorNode

    node = AccelMonitorNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3))])
    try:
        node.comparator.max_wait = 0.05
        topic = 'cell/accelerometer/accel_batch'
        for k in range(20):                                 # 0.2 s of data, 100 per batch
            m = AccelBatch(sample_period=DT)
            m.header.frame_id = 'accelerometer'
            m.header.stamp = seconds_to_stamp(T0 + 100 * k * DT)
            m.accel_x = m.accel_y = m.accel_z = [1.0] * 100
            node.on_batch(m, node.comparator.add_measured, topic)
        assert len(node.comparator._measured) <= 7
        assert node.diagnostics.level == DiagnosticStatus.WARN
        assert 'measured batches dropped after 0.05 s of data without predicted' in \
            node.diagnostics.message
        assert int(node.diagnostics.values['unpaired_measured']) >= 1300
    finally:
        node.destroy_node()


def test_each_published_comparison_is_that_of_its_batch(ros_context):
    """The one AccelComparison the node fills again in place: every publication (as
    serialised) carries the comparator's window of that batch, stamped with the last
    pair's time as seconds_to_stamp gives it, not a later batch's values."""
    from rclpy.parameter import Parameter
    from rclpy.serialization import deserialize_message

    from fixture_msgs.msg import AccelComparison
    from fixture_nodes.analysis.accel_comparison import AccelComparator
    from fixture_nodes.model.stream import inputs
    from fixture_nodes.nodes.accel_monitor_node import AccelMonitorNode

    node = AccelMonitorNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3)), Parameter('window', value=0.013),
        Parameter('publish_period', value=0.0)])
    try:
        sent = []
        node.pub.publish = sent.append        # the serialised message
        reference = AccelComparator(0.013)
        rng = np.random.default_rng(4)
        expected = []
        for k in range(12):
            t0 = T0 + 0.123456789 + 100 * k * DT
            for topic, add, ref in (
                    ('cell/accelerometer/accel_batch', node.comparator.add_measured,
                     reference.add_measured),
                    ('cell/accelerometer/predicted_batch', node.comparator.add_predicted,
                     reference.add_predicted)):
                a = rng.normal(size=(100, 3)) * [1.0, 2.0, 3.0]
                m = AccelBatch(sample_period=DT)
                m.header.frame_id = 'accelerometer'
                m.header.stamp = seconds_to_stamp(t0)
                m.accel_x, m.accel_y, m.accel_z = (a[:, j].tolist() for j in range(3))
                node.on_batch(m, add, topic)
                window = ref(inputs.ns_to_seconds(inputs.stamp_ns(m.header.stamp)), DT, a)
                if window is not None:
                    expected.append(window)
        assert len(sent) == len(expected) == 12
        for data, window in zip(sent, expected, strict=True):
            msg = deserialize_message(data, AccelComparison)
            assert msg.header.frame_id == 'accelerometer'
            stamp = seconds_to_stamp(window.end)
            assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == (stamp.sec,
                                                                       stamp.nanosec)
            assert msg.window == 0.013 and msg.samples == window.samples
            for name in ('rms_measured', 'rms_predicted', 'rms_error', 'relative_error'):
                assert np.array_equal(getattr(msg, name), getattr(window, name)), name
        assert len({bytes(d) for d in sent}) == 12
    finally:
        node.destroy_node()


def test_comparisons_are_published_on_a_grid_of_data_time(ros_context):
    """publish_period 0.03 s: of the comparisons of 12 batches of 10 ms (0.12 s), the first
    in each 30 ms of data time goes out, with that batch's values; the relative-error WARN
    sees every comparison (batch 6, predicted 3 x the measured signal, is not the first of
    its period); a new period applies from the next comparison."""
    from rclpy.parameter import Parameter
    from rclpy.serialization import deserialize_message

    from fixture_msgs.msg import AccelComparison
    from fixture_nodes.nodes.accel_monitor_node import AccelMonitorNode

    node = AccelMonitorNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3)), Parameter('publish_period', value=0.03),
        Parameter('window', value=0.01)])
    try:
        sent, ends, levels = [], [], []
        node.pub.publish = sent.append
        publish, setter = node._publish, node.diagnostics.set
        node._publish = lambda c: (ends.append(c.end), publish(c))
        node.diagnostics.set = lambda level, *a, **k: (levels.append((len(ends), level)),
                                                       setter(level, *a, **k))
        rng = np.random.default_rng(7)

        def batch(k):
            a = rng.normal(size=(100, 3))
            for topic, add, scale in (
                    ('cell/accelerometer/accel_batch', node.comparator.add_measured, 1.0),
                    ('cell/accelerometer/predicted_batch', node.comparator.add_predicted,
                     3.0 if k == 6 else 1.0)):
                m = AccelBatch(sample_period=DT)
                m.header.frame_id = 'accelerometer'
                m.header.stamp = seconds_to_stamp(T0 + 100 * k * DT)
                m.accel_x, m.accel_y, m.accel_z = ((scale * a[:, j]).tolist() for j in range(3))
                node.on_batch(m, add, topic)

        for k in range(12):
            batch(k)
        assert len(ends) == 12
        cells = [int(round(t * 1e9)) // 30_000_000 for t in ends]
        firsts = [t for i, t in enumerate(ends) if i == 0 or cells[i] != cells[i - 1]]
        stamps = [deserialize_message(d, AccelComparison).header.stamp for d in sent]
        assert [s.sec + s.nanosec * 1e-9 for s in stamps] == pytest.approx(firsts, abs=1e-9)
        assert len(sent) == len(set(cells)) < 12
        assert 6 not in [ends.index(t) for t in firsts]
        assert [n for n, level in levels if level == DiagnosticStatus.WARN] == [7]
        assert node.set_parameters([Parameter('publish_period', value=0.0)])[0].successful
        batch(12)
        assert len(sent) == len(set(cells)) + 1
    finally:
        node.destroy_node()
