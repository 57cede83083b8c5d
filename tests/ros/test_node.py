"""The base of every node: without a (valid) fixture config a node stays up and its
diagnostics say why."""

from diagnostic_msgs.msg import DiagnosticStatus
import pytest


@pytest.mark.parametrize('module, cls', [('dynamics_node', 'DynamicsNode'),
                                         ('stability_node', 'StabilityNode'),
                                         ('geometry_node', 'GeometryNode'),
                                         ('accel_monitor_node', 'AccelMonitorNode'),
                                         ('clamp_planner_node', 'ClampPlannerNode')])
def test_node_without_config_stays_up_and_says_why(ros_context, tmp_path, module, cls):
    import importlib

    from rclpy.parameter import Parameter

    from fixture_nodes.ros import CellNode
    node_module = importlib.import_module(f'fixture_nodes.nodes.{module}')
    node_cls = getattr(node_module, cls)
    assert issubclass(node_cls, CellNode) and node_module.main == node_cls.main
    node = node_cls(context=ros_context)
    assert node.diagnostics.level == DiagnosticStatus.ERROR
    assert 'fixture_config' in node.diagnostics.message
    node.destroy_node()
    bad = tmp_path / 'bad.yaml'
    bad.write_text('name: x\n')
    node = node_cls(context=ros_context,
                    parameter_overrides=[Parameter('fixture_config', value=str(bad))])
    assert node.diagnostics.level == DiagnosticStatus.ERROR
    assert 'missing value' in node.diagnostics.message
    node.destroy_node()
