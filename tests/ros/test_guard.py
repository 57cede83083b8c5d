"""The guard of every node (issue #13): an unexpected exception in a callback is an ERROR
on /diagnostics naming the topic and the exception; the message is dropped, the node and
the executor that serves the other nodes go on."""

import threading

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import rclpy
from rclpy.executors import SingleThreadedExecutor
from std_msgs.msg import String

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



def test_an_exception_in_a_callback_is_an_error_and_the_node_goes_on(ros_context):
    fragile = Fragile(context=ros_context)
    probe = rclpy.create_node('guard_probe', context=ros_context)
    statuses, echoed = [], []
    probe.create_subscription(DiagnosticArray, '/diagnostics',
                              lambda m: statuses.extend(m.status), 100)
    pub = probe.create_publisher(String, '/in', 10)
    # Another subscription on the same executor: it is still served after the error.
    probe.create_subscription(String, '/in', lambda m: echoed.append(m.data), 10)
    executor = SingleThreadedExecutor(context=ros_context)
    for node in (fragile, probe):
        executor.add_node(node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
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
    finally:
        executor.shutdown()
        fragile.destroy_node()
        probe.destroy_node()
