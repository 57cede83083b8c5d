"""The live suite under faults (issue #13): every node survives every message, and a
stream whose clock jumps resynchronises instead of being rejected from then on."""

from diagnostic_msgs.msg import DiagnosticStatus

from fixture_msgs.msg import AccelBatch, ClampState
from fixture_nodes.model.config import load_config
from fixture_nodes.ros import seconds_to_stamp

from .probe import BATCH, CH3, DT, T0, wait, wrench_batches

HOUR = 3600.0


def _restamped(batches, offset):
    for k, msg in enumerate(batches):
        msg.header.stamp = seconds_to_stamp(T0 + offset + k * BATCH * DT)
    return batches


def test_a_clock_jump_with_batches_waiting_starts_a_new_segment(suite):
    """A sensor that restarts its clock (stamps an hour back) while batches wait for the
    clamp stream: the old segment is finished, the new one predicted and evaluated from
    rest, with a WARN naming the jump; no batch is lost and no error is raised."""
    cell, probe = suite
    config = load_config(CH3)
    clamps = ClampState(name=[c.name for c in config.clamps],
                        force=[c.force for c in config.clamps])
    clamps.header.stamp = seconds_to_stamp(T0)
    probe.clamps.publish(clamps)
    first = wrench_batches(config, 3)[0]
    second = _restamped(wrench_batches(config, 3)[0], -HOUR)
    clamps2 = ClampState(name=clamps.name, force=clamps.force)
    clamps2.header.stamp = seconds_to_stamp(T0 - HOUR)
    for msg in first:
        probe.wrench.publish(msg)
    probe.clamps.publish(clamps2)
    for msg in second:
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.motion) == 6)
    assert [m.header.stamp for m in probe.motion] == \
        [b.header.stamp for b in first + second]
    dyn = cell.node('dynamics_node')
    assert getattr(dyn, 'callback_errors', 0) == 0, probe.messages(DiagnosticStatus.ERROR)
    warns = ' | '.join(probe.messages(DiagnosticStatus.WARN))
    assert 'wrench stream stamp jumped by -3600.' in warns, warns
    # The stability node evaluates the new segment with its own fixture state.
    stab = cell.node('stability_node')
    assert wait(lambda: any(m.header.stamp.sec < T0 - HOUR + 1 for m in probe.margins))
    assert getattr(stab, 'callback_errors', 0) == 0, probe.messages(DiagnosticStatus.ERROR)


def test_a_stream_that_goes_on_in_the_past_resynchronises(suite):
    """A stream restarted 0.5 s back (less than resync_jump): the first batch behind is
    rejected as out of order, the second one that continues it starts a new segment."""
    cell, probe = suite
    config = load_config(CH3)
    first = wrench_batches(config, 10)[0]
    second = _restamped(wrench_batches(config, 6)[0], 0.05)   # 50 ms behind batch 9
    for msg in first + second:
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.motion) == 15), len(probe.motion)
    assert probe.motion[-1].header.stamp == second[-1].header.stamp
    warns = ' | '.join(probe.messages(DiagnosticStatus.WARN))
    assert 'new stream segment' in warns, warns


def test_an_accelerometer_batch_of_unequal_lengths_is_a_warn(suite):
    """120/3/120 samples: a WARN naming the topic, the field and the reason; the monitor
    takes the next good batch."""
    cell, probe = suite
    frame = load_config(CH3).sensors['accelerometer'].frame_id
    bad = AccelBatch(sample_period=DT)
    bad.header.frame_id = frame
    bad.header.stamp = seconds_to_stamp(T0)
    bad.accel_x, bad.accel_y, bad.accel_z = [0.0] * 120, [0.0] * 3, [0.0] * 120
    probe.measured.publish(bad)
    assert wait(lambda: any('accel_y' in m for m in probe.messages(DiagnosticStatus.WARN)))
    text = next(m for m in probe.messages(DiagnosticStatus.WARN) if 'accel_y' in m)
    assert '/cell/accelerometer/accel_batch' in text and '3 samples' in text, text
    mon = cell.node('accel_monitor_node')
    assert getattr(mon, 'callback_errors', 0) == 0
    assert cell.thread.is_alive()
