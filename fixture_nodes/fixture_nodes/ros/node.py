"""The base node of the suite and the entry-point body every node shares."""

from __future__ import annotations

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node

from fixture_nodes.ros.diagnostics import Diagnostics, ERROR


class CellNode(Node):
    """A Node with lean QoS-event handling, for the nodes on the stream's path.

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
        return super().create_subscription(msg_type, topic, callback, qos_profile, *args,
                                           event_callbacks=event_callbacks, **kwargs)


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
