"""The cell's executor: 'events' is rclpy's EventsExecutor unless a node has a guard
condition (dynamics_node at MRE5), then the SingleThreadedExecutor."""

from rclpy.executors import SingleThreadedExecutor

from fixture_nodes.cell.suite import Cell, MONITORING

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


def test_events_executor_is_used_without_guard_conditions(ros_context):
    cell = Cell(str(CH3), MONITORING, context=ros_context, executor='events')
    try:
        assert cell.executor_kind == 'events'
        assert not isinstance(cell.executor, SingleThreadedExecutor)
    finally:
        cell.stop()


def test_a_guard_condition_falls_back_to_the_single_threaded_executor(ros_context):
    cell = Cell(str(CH3), ('dynamics',), context=ros_context, executor='events',
                overrides={'dynamics': {'mre_level': 5}})
    try:
        assert any(True for _ in cell.node('dynamics_node').guards)
        assert cell.executor_kind == 'single'
        assert isinstance(cell.executor, SingleThreadedExecutor)
    finally:
        cell.stop()
