"""Node status on /diagnostics."""

from __future__ import annotations

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.node import Node

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR


class Diagnostics:
    """Publishes one DiagnosticStatus per node on /diagnostics (on change and at 1 Hz),
    stamped with the data time of the latest input the node took (``node.data_time``
    [ns], 0 before the first): the status is that of the data up to then, and a replay's
    diagnostics line up with its data."""

    def __init__(self, node: Node, name: str, hardware_id: str = 'fixture-cell'):
        self.node = node
        self.name = f'{node.get_name()}: {name}'
        self.hardware_id = hardware_id
        self.pub = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.level, self.message, self.values = OK, 'starting', {}
        node.create_timer(1.0, self.publish)

    def set(self, level: int, message: str, log: bool = True, **values) -> None:
        changed = (level, message) != (self.level, self.message)
        self.level, self.message = level, message
        self.values.update({k: str(v) for k, v in values.items()})
        if changed:
            if log:     # one call site per severity: rclpy refuses to mix them
                logger = self.node.get_logger()
                if level == OK:
                    logger.info(message)
                elif level == WARN:
                    logger.warning(message)
                else:
                    logger.error(message)
            self.publish()

    def publish(self) -> None:
        status = DiagnosticStatus(level=self.level, name=self.name, message=self.message,
                                  hardware_id=self.hardware_id,
                                  values=[KeyValue(key=k, value=v)
                                          for k, v in sorted(self.values.items())])
        msg = DiagnosticArray(status=[status])
        t = int(getattr(self.node, 'data_time', 0))
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t, 1_000_000_000)
        self.pub.publish(msg)
