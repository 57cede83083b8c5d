"""The cell's executor: 'events' is rclpy's EventsExecutor unless a node has a guard
condition (dynamics_node at MRE5), then the SingleThreadedExecutor."""

import sys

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


def test_events_executor_is_made_where_stderr_is_no_file(ros_context, monkeypatch):
    """rclpy's EventsExecutor enables faulthandler on sys.stderr, which raised 'fileno' in
    a notebook or under capsys (sys.stderr without a file descriptor): it is made, and
    sys.stderr is left as it was."""
    import io

    from fixture_nodes.cell.suite import make_executor

    text = io.StringIO()
    monkeypatch.setattr(sys, 'stderr', text)
    executor = make_executor('events', ros_context)
    try:
        assert type(executor).__name__ == 'EventsExecutor' and sys.stderr is text
    finally:
        executor.shutdown()
