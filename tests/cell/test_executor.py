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


def test_spin_events_survives_an_entity_destroyed_under_it():
    """spin_once raising InvalidHandle (an entity destroyed by another thread while its
    event waited) drops that event; the loop goes on until it is stopped, as rclpy's own
    executors do, instead of the spinning thread dying with the cell's every node."""
    import threading

    from rclpy.exceptions import InvalidHandle

    from fixture_nodes.cell.suite import spin_events

    stopping = threading.Event()

    class Executor:
        calls = 0

        class context:          # noqa: N801 - stands in for rclpy's Context
            @staticmethod
            def ok() -> bool:
                return True

        def spin_once(self, timeout_sec: float) -> None:
            self.calls += 1
            if self.calls in (2, 3):
                raise InvalidHandle('cannot use Destroyable because destruction was '
                                    'requested')
            if self.calls == 6:
                stopping.set()

    executor = Executor()
    assert spin_events(executor, stopping) == 2
    assert executor.calls == 6


def test_stop_discovery_from_another_thread_leaves_the_timer_to_stop(ros_context, tmp_path):
    """The recorder's discovery timer, stopped from a thread that is not the executor's,
    is cancelled there and destroyed by stop(): a timer destroyed under a spinning
    EventsExecutor can make its spin_once raise."""
    import threading

    from fixture_nodes.bag.recorder import Recorder
    from fixture_nodes.cell.suite import make_executor, spin_events
    from fixture_nodes.ros import LeanNode

    node = LeanNode('recorder_probe', context=ros_context, start_parameter_services=False)
    executor = make_executor('events', ros_context)
    executor.add_node(node)
    stopping = threading.Event()
    dropped = []
    thread = threading.Thread(target=lambda: dropped.append(spin_events(executor, stopping)))
    thread.start()
    recorder = Recorder(tmp_path / 'out', ['/cell/contacts/margins'], node=node,
                        discovery_period=0.001)
    try:
        recorder.start()
        timer = recorder._timer
        recorder.stop_discovery()
        assert timer.is_canceled() and timer in node.timers
    finally:
        stopping.set()
        thread.join(timeout=5)
        executor.shutdown()
        recorder.stop()
        assert timer not in node.timers
        node.destroy_node()
    assert dropped == [0]


def test_a_replay_whose_executor_dies_fails_at_once_naming_it(monkeypatch):
    """The executor's thread ending with an error stops every node of the cell: the replay
    says so at once instead of waiting out its stall (60 s here) or its timeout."""
    import time

    import pytest

    from fixture_nodes.cell import suite
    from fixture_nodes.cell.replay import replay, ReplayError

    from conftest import ROOT

    def dead(executor, stopping, period=0.05):
        raise RuntimeError('the executor broke')

    monkeypatch.setattr(suite, 'spin_events', dead)
    t0 = time.monotonic()
    with pytest.raises(ReplayError, match='executor of the nodes stopped: RuntimeError: the '
                       'executor broke'):
        replay(ROOT / 'bags' / 'stable', stall=60.0, executor='events')
    assert time.monotonic() - t0 < 30.0


def test_an_async_service_falls_back_to_the_single_threaded_executor(ros_context):
    """The EventsExecutor does not await a coroutine callback (the planner's service: its
    response would be the coroutine, never sent): a cell with clamp_planner_node takes the
    SingleThreadedExecutor, and its service answers."""
    import rclpy

    from fixture_msgs.srv import RecommendClamps

    cell = Cell(str(CH3), ('clamp_planner',), context=ros_context, executor='events')
    node = rclpy.create_node('recommend_probe', context=ros_context)
    try:
        assert cell.executor_kind == 'single'
        cell.start()
        client = node.create_client(RecommendClamps, '/cell/clamps/recommend')
        assert client.wait_for_service(timeout_sec=10.0)
        spinner = SingleThreadedExecutor(context=ros_context)
        spinner.add_node(node)
        future = client.call_async(RecommendClamps.Request())
        spinner.spin_until_future_complete(future, timeout_sec=60.0)
        response = future.result()
        assert response is not None and (response.success or response.message)
    finally:
        node.destroy_node()
        cell.stop()
