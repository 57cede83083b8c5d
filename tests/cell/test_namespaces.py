"""Two cells in two namespaces on one graph: each hears only its own inputs and publishes
only under its namespace."""

import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from fixture_msgs.msg import ContactMargins, WorkpieceMotionBatch, WrenchBatch
from fixture_nodes.cell.suite import Cell
from fixture_nodes.ros import LOSSLESS, STREAM

from conftest import CONFIG_DIR

CONFIG = str(CONFIG_DIR / 'deng2006_ch3.yaml')


def _batch(k, frame):
    msg = WrenchBatch(sample_period=1e-4)
    msg.header.stamp.sec = 1
    msg.header.stamp.nanosec = k * 10_000_000
    msg.header.frame_id = frame
    msg.force_x = [50.0] * 100
    msg.force_y, msg.force_z = [20.0] * 100, [-30.0] * 100
    msg.torque_x = msg.torque_y = msg.torque_z = [0.0] * 100
    return msg


def test_two_cells_in_two_namespaces_do_not_hear_each_other():
    cells = {ns: Cell(CONFIG, nodes=('dynamics', 'stability'), namespace=ns).start()
             for ns in ('/cellA', '/cellB')}
    context = Context()
    rclpy.init(context=context)
    peer = rclpy.create_node('namespace_probe', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(peer)
    heard = {(ns, kind): [] for ns in cells for kind in ('motion', 'margins')}
    try:
        for ns in cells:
            peer.create_subscription(WorkpieceMotionBatch, f'{ns}/cell/workpiece/motion_batch',
                                     heard[ns, 'motion'].append, STREAM)
            peer.create_subscription(ContactMargins, f'{ns}/cell/contacts/margins',
                                     heard[ns, 'margins'].append, STREAM)
        dyn = {ns: cell.node('dynamics_node') for ns, cell in cells.items()}
        assert dyn['/cellA'].topics['dynamometer/wrench_batch'] == \
            '/cellA/cell/dynamometer/wrench_batch'
        pub = peer.create_publisher(WrenchBatch, '/cellA/cell/dynamometer/wrench_batch',
                                    LOSSLESS)
        deadline = time.monotonic() + 10
        while pub.get_subscription_count() < 1 and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        frame = dyn['/cellA'].config.sensors['dynamometer'].frame_id
        for k in range(20):
            pub.publish(_batch(k, frame))
        deadline = time.monotonic() + 20
        while (len(heard['/cellA', 'margins']) < 5 or len(heard['/cellA', 'motion']) < 20) \
                and time.monotonic() < deadline:
            executor.spin_once(timeout_sec=0.05)
        for _ in range(20):             # anything that would reach B has had time to
            executor.spin_once(timeout_sec=0.02)
        assert len(heard['/cellA', 'motion']) == 20 and len(heard['/cellA', 'margins']) >= 5
        assert sum(dyn['/cellA'].received.values()) == 20
        assert heard['/cellB', 'motion'] == [] and heard['/cellB', 'margins'] == []
        assert sum(dyn['/cellB'].received.values()) == 0
        # Nothing of either cell is left on the absolute /cell/... names.
        names = {name for name, _ in peer.get_topic_names_and_types()}
        assert not any(name.startswith('/cell/') for name in names), sorted(names)
    finally:
        executor.shutdown()
        peer.destroy_node()
        rclpy.try_shutdown(context=context)
        for cell in cells.values():
            cell.stop()
