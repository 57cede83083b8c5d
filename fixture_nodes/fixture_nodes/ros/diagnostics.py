"""Node status on /diagnostics."""

from __future__ import annotations

from collections.abc import Callable

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.logging import LoggingSeverity
from rclpy.node import Node

OK, WARN, ERROR = DiagnosticStatus.OK, DiagnosticStatus.WARN, DiagnosticStatus.ERROR
SEVERITY = {OK: LoggingSeverity.INFO, WARN: LoggingSeverity.WARN, ERROR: LoggingSeverity.ERROR}

try:        # rclpy's logger itself, without the caller lookup of RcutilsLogger.log
    from rclpy.impl.implementation_singleton import rclpy_implementation as _rclpy
    _rcutils_log = _rclpy.rclpy_logging_rcutils_log
except (ImportError, AttributeError):       # pragma: no cover - another rclpy
    _rcutils_log = None


class Diagnostics:
    """Publishes one DiagnosticStatus per node on /diagnostics (on change and at 1 Hz),
    stamped with the data time of the latest input the node took (``node.data_time``
    [ns], 0 before the first): the status is that of the data up to then, and a replay's
    diagnostics line up with its data.

    ``refresh`` (None or a function returning key-values) is called before every
    publication: values that change with every input are formatted only when they are
    published, not per input."""

    def __init__(self, node: Node, name: str, hardware_id: str = 'fixture-cell'):
        self.node = node
        self.name = f'{node.get_name()}: {name}'
        self.hardware_id = hardware_id
        self.pub = node.create_publisher(DiagnosticArray, '/diagnostics', 10)
        self.level, self.message, self.values = OK, 'starting', {}
        self.refresh: Callable[[], dict] | None = None
        node.create_timer(1.0, self.publish)

    def set(self, level: int, message: str, log: bool = True, **values) -> None:
        if values:
            self.values.update({k: str(v) for k, v in values.items()})
        if level == self.level and message == self.message:
            return
        self.level, self.message = level, message
        if log:
            self._log(level, message)
        self.publish()

    def _log(self, level: int, message: str) -> None:
        """The message on the node's logger (and /rosout) at the level's severity.

        RcutilsLogger.log looks up its caller's source file on every call (~0.2 ms, more
        than the rest of a batch); the status changes are logged through rclpy's own
        rcutils call instead, with this function as the call site."""
        logger = self.node.get_logger()
        severity = SEVERITY.get(level, LoggingSeverity.ERROR)
        if _rcutils_log is None:        # pragma: no cover - one call site per severity
            if level == OK:
                logger.info(message)
            elif level == WARN:
                logger.warning(message)
            else:
                logger.error(message)
            return
        if logger.is_enabled_for(severity):
            _rcutils_log(severity, logger.name, message, 'Diagnostics.set', __file__, 0)

    def publish(self) -> None:
        if self.refresh is not None:
            self.values.update({k: str(v) for k, v in self.refresh().items()})
        status = DiagnosticStatus(level=self.level, name=self.name, message=self.message,
                                  hardware_id=self.hardware_id,
                                  values=[KeyValue(key=k, value=v)
                                          for k, v in sorted(self.values.items())])
        msg = DiagnosticArray(status=[status])
        t = int(getattr(self.node, 'data_time', 0))
        msg.header.stamp.sec, msg.header.stamp.nanosec = divmod(t, 1_000_000_000)
        self.pub.publish(msg)
