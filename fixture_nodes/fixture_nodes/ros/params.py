"""Parameter declaration with descriptors and ranges, and on-set validation."""

from __future__ import annotations

from collections.abc import Callable
import math

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.node import Node
from rclpy.parameter import Parameter


def declare(node: Node, name: str, default, description: str, *, low=None, high=None,
            read_only: bool = False):
    """Declare a parameter with a descriptor (and a range for numbers); return its value."""
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if isinstance(default, bool):
        pass
    elif isinstance(default, float) and (low is not None or high is not None):
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=float(-math.inf if low is None else low),
            to_value=float(math.inf if high is None else high), step=0.0)]
    elif isinstance(default, int) and (low is not None or high is not None):
        descriptor.integer_range = [IntegerRange(
            from_value=int(-2 ** 31 if low is None else low),
            to_value=int(2 ** 31 - 1 if high is None else high), step=1)]
    return node.declare_parameter(name, default, descriptor).value


def on_set(node: Node, checks: dict[str, Callable[[object], str | None]]) -> None:
    """Install a validation callback: ``checks[name](value)`` returns a reason to refuse."""
    def callback(params: list[Parameter]) -> SetParametersResult:
        for p in params:
            check = checks.get(p.name)
            reason = check(p.value) if check else None
            if reason:
                return SetParametersResult(successful=False, reason=f'{p.name}: {reason}')
        return SetParametersResult(successful=True)
    node.add_on_set_parameters_callback(callback)
