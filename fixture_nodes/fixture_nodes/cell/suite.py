"""Start the node suite: in one process (one executor) or as separate processes.

``fixture-cell run CONFIG`` is what ``ros2 launch fixture_nodes cell.launch.py`` does on a
ROS install: geometry_node, dynamics_node, stability_node, accel_monitor_node and view_node
with the parameters of ``config/cell_params.yaml`` and ``fixture_config`` set to CONFIG.
"""

from __future__ import annotations

import sys
import threading
import time

import rclpy
from rclpy.context import Context
from rclpy.exceptions import InvalidHandle
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.parameter import Parameter

from fixture_nodes.resources import default_params

NODES = {
    'geometry': ('fixture_nodes.nodes.geometry_node', 'GeometryNode'),
    'dynamics': ('fixture_nodes.nodes.dynamics_node', 'DynamicsNode'),
    'stability': ('fixture_nodes.nodes.stability_node', 'StabilityNode'),
    'accel_monitor': ('fixture_nodes.nodes.accel_monitor_node', 'AccelMonitorNode'),
    'clamp_planner': ('fixture_nodes.nodes.clamp_planner_node', 'ClampPlannerNode'),
    'view': ('fixture_nodes.nodes.view_node', 'ViewNode'),
}
# The monitoring pipeline that a replay runs (the planner answers service calls).
MONITORING = ('geometry', 'dynamics', 'stability', 'accel_monitor', 'view')


class Cell:
    """The chosen nodes on one private context and a multi-threaded executor."""

    def __init__(self, config: str, nodes=MONITORING, use_sim_time: bool = False,
                 params_file: str | None = None, context: Context | None = None,
                 overrides: dict | None = None, namespace: str | None = None,
                 executor: str = 'single'):
        """``namespace`` (e.g. /cellB) moves the whole cell: its topics and service are
        relative names (``cell/...``) resolved in it. ``executor``: 'single' (rclpy's
        SingleThreadedExecutor) or 'events' (rclpy's experimental EventsExecutor, see
        :func:`make_executor`; 'single' for a cell with a guard condition, MRE5)."""
        import importlib
        self.own_context = context is None
        self.context = context or Context()
        if self.own_context:
            rclpy.init(args=['--ros-args', '--params-file',
                             str(params_file or default_params())], context=self.context)
        base = [Parameter('fixture_config', value=str(config)),
                Parameter('use_sim_time', value=use_sim_time)]
        self.nodes = []
        for key in nodes:
            module, cls = NODES[key]
            extra = [Parameter(k, value=v) for k, v in (overrides or {}).get(key, {}).items()]
            node_cls = getattr(importlib.import_module(module), cls)
            kwargs = {'namespace': namespace} if namespace else {}
            self.nodes.append(node_cls(context=self.context, parameter_overrides=base + extra,
                                       **kwargs))
        # One thread: rclpy's multi-threaded executor costs tens of ms per callback under
        # load (GIL, wait-set rebuilds); the slow work (static re-solve, geometry schedule)
        # already runs in the nodes' own worker threads.
        if executor == 'events' and not all(events_ready(node) for node in self.nodes):
            executor = 'single'
        self.executor = make_executor(executor, self.context)
        self.executor_kind = executor
        self._stopping = threading.Event()
        for node in self.nodes:
            self.executor.add_node(node)
        self.thread = None
        # What ended the spinning thread of start() other than stop() or shutdown: every
        # node of the cell stops with it, so a caller that waits on the nodes checks this.
        self.error: BaseException | None = None

    def node(self, name: str):
        return next(n for n in self.nodes if n.get_name() == name)

    def start(self) -> Cell:
        self.thread = threading.Thread(target=self._spin, daemon=True)
        self.thread.start()
        return self

    def spin(self) -> None:
        """Spin the cell's executor in this thread until :meth:`stop` or shutdown."""
        if self.executor_kind == 'events':
            spin_events(self.executor, self._stopping)
        else:
            self.executor.spin()

    def _spin(self) -> None:
        try:
            self.spin()
        except ExternalShutdownException:
            pass
        except BaseException as exc:       # noqa: BLE001 - kept for the waiting caller
            self.error = exc
            raise

    def stop(self) -> None:
        if self.executor_kind == 'events':
            # Its shutdown() from another thread than the spinning one hangs (rclpy 7.1.5):
            # stop the spin loop first, then shut it down here.
            self._stopping.set()
            if self.thread is not None:
                self.thread.join(timeout=5)
        self.executor.shutdown()
        if self.thread is not None:
            self.thread.join(timeout=5)
        for node in self.nodes:
            node.destroy_node()
        if self.own_context:
            rclpy.try_shutdown(context=self.context)


EXECUTORS = ('single', 'events')


def events_ready(node) -> bool:
    """Whether rclpy's EventsExecutor (7.1.5) serves every callback of ``node``: it takes
    no guard conditions (dynamics_node's FE completion at MRE5: the first spin_once raises)
    and does not await a coroutine callback (clamp_planner_node's service: the response is
    the coroutine itself, send_response raises TypeError and the request is never
    answered); bench/events_executor_hang.py reproduces both."""
    import inspect
    if any(True for _ in node.guards):      # a generator, always true: the count tells
        return False
    entities = (*node.services, *node.subscriptions, *node.timers)
    return not any(inspect.iscoroutinefunction(getattr(e, 'callback', None))
                   for e in entities)


def make_executor(kind: str, context: Context):
    """The executor of a cell: 'single' (rclpy's SingleThreadedExecutor) or 'events'
    (rclpy.experimental.EventsExecutor: its C++ event queue takes each message without
    rebuilding a wait set, 5-7 x less CPU per callback here; spin it with
    :func:`spin_events`, not ``spin()``, see docs/performance.md)."""
    if kind == 'single':
        return SingleThreadedExecutor(context=context)
    if kind == 'events':
        from rclpy.experimental import EventsExecutor
        # It enables faulthandler on sys.stderr, which must then be a file descriptor: not
        # so in a notebook or under pytest's capsys ('fileno' raised). The process's own
        # stderr takes the crash dump instead.
        saved = sys.stderr
        try:
            saved.fileno()
        except (AttributeError, OSError, ValueError):
            sys.stderr = sys.__stderr__
        try:
            return EventsExecutor(context=context)
        finally:
            sys.stderr = saved
    raise ValueError(f'executor must be one of {", ".join(EXECUTORS)}, got {kind!r}')


def spin_events(executor, stopping: threading.Event, period: float = 0.05) -> int:
    """Spin an EventsExecutor in this thread until ``stopping`` is set or the context
    shuts down: ``spin_once`` in a loop, so that the owner can end it without calling
    ``shutdown()`` on a spinning EventsExecutor from another thread; its ``spin()`` in a
    thread also hangs a publishing thread (rclpy 7.1.5, bench/events_executor_hang.py).

    An entity destroyed by another thread while its event waits in the queue makes
    ``spin_once`` raise InvalidHandle; the event is dropped and the loop goes on, as
    rclpy's own executors do (seen once in a replay: the spinning thread died of it and
    the replay stopped making progress). Returns the number of such events."""
    dropped, context, checked = 0, executor.context, 0.0
    spin_once, is_set, clock = executor.spin_once, stopping.is_set, time.monotonic
    while not is_set():
        # The context's state is checked once per period, not per event: ok() takes two
        # locks, about as much as the loop's other work per message.
        now = clock()
        if now - checked >= period:
            if not context.ok():
                break
            checked = now
        try:
            spin_once(timeout_sec=period)
        except InvalidHandle:
            dropped += 1
        except ExternalShutdownException:   # the context shut down since it was checked
            break
    return dropped
