"""The base node of the suite and the entry-point body every node shares."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks
from rclpy.node import Node

from fixture_nodes.ros.diagnostics import Diagnostics, ERROR
from fixture_nodes.ros.params import declare

if TYPE_CHECKING:
    from fixture_nodes.model.config import FixtureConfig


class LeanNode(Node):
    """A Node with lean QoS-event handling, for every node on the stream's path (the
    suite's nodes, the replay's recorder).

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


class CellNode(LeanNode):
    """A node of the suite: what all five share, once.

    ``self.diagnostics`` is the node's one status on /diagnostics, named after its
    ``task``; :meth:`load_fixture_config` declares the ``fixture_config`` parameter and
    reads the file; :meth:`main` is the entry point (``main = MyNode.main`` in the node's
    module), with ``executor_threads`` threads.
    """

    executor_threads = 1

    def __init__(self, node_name: str, task: str, **kwargs):
        super().__init__(node_name, **kwargs)
        self.diagnostics = Diagnostics(self, task)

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
