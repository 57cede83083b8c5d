"""geometry_node end to end: a bag of a tool path and tool positions replayed through it."""

import threading
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_msgs.msg import MassProperties
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.player import BagPlayer
from fixture_nodes.bag.recorder import bag_qos
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.nodes.geometry_node import GeometryNode
from fixture_nodes.ros import LATCHED, seconds_to_stamp, toolpath_to_msg

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
T0 = 1_700_000_000_000_000_000
RATE = 200.0


def write_bag(path, toolpath, far_at=None):
    """The tool path (latched) and tool positions at RATE along its planned timing."""
    store = fixture_typestore()
    t = np.arange(0.0, toolpath.time_from_start[-1], 1.0 / RATE)
    t = np.append(t, toolpath.time_from_start[-1])
    pos = np.column_stack([np.interp(t, toolpath.time_from_start, c)
                           for c in toolpath.points.T])
    if far_at is not None:
        pos[far_at] = [1.0, 1.0, 1.0]
    latched = _latched_qos()
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        cp = writer.add_connection('/cell/tool/path', 'fixture_msgs/msg/ToolPath',
                                   typestore=store, offered_qos_profiles=latched)
        cx = writer.add_connection('/cell/tool/position', 'geometry_msgs/msg/PointStamped',
                                   typestore=store)
        msg = toolpath_to_msg(toolpath)
        msg.header.stamp = seconds_to_stamp(T0 * 1e-9)
        writer.write(cp, T0, serialize_message(msg))
        for k, (tk, p) in enumerate(zip(t, pos, strict=True)):
            m = PointStamped()
            m.header.frame_id = 'fixture'
            m.header.stamp = seconds_to_stamp(T0 * 1e-9 + tk)
            m.point.x, m.point.y, m.point.z = (float(v) for v in p)
            writer.write(cx, T0 + int(tk * 1e9) + k, serialize_message(m))
    return t, pos


def _latched_qos():
    return [bag_qos(LATCHED)]


class Harness:
    """geometry_node and a collector on one private context, spun in a thread."""

    def __init__(self, context, cache_dir):
        import rclpy
        self.node = GeometryNode(context=context, parameter_overrides=[
            Parameter('fixture_config', value=str(CH3)),
            Parameter('cache_dir', value=str(cache_dir)),
            Parameter('mesh_period', value=1.0)])
        self.sink = rclpy.create_node('sink', context=context)
        self.mass = []
        self.diag = []
        self.meshes = []
        deep = QoSProfile(depth=10000, reliability=ReliabilityPolicy.RELIABLE,
                          durability=DurabilityPolicy.TRANSIENT_LOCAL)
        self.sink.create_subscription(MassProperties, '/cell/workpiece/mass_properties',
                                      self.mass.append, deep)
        self.sink.create_subscription(DiagnosticArray, '/diagnostics',
                                      lambda m: self.diag.extend(m.status), 50)
        from visualization_msgs.msg import Marker
        self.sink.create_subscription(Marker, '/cell/workpiece/mesh', self.meshes.append,
                                      LATCHED)
        # One thread, as the cell runs it (rclpy's multi-threaded executor costs ~10 ms a
        # callback here); the schedule and the meshes are built in the node's own threads.
        self.executor = SingleThreadedExecutor(context=context)
        self.executor.add_node(self.node)
        self.executor.add_node(self.sink)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def wait(self, predicate, timeout=30.0):
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if predicate():
                return True
            time.sleep(0.02)
        return False

    def close(self):
        self.executor.shutdown()
        self.thread.join(timeout=5)
        self.node.destroy_node()
        self.sink.destroy_node()


@pytest.fixture(scope='module')
def ch3():
    return load_config(CH3)


def test_replayed_bag_gives_the_schedule_mass_properties(ros_context, tmp_path, ch3):
    path = tp.step_milling(ch3, 0.0254, 0.005, 0.0127, 0.005)
    bag = tmp_path / 'positions'
    write_bag(bag, path, far_at=300)
    expected = geo.build_schedule(ch3, path)
    h = Harness(ros_context, tmp_path / 'cache')
    try:
        # The path first (as the cell publishes it before cutting), then the positions once
        # the node has its schedule.
        for topics, ready in ((['/cell/tool/path'], lambda: h.node.tracker is not None),
                              (['/cell/tool/position'], lambda: True)):
            player = BagPlayer(bag, topics=topics, fast=True, wait_for_subscribers=1,
                               wait_timeout=30.0, clock=False, context=ros_context)
            try:
                player.play()
            finally:
                player.close()
            assert h.wait(ready)
        done = len(expected) - 1
        assert h.wait(lambda: h.mass and h.mass[-1].increment == done), (
            h.mass[-1].increment if h.mass else None)
        last = h.mass[-1]
        assert last.mass == pytest.approx(expected.mass[-1], rel=1e-12)
        assert last.removed_fraction == pytest.approx(expected.removed_fraction[-1], rel=1e-12)
        assert last.pass_index == 2
        assert last.header.frame_id == 'fixture'
        masses = [m.mass for m in h.mass]
        assert np.all(np.diff(masses) <= 1e-12)             # material only goes away
        rows = [m.increment for m in h.mass]
        assert np.all(np.diff(rows) >= 0)                   # never backwards
        # Stamped with the positions that reached them (data time), in order; a row again
        # only as the heartbeat, at least 0.05 s of data time after the last message.
        stamps = np.array([m.header.stamp.sec + m.header.stamp.nanosec * 1e-9
                           for m in h.mass])
        assert np.all(np.diff(stamps) > 0) and stamps[0] >= T0 * 1e-9
        again = np.flatnonzero(np.diff(rows) == 0)
        assert np.all(np.diff(stamps)[again] >= 0.05 - 1e-9)
        # The far position was reported and not used.
        assert any(s.level == DiagnosticStatus.WARN and 'from the path: not used' in s.message
                   for s in h.diag), {(s.level, s.message) for s in h.diag}
        assert any('computed' in s.message for s in h.diag), [s.message for s in h.diag]
        # A mesh of the cut part arrives (TRIANGLE_LIST, whole triangles).
        assert h.wait(lambda: h.meshes and len(h.meshes[-1].points) % 3 == 0
                      and h.node._mesh_row == done, 10.0)
    finally:
        h.close()

    # A restarted node finds the cached schedule and resumes from the next position.
    h2 = Harness(ros_context, tmp_path / 'cache')
    try:
        from fixture_msgs.msg import ToolPath as ToolPathMsg
        pub_path = h2.sink.create_publisher(ToolPathMsg, '/cell/tool/path', LATCHED)
        pub_pos = h2.sink.create_publisher(PointStamped, '/cell/tool/position', 10)
        pub_path.publish(toolpath_to_msg(path))
        assert h2.wait(lambda: any('loaded from cache' in s.message for s in h2.diag))
        mid = path.points[6] * 0.5 + path.points[7] * 0.5     # middle of pass 2's cut
        m = PointStamped()
        m.header.frame_id = 'fixture'
        m.point.x, m.point.y, m.point.z = (float(v) for v in mid)
        assert h2.wait(lambda: pub_pos.get_subscription_count() >= 1)
        pub_pos.publish(m)
        assert h2.wait(lambda: h2.mass and h2.mass[-1].pass_index == 2)
        row = h2.mass[-1].increment
        assert 0 < row < len(expected) - 1
        assert h2.mass[-1].mass == pytest.approx(expected.mass[row], rel=1e-12)
    finally:
        h2.close()


def test_path_into_a_fixture_element_is_an_error_diagnostic(ros_context, tmp_path, ch3):
    tool = ch3.operation.tool
    pts = np.array([[-0.075, 0.075, 0.2], [-0.075, 0.075, -0.16]])
    path = tp.ToolPath('crash', tool, 262.0, 0.1, pts[:, 0], pts[:, 1], pts[:, 2],
                       np.array([0.0, 4.0]), np.array([1, 1], np.uint32),
                       np.array([False, True]))
    h = Harness(ros_context, tmp_path / 'cache')
    try:
        from fixture_msgs.msg import ToolPath as ToolPathMsg
        pub = h.sink.create_publisher(ToolPathMsg, '/cell/tool/path', LATCHED)
        pub.publish(toolpath_to_msg(path))
        assert h.wait(lambda: any(s.level == DiagnosticStatus.ERROR
                                  and 'fixture element L4' in s.message
                                  for s in h.diag))
        assert not h.mass
    finally:
        h.close()
