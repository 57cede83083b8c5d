"""The guard of every node (issue #13): an unexpected exception in a callback is an ERROR
on /diagnostics naming the topic and the exception, bytes that are not the message's type
a WARN naming the field; the message is dropped, the node and the executor that serves the
other nodes go on."""

import contextlib
import threading

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.serialization import serialize_message
from std_msgs.msg import String

from fixture_msgs.msg import WrenchBatch
from fixture_nodes.ros import CellNode

from conftest import wait


class Fragile(CellNode):
    def __init__(self, **kwargs):
        super().__init__('fragile_node', 'fragile', **kwargs)
        self.taken = []
        self.create_subscription(String, 'in', self.on_message, 10)

    def on_message(self, msg: String) -> None:
        if msg.data == 'bad':
            raise KeyError('a bug')
        self.taken.append(msg.data)



class Taker(CellNode):
    """Takes WrenchBatch as bytes read into views (the stream nodes' inputs)."""

    def __init__(self, **kwargs):
        super().__init__('taker_node', 'taker', **kwargs)
        self.taken = []
        self.create_subscription(WrenchBatch, 'in', lambda m: self.taken.append(
            m.force_x.tolist()), 10, view=True)


@contextlib.contextmanager
def spinning(context, node):
    """``node`` and a probe (which hears /diagnostics into ``probe.statuses``) spun by one
    executor in a thread; yields (probe, thread)."""
    probe = rclpy.create_node('guard_probe', context=context)
    probe.statuses = []
    probe.create_subscription(DiagnosticArray, '/diagnostics',
                              lambda m: probe.statuses.extend(m.status), 100)
    executor = SingleThreadedExecutor(context=context)
    for n in (node, probe):
        executor.add_node(n)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        yield probe, thread
    finally:
        executor.shutdown()
        node.destroy_node()
        probe.destroy_node()


def test_an_exception_in_a_callback_is_an_error_and_the_node_goes_on(ros_context):
    fragile = Fragile(context=ros_context)
    with spinning(ros_context, fragile) as (probe, thread):
        statuses, echoed = probe.statuses, []
        pub = probe.create_publisher(String, '/in', 10)
        # Another subscription on the same executor: it is still served after the error.
        probe.create_subscription(String, '/in', lambda m: echoed.append(m.data), 10)
        assert wait(lambda: pub.get_subscription_count() == 2)
        for data in ('good', 'bad', 'bad', 'after'):
            pub.publish(String(data=data))
        assert wait(lambda: fragile.taken == ['good', 'after'] and len(echoed) == 4)
        assert fragile.callback_errors == 2 and thread.is_alive()
        assert wait(lambda: any(s.level == DiagnosticStatus.ERROR for s in statuses))
        error = next(s for s in statuses if s.level == DiagnosticStatus.ERROR)
        assert error.name == 'fragile_node: fragile'
        assert error.message == ("in: message dropped after an internal error KeyError: "
                                 "'a bug'"), error.message


def test_a_node_that_takes_bytes_that_are_not_its_type_says_so_and_goes_on(ros_context):
    taker = Taker(context=ros_context)
    with spinning(ros_context, taker) as (probe, thread):
        pub = probe.create_publisher(WrenchBatch, '/in', 10)
        assert wait(lambda: pub.get_subscription_count() == 1)
        good = WrenchBatch()
        good.force_x = [1.0, 2.0]
        data = serialize_message(good)
        for message in (data, data[:40], data):       # the second one cut short
            pub.publish(message)
        assert wait(lambda: len(taker.taken) == 2)
        assert taker.taken == [[1.0, 2.0], [1.0, 2.0]] and thread.is_alive()
        said = 'bytes are not its type'
        assert wait(lambda: any(said in s.message for s in probe.statuses))
        text = next(s.message for s in probe.statuses if said in s.message)
        assert text == ('in: message dropped, its bytes are not its type: WrenchBatch.force_x:'
                        ' needs 16 bytes at offset 32, the message has 36'), text
