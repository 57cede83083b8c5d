"""The view's marker array as its own CDR bytes (ros.markers.SceneMarkers.serialised) is
what rclpy would send for the same MarkerArray, for every kind of marker and change the
scene makes, and a subscriber receives that array; the pose's TFMessage, kept and refilled,
is the one tf_message builds."""

import time

import numpy as np
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.typesys import get_typestore, Stores
from visualization_msgs.msg import MarkerArray

from fixture_nodes.analysis.scene import ContactView
from fixture_nodes.ros import seconds_to_stamp
from fixture_nodes.ros.markers import SceneMarkers

ARRAY = 'visualization_msgs/msg/MarkerArray'


def _views(n, states, force, dx=0.0, texts=None, z=0.003):
    return [ContactView(f'C{i}', 'clamp' if i % 2 else 'locator',
                        np.array([0.01 * i + dx, -0.02 * i, z]),
                        np.array([0.3 * i - force, force, 100.0 * i + 7.0]), 0.5,
                        states[i % len(states)],
                        texts[i] if texts is not None else f'C{i}: {states[i % len(states)]}')
            for i in range(n)]


def _draws():
    """Every kind of marker and change: the three states, label texts of every length mod
    8 (and an empty and a non-ASCII one), forces, the tool coming and going, the path
    present, absent, of one point and long, setpoints (of a clamp not in the scene too,
    with and without pass, provisional), the radius and the contacts changing, none."""
    rng = np.random.default_rng(3)
    texts = [''] + ['x' * k for k in range(1, 11)] + ['C11: réserve 5 %']
    plain = dict(contact_radius=0.003, force_scale=1e-4)
    return [
        (_views(3, ['stick'], 1.0), plain),
        (_views(3, ['unstable', 'near', 'stick'], 5.0),
         dict(contact_radius=0.003, force_scale=2e-4, tool_position=np.ones(3),
              tool_diameter=0.02, remaining_path=np.arange(12.0).reshape(4, 3))),
        (_views(12, ['near', 'stick', 'unstable'], 2.0, texts=texts),
         dict(plain, setpoints={'C1': 900.0}, setpoint_pass=2, provisional=True)),
        (_views(12, ['stick'], 2.5, texts=texts[::-1]),
         dict(plain, tool_position=np.array([0.01, 0.02, 0.03]), tool_diameter=0.012,
              remaining_path=rng.normal(size=(700, 3)))),
        (_views(3, ['stick'], 3.0), dict(contact_radius=0.005, force_scale=1e-4,
                                         setpoints={'C9': 1.0, 'C1': 812.4, 'C2': 700.0},
                                         setpoint_pass=3, tool_position=np.zeros(3))),
        (_views(3, ['stick'], 3.0), dict(contact_radius=0.005, force_scale=1e-4,
                                         setpoints={'C1': 1e4}, setpoint_pass=None,
                                         provisional=True,
                                         remaining_path=np.zeros((1, 3)))),
        (_views(4, ['unstable'], 4.0, dx=0.1, z=-1.5), dict(contact_radius=0.005,
                                                             force_scale=0.0)),
        ([], plain),
        (_views(3, ['stick'], 1.0), plain),
    ]


def test_serialised_array_is_the_bytes_rclpy_writes():
    """Byte for byte rclpy's serialize_message of the same MarkerArray, but the alignment
    padding (Fast CDR leaves it as the buffer was; the view writes zeros): there the bytes
    are equal to rosbags' serialisation of the array (zero padding), everywhere; and the
    array read back is the array. Kept between draws (its cache) as fresh."""
    store = get_typestore(Stores.ROS2_JAZZY)
    kept = SceneMarkers()
    for k, (contacts, options) in enumerate(_draws()):
        stamp = seconds_to_stamp(10.0 + 1.37 * k)
        array = SceneMarkers().draw(contacts, stamp, **options)
        ours = kept.serialised(contacts, stamp, **options)
        assert bytes(ours) == bytes(SceneMarkers().serialised(contacts, stamp, **options))
        theirs = serialize_message(array)
        assert len(ours) == len(theirs), f'draw {k}'
        differ = [i for i, (a, b) in enumerate(zip(ours, theirs, strict=True)) if a != b]
        assert all(ours[i] == 0 for i in differ), f'draw {k}: data bytes differ'
        zero_padded = store.serialize_cdr(store.deserialize_cdr(theirs, ARRAY), ARRAY)
        assert bytes(ours) == bytes(zero_padded), f'draw {k}'
        # Read back as rclpy's own bytes read back (colours are float32 on the wire).
        expect = deserialize_message(theirs, MarkerArray)
        assert deserialize_message(bytes(ours), MarkerArray) == expect, f'draw {k}'
        assert ours.message() == expect and ours.markers == expect.markers
        assert len(array.markers) == len(contacts) * 3 + 1 + (
            'tool_position' in options) + sum(
            name in {c.name for c in contacts} for name in options.get('setpoints', {}))


def _round_trip(array):
    return deserialize_message(serialize_message(array), MarkerArray)


def test_a_subscriber_receives_the_array(ros_node):
    """As rclpy's publish of the MarkerArray would give it (its colours float32)."""
    node, executor = ros_node
    qos = QoSProfile(depth=20, reliability=ReliabilityPolicy.RELIABLE)
    received = []
    node.create_subscription(MarkerArray, '/test/markers', received.append, qos)
    pub = node.create_publisher(MarkerArray, '/test/markers', qos)
    deadline = time.monotonic() + 20.0
    while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    scene, sent = SceneMarkers(), []
    for k, (contacts, options) in enumerate(_draws()):
        stamp = seconds_to_stamp(20.0 + k)
        sent.append(_round_trip(scene.draw(contacts, stamp, **options)))
        pub.publish(scene.serialised(contacts, stamp, **options))
    while len(received) < len(sent) and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.05)
    assert received == sent


def test_pose_message_kept_is_the_one_built():
    import dataclasses

    from builtin_interfaces.msg import Time
    from tf2_msgs.msg import TFMessage

    from fixture_nodes.model.frames import workpiece_pose
    from fixture_nodes.ros.markers import tf_message, TransformMessage

    kept = TransformMessage()
    cg = np.array([0.01, -0.02, 0.03])
    for k, q in enumerate(np.random.default_rng(5).normal(0.0, 1e-6, (5, 6))):
        pose, stamp = workpiece_pose(q, cg, 1000.0), seconds_to_stamp(3.0 + 0.01 * k)
        data = kept(pose, 3_000_000_000 + 10_000_000 * k)
        assert deserialize_message(data, TFMessage) == tf_message([pose], stamp)
    # Other frames: another template.
    other = dataclasses.replace(pose, parent='table', child='part')
    assert deserialize_message(kept(other, 5), TFMessage) == tf_message(
        [other], Time(nanosec=5))
