"""The base node of the suite and the entry-point body every node shares."""

from __future__ import annotations

import functools
import time
from typing import TYPE_CHECKING

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node

from fixture_nodes.ros import cdr
from fixture_nodes.ros.diagnostics import Diagnostics, ERROR, WARN
from fixture_nodes.ros.params import declare
from fixture_nodes.ros.qos import describe, qos_compatible

if TYPE_CHECKING:
    from fixture_nodes.model.config import FixtureConfig


class LeanNode(Node):
    """A Node with lean QoS-event handling and guarded callbacks, for every node on the
    stream's path (the suite's nodes, the replay's recorder).

    Guard: an unexpected exception in a subscription or timer callback is an ERROR (on
    /diagnostics when the node has them, else the log) naming the topic or timer and the
    exception; that message is dropped and the node goes on: a node survives every
    message, and one bad message never stops the executor that serves the others.

    rclpy gives every publisher and subscription two default event handlers (incompatible
    QoS and type), each a waitable that the executor visits on every spin: with ~40 of
    them a spin costs about twice as much. Here publishers get none and subscriptions only
    the incompatible-QoS warning (the subscriber's side of every mismatch).
    """

    # [ns] the latest header stamp of any message this node took (its outputs' data time
    # where no input stamps them, e.g. /diagnostics).
    data_time = 0
    # Callbacks of this node running now: a replay that sees its counters complete and
    # this at 0 knows that the node has handled (and published) all it took.
    in_callback = 0

    def create_publisher(self, *args, event_callbacks=None, **kwargs):
        if event_callbacks is None:
            event_callbacks = PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=event_callbacks, **kwargs)

    def create_subscription(self, msg_type, topic, callback, qos_profile, *args,
                            event_callbacks=None, view: bool = False, **kwargs):
        """rclpy's, with the guard and lean event handlers; ``view``: take each message as
        its CDR bytes and give ``callback`` a :mod:`fixture_nodes.ros.cdr` view of it
        (same field names, arrays over the bytes: no per-field construction), bytes that
        are not a ``msg_type`` going to :meth:`unreadable`."""
        read = None
        if view:
            read = cdr.reader(msg_type)
            kwargs['raw'] = True
        if event_callbacks is None:
            def warn(event, topic=topic, ours=qos_profile):
                self.incompatible_qos(topic, ours, event)
            event_callbacks = SubscriptionEventCallbacks(incompatible_qos=warn,
                                                         use_default_callbacks=False)
        return super().create_subscription(msg_type, topic,
                                           self.guarded(callback, topic, read),
                                           qos_profile, *args,
                                           event_callbacks=event_callbacks, **kwargs)

    def create_timer(self, timer_period_sec, callback, *args, **kwargs):
        return super().create_timer(timer_period_sec,
                                    self.guarded(callback, f'timer {callback.__name__}'),
                                    *args, **kwargs)

    def report(self, level: int, text: str, **values) -> None:
        """``text`` at ``level`` (WARN, ERROR) on /diagnostics when the node has them (with
        ``values``), else on its log."""
        diagnostics = getattr(self, 'diagnostics', None)
        if diagnostics is not None:
            diagnostics.set(level, text, **values)
        elif level == ERROR:
            self.get_logger().error(text)
        else:
            self.get_logger().warning(text)

    def unreadable(self, topic: str, error: cdr.CdrError) -> None:
        """A message on ``topic`` whose bytes are not its type: dropped, with a WARN (on
        /diagnostics when the node has them, else the log) naming the topic, the field and
        the reason. A node that counts its rejections counts it there."""
        text = f'{topic}: message dropped, its bytes are not its type: {error}'
        self.report(WARN, text)

    def incompatible_qos(self, topic: str, ours, event) -> None:
        """A publisher of ``topic`` offers a QoS that cannot serve this subscription: a WARN
        naming the topic and both profiles (nothing is received from that publisher)."""
        name = self.resolve_topic_name(topic)
        theirs = sorted({describe(info.qos_profile)
                         for info in self.get_publishers_info_by_topic(name)
                         if not qos_compatible(info.qos_profile, ours)})
        policy = event.last_policy_kind.name.lower().removeprefix('rmw_qos_policy_')
        text = (f'{name}: incompatible QoS ({policy}): '
                f'this subscription is {describe(ours)}, the publisher offers '
                f'{" / ".join(theirs) or "an incompatible profile"}; nothing is received '
                f'from it (choose the input QoS parameter to match)')
        self.report(WARN, text)

    def guarded(self, callback, what: str, read=None):
        """``callback`` that reports and drops an unexpected exception instead of raising
        it into the executor (which would stop every node it serves); with ``read``, its
        message is first read from the bytes taken."""
        @functools.wraps(callback)      # rclpy reads the signature (message info or not)
        def call(*args):
            if read is not None:
                try:
                    args = (read(args[0]), *args[1:])
                except cdr.CdrError as exc:
                    self.unreadable(what, exc)
                    return None
            header = getattr(args[0], 'header', None) if args else None
            if header is not None:          # the data time of the latest input [ns]
                try:
                    t = header.stamp.sec * 1_000_000_000 + header.stamp.nanosec
                    if t > self.data_time:
                        self.data_time = t
                except AttributeError:
                    pass
            self.in_callback += 1
            try:
                return callback(*args)
            except Exception as exc:   # noqa: BLE001 - the guard of last resort
                self.callback_errors = getattr(self, 'callback_errors', 0) + 1
                text = (f'{what}: message dropped after an internal error '
                        f'{type(exc).__name__}: {exc}')
                self.report(ERROR, text, callback_errors=self.callback_errors)
                return None
            finally:
                self.in_callback -= 1
        return call


class CellNode(LeanNode):
    """A node of the suite: what all five share, once.

    ``self.diagnostics`` is the node's one status on /diagnostics, named after its
    ``task``; :meth:`load_fixture_config` declares the ``fixture_config`` parameter and
    reads the file; :meth:`main` is the entry point (``main = MyNode.main`` in the node's
    module), with ``executor_threads`` threads.
    """

    executor_threads = 1
    # [s] monotonic time of the latest input, and a patience tick seen since: what the
    # nodes that let waiting data go after ``input_patience`` without input measure from.
    _last_input = 0.0
    _armed = False

    def __init__(self, node_name: str, task: str, **kwargs):
        super().__init__(node_name, **kwargs)
        self.diagnostics = Diagnostics(self, task)

    def inputs_held(self) -> None:
        """More inputs are on their way, held back by a fast replay's player (called from
        its thread): the wait of ``input_patience`` for inputs that have stopped starts
        again, so that data waiting for a stream that is only held is never let go early
        (its outputs would then depend on the machine's load)."""
        self._last_input, self._armed = time.monotonic(), False

    def load_fixture_config(self) -> FixtureConfig | None:
        """Declare the read-only ``fixture_config`` parameter and load the file it names:
        the config, or None with an ERROR diagnostic naming the problem (the node stays up
        and says why)."""
        from fixture_nodes.model.config import ConfigError, load_config
        path = declare(self, 'fixture_config', '', 'fixture configuration YAML',
                       read_only=True)
        try:
            if not path:
                raise ConfigError('parameter fixture_config is not set')
            return load_config(path)
        except ConfigError as exc:
            self.diagnostics.set(ERROR, f'no fixture config: {exc}')
            return None

    @classmethod
    def main(cls, args=None) -> None:
        """Entry point: run this node until Ctrl-C or shutdown."""
        run_node(cls, args, cls.executor_threads)


def run_node(node_class, args=None, threads: int = 1) -> None:
    """Entry point body of every node: init, spin until Ctrl-C or shutdown, clean up.

    ``threads`` > 1 uses a MultiThreadedExecutor (for a node whose slow callback has its
    own callback group, e.g. the clamp planner's service)."""
    import rclpy
    from rclpy.executors import (
        ExternalShutdownException,
        MultiThreadedExecutor,
        SingleThreadedExecutor,
    )
    rclpy.init(args=args)
    node = node_class()
    executor = (MultiThreadedExecutor(num_threads=threads) if threads > 1
                else SingleThreadedExecutor())
    executor.add_node(node)
    try:
        executor.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
