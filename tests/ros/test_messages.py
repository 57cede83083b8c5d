"""Every contract message crosses rclpy (publish -> DDS -> subscribe) intact."""

import time

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message

from msgsamples import CONTRACT_TYPES, fill, message_class, plain, sample, SERVICE_TYPES

QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                 durability=DurabilityPolicy.TRANSIENT_LOCAL)


def test_every_contract_message_round_trips_through_rclpy(ros_node):
    node, executor = ros_node
    received = {}
    subscriptions = []
    publishers = {}
    for i, name in enumerate(CONTRACT_TYPES):
        cls = message_class(name)
        topic = f'/test/msg{i}'
        subscriptions.append(node.create_subscription(
            cls, topic, lambda msg, name=name: received.setdefault(name, msg), QOS))
        publishers[name] = node.create_publisher(cls, topic, QOS)
    sent = {name: sample(name, seed=17 * i) for i, name in enumerate(CONTRACT_TYPES)}
    for name, pub in publishers.items():
        pub.publish(sent[name])
    deadline = time.monotonic() + 20.0
    while len(received) < len(sent) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    missing = sorted(set(sent) - set(received))
    assert not missing, f'not received within 20 s: {missing}'
    for name in sent:
        assert plain(received[name]) == plain(sent[name]), name


@pytest.mark.parametrize('name', CONTRACT_TYPES)
def test_sample_fills_every_field(name):
    # Guard for the test above: a sample with default (empty) fields would pass trivially.
    msg = sample(name)
    empty = message_class(name)()
    for field in msg.get_fields_and_field_types():
        assert plain(getattr(msg, field)) != plain(getattr(empty, field)), (name, field)


def test_service_types_serialise():
    for name in SERVICE_TYPES:
        srv = message_class(name)
        for part in (srv.Request, srv.Response):
            msg = fill(part)
            assert plain(deserialize_message(serialize_message(msg), part)) == plain(msg)


def test_contact_margins_constants():
    cls = message_class('fixture_msgs/msg/ContactMargins')
    assert (cls.STICK, cls.SLIP, cls.LIFTOFF) == (0, 1, 2)


def test_float_arrays_are_the_columns():
    import numpy as np

    from fixture_nodes.ros import float_array, float_arrays
    block = np.random.default_rng(2).normal(size=(7, 18))[:, 3:9]     # a strided view
    columns = float_arrays(block)
    assert [c.typecode for c in columns] == ['d'] * 6
    assert [c.tolist() for c in columns] == [float_array(block[:, j]).tolist()
                                             for j in range(6)]
    assert [list(c) for c in float_arrays(np.zeros((0, 3)))] == [[], [], []]


def test_set_stamp_writes_integer_nanoseconds():
    from builtin_interfaces.msg import Time

    from fixture_nodes.ros import ns_to_stamp, set_stamp
    t = Time(sec=5, nanosec=7)
    for ns in (0, 999_999_999, 1_000_000_000, 1_797_436_438_775_247_109):
        set_stamp(t, ns)
        assert (t.sec, t.nanosec) == (ns_to_stamp(ns).sec, ns_to_stamp(ns).nanosec)


def test_seconds_to_stamp_carries_a_nanosecond_that_rounds_to_a_second():
    """Within 0.5 ns below a whole second the nanoseconds round up to 1e9: the stamp is
    the next second, not the same second's start (1 s early before)."""
    from fixture_nodes.ros import seconds_to_stamp

    for seconds, expected in ((2.9999999999, (3, 0)), (1.7e9 + 0.25, (1_700_000_000, 250_000_000)),
                              (5.0, (5, 0)), (0.123456789, (0, 123456789))):
        t = seconds_to_stamp(seconds)
        assert (t.sec, t.nanosec) == expected, seconds
