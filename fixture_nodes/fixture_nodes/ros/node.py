"""The base node of the suite and the entry-point body every node shares."""

from __future__ import annotations

import functools

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node

from fixture_nodes.ros.diagnostics import Diagnostics, ERROR


class CellNode(Node):
    """The base node of the suite: lean QoS-event handling, and a guard around every
    subscription and timer callback.

    Guard: an unexpected exception in a callback is an ERROR on /diagnostics naming the
    topic (or timer) and the exception; that message is dropped and the node goes on. A
    node survives every message.

    rclpy gives every publisher and subscription two default event handlers (incompatible
    QoS and type), each a waitable that the executor visits on every spin: with ~40 of
    them a spin costs about twice as much. Here publishers get none and subscriptions only
    the incompatible-QoS warning (the subscriber's side of every mismatch).
    """

    def create_publisher(self, *args, event_callbacks=None, **kwargs):
        if event_callbacks is None:
            event_callbacks = PublisherEventCallbacks(use_default_callbacks=False)
        return super().create_publisher(*args, event_callbacks=event_callbacks, **kwargs)

    def create_subscription(self, msg_type, topic, callback, qos_profile, *args,
                            event_callbacks=None, **kwargs):
        if event_callbacks is None:
            def warn(event, topic=topic):
                self.get_logger().warning(
                    f'{topic}: a publisher offers an incompatible QoS (policy '
                    f'{event.last_policy_kind}); nothing is received from it')
            event_callbacks = SubscriptionEventCallbacks(incompatible_qos=warn,
                                                         use_default_callbacks=False)
        return super().create_subscription(msg_type, topic, self.guarded(callback, topic),
                                           qos_profile, *args,
                                           event_callbacks=event_callbacks, **kwargs)

    def create_timer(self, timer_period_sec, callback, *args, **kwargs):
        return super().create_timer(timer_period_sec,
                                    self.guarded(callback, f'timer {callback.__name__}'),
                                    *args, **kwargs)

    def guarded(self, callback, what: str):
        """``callback`` that reports and drops an unexpected exception instead of raising
        it into the executor (which would stop every node it serves)."""
        @functools.wraps(callback)      # rclpy reads the signature (message info or not)
        def call(*args):
            try:
                return callback(*args)
            except Exception as exc:   # noqa: BLE001 - the guard of last resort
                self.callback_errors = getattr(self, 'callback_errors', 0) + 1
                text = (f'{what}: message dropped after an internal error '
                        f'{type(exc).__name__}: {exc}')
                diagnostics = getattr(self, 'diagnostics', None)
                if diagnostics is not None:
                    diagnostics.set(ERROR, text, callback_errors=self.callback_errors)
                else:
                    self.get_logger().error(text)
                return None
        return call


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


def load_node_config(node: Node, path: str, diagnostics: Diagnostics):
    """The node's fixture config from its ``fixture_config`` parameter, or None with an
    ERROR diagnostic naming the problem (the node stays up and reports it)."""
    from fixture_nodes.model.config import ConfigError, load_config
    try:
        if not path:
            raise ConfigError('parameter fixture_config is not set')
        return load_config(path)
    except ConfigError as exc:
        diagnostics.set(ERROR, f'no fixture config: {exc}')
        return None
