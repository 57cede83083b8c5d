"""The dynamics, stability and accelerometer monitor nodes running with a probe."""

import pytest

from fixture_nodes.cell.suite import Cell

from .probe import CH3, Probe, wait


@pytest.fixture
def suite(ros_context):
    cell = Cell(str(CH3), ('dynamics', 'stability', 'accel_monitor'), context=ros_context)
    probe = Probe(ros_context)
    cell.executor.add_node(probe.node)
    cell.start()
    dyn = cell.node('dynamics_node')
    # Every link of the graph matched before anything is sent (volatile topics).
    assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                and dyn.motion_pub.get_subscription_count() >= 2
                and dyn.accel_pub.get_subscription_count() >= 2
                and cell.node('stability_node').pub.get_subscription_count() >= 1
                and probe.measured.get_subscription_count() >= 1)
    yield cell, probe
    cell.stop()
    probe.node.destroy_node()
