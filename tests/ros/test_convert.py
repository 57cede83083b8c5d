"""MessageTemplate: the per-batch messages written straight into their CDR bytes are the
messages rclpy itself serialises, field for field."""

from builtin_interfaces.msg import Time
import numpy as np
import pytest
from rclpy.serialization import deserialize_message

from fixture_msgs.msg import AccelBatch, ContactMargins, WorkpieceMotionBatch
from fixture_nodes.nodes.dynamics_node import ACCEL_FIELDS, MOTION_FIELDS
from fixture_nodes.nodes.stability_node import MARGIN_FIELDS
from fixture_nodes.ros.convert import float_array, MessageTemplate


def margins_template(names):
    msg = ContactMargins(contact_name=names)
    msg.header.frame_id = 'fixture'
    msg.liftoff = msg.slip = float_array(np.zeros(len(names)))
    msg.status = bytes(len(names))
    msg.liftoff_time = [Time() for _ in names]
    msg.slip_time = [Time() for _ in names]
    return MessageTemplate(msg, MARGIN_FIELDS)


@pytest.mark.parametrize('n', [1, 5, 8])
def test_margins_filled_twice_read_back_as_written(n):
    names = [f'contact_{i}' for i in range(n)]
    template = margins_template(names)
    rng = np.random.default_rng(n)
    for round_ in range(2):         # a second fill overwrites every field of the first
        liftoff, slip = rng.normal(size=n) * 1e-6, rng.normal(size=n) * 100
        liftoff[0] = np.nan
        status = rng.integers(0, 3, size=n).astype(np.uint8)
        times = rng.integers(0, 2 ** 31 * 10 ** 9, size=(2, n))
        end = 123 * 10 ** 9 + 999_999_999 + round_
        msg = deserialize_message(template.fill(
            header__stamp=end, window_start=end - 10 ** 7, liftoff=liftoff, slip=slip,
            status=status, stable=bool(round_), liftoff_time=times[0], slip_time=times[1]),
            ContactMargins)
        assert list(msg.contact_name) == names and msg.header.frame_id == 'fixture'
        assert (msg.header.stamp.sec, msg.header.stamp.nanosec) == divmod(end, 10 ** 9)
        assert (msg.window_start.sec, msg.window_start.nanosec) == divmod(end - 10 ** 7,
                                                                          10 ** 9)
        np.testing.assert_array_equal(msg.liftoff, liftoff)     # NaN included
        np.testing.assert_array_equal(msg.slip, slip)
        assert bytes(msg.status) == status.tobytes() and msg.stable is bool(round_)
        for stamps, want in ((msg.liftoff_time, times[0]), (msg.slip_time, times[1])):
            assert [(s.sec, s.nanosec) for s in stamps] == [divmod(int(t), 10 ** 9)
                                                            for t in want]


@pytest.mark.parametrize('n', [1, 120, 1200])
def test_motion_and_accel_batches_from_strided_columns(n):
    motion = WorkpieceMotionBatch()
    motion.header.frame_id = 'fixture'
    motion.dx = motion.dy = motion.dz = motion.rx = motion.ry = motion.rz = \
        float_array(np.zeros(n))
    accel = AccelBatch()
    accel.header.frame_id = 'accelerometer'
    accel.accel_x = accel.accel_y = accel.accel_z = float_array(np.zeros(n))
    tm, ta = MessageTemplate(motion, MOTION_FIELDS), MessageTemplate(accel, ACCEL_FIELDS)
    out = np.random.default_rng(n).normal(size=(n, 18))    # as the predictor's columns
    q, a = out[:, :6], out[:, 12:15]
    got = deserialize_message(tm.fill(
        header__stamp=10 ** 11 + 7, sample_period=1 / 12000, dx=q[:, 0], dy=q[:, 1],
        dz=q[:, 2], rx=q[:, 3], ry=q[:, 4], rz=q[:, 5], fixture_state_stamp=10 ** 11),
        WorkpieceMotionBatch)
    np.testing.assert_array_equal(
        np.column_stack([got.dx, got.dy, got.dz, got.rx, got.ry, got.rz]), q)
    assert got.sample_period == 1 / 12000 and got.header.frame_id == 'fixture'
    assert (got.header.stamp.sec, got.header.stamp.nanosec) == (100, 7)
    assert (got.fixture_state_stamp.sec, got.fixture_state_stamp.nanosec) == (100, 0)
    got = deserialize_message(ta.fill(header__stamp=5, sample_period=0.001, accel_x=a[:, 0],
                                      accel_y=a[:, 1], accel_z=a[:, 2]), AccelBatch)
    np.testing.assert_array_equal(np.column_stack([got.accel_x, got.accel_y, got.accel_z]), a)
    assert got.header.frame_id == 'accelerometer' and got.header.stamp.nanosec == 5


def test_wrong_length_and_unknown_kind_are_errors():
    template = margins_template(['a', 'b', 'c'])
    with pytest.raises(ValueError):
        template.fill(liftoff=np.zeros(4))
    with pytest.raises(ValueError, match='unknown kind'):
        MessageTemplate(ContactMargins(), {'stable': 'int32'})
