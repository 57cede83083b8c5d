"""Shared fixtures. rclpy tests run in-process, each with a private Context."""

import os
import pathlib
import random

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[1]
CONFIG_DIR = ROOT / 'fixture_nodes' / 'config'

# Keep DDS traffic of the tests on this machine and away from other ROS graphs.
os.environ.setdefault('ROS_AUTOMATIC_DISCOVERY_RANGE', 'LOCALHOST')
os.environ.setdefault('ROS_DOMAIN_ID', str(random.Random(os.getpid()).randint(100, 200)))


@pytest.fixture
def ros_context():
    """A private, initialised rclpy Context, shut down after the test."""
    import rclpy
    context = rclpy.context.Context()
    rclpy.init(context=context)
    try:
        yield context
    finally:
        rclpy.shutdown(context=context)


@pytest.fixture
def ros_node(ros_context):
    """A node and an executor on the private context: (node, executor)."""
    import rclpy
    from rclpy.executors import SingleThreadedExecutor
    node = rclpy.create_node('test_node', context=ros_context)
    executor = SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    try:
        yield node, executor
    finally:
        executor.shutdown()
        node.destroy_node()
