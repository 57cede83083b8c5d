"""Sensor QoS: a best-effort driver connects to an input set to best_effort and is received;
against the default (reliable) input the pairing is a WARN naming the topic and both
profiles."""


from rclpy.parameter import Parameter
from rclpy.qos import qos_profile_sensor_data

from fixture_msgs.msg import WrenchBatch
from fixture_nodes.nodes.dynamics_node import DynamicsNode
from fixture_nodes.ros import WARN

from conftest import CONFIG_DIR, spin_until

CONFIG = str(CONFIG_DIR / 'deng2006_ch3.yaml')



def _batch(node, t0):
    msg = WrenchBatch(sample_period=1e-4)
    msg.header.stamp.sec = t0
    msg.header.frame_id = node.config.sensors['dynamometer'].frame_id \
        if 'dynamometer' in node.config.sensors else 'fixture'
    for field in ('force_x', 'force_y', 'force_z', 'torque_x', 'torque_y', 'torque_z'):
        setattr(msg, field, [0.0] * 100)
    return msg


def test_best_effort_driver_against_a_reliable_input_is_a_warn(ros_node):
    peer, executor = ros_node
    node = DynamicsNode(context=peer.context, parameter_overrides=[
        Parameter('fixture_config', value=CONFIG)])
    executor.add_node(node)
    try:
        peer.create_publisher(WrenchBatch, '/cell/dynamometer/wrench_batch',
                              qos_profile_sensor_data)
        assert spin_until(executor, lambda: 'incompatible QoS' in node.diagnostics.message)
        text = node.diagnostics.message
        assert node.diagnostics.level == WARN
        assert '/cell/dynamometer/wrench_batch' in text and '(reliability)' in text
        assert 'this subscription is reliable, volatile, keep_all' in text
        assert 'the publisher offers best_effort, volatile;' in text
    finally:
        executor.remove_node(node)
        node.destroy_node()


def test_best_effort_input_receives_a_best_effort_driver(ros_node):
    peer, executor = ros_node
    node = DynamicsNode(context=peer.context, parameter_overrides=[
        Parameter('fixture_config', value=CONFIG), Parameter('wrench_qos', value='best_effort')])
    executor.add_node(node)
    try:
        pub = peer.create_publisher(WrenchBatch, '/cell/dynamometer/wrench_batch',
                                    qos_profile_sensor_data)
        assert spin_until(executor, lambda: pub.get_subscription_count() == 1)
        topic = node.topics['dynamometer/wrench_batch']
        for k in range(3):
            pub.publish(_batch(node, 1 + k))
        assert spin_until(executor, lambda: node.received.get(topic, 0) == 3)
        assert 'incompatible' not in node.diagnostics.message
    finally:
        executor.remove_node(node)
        node.destroy_node()


def test_input_qos_choices():
    import pytest

    from fixture_nodes.ros import input_qos, LOSSLESS, SENSOR
    assert input_qos('reliable') is LOSSLESS and input_qos('best_effort') is SENSOR
    with pytest.raises(ValueError, match='reliable, best_effort'):
        input_qos('sensor')
