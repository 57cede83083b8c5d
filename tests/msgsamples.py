"""Populated sample messages of every contract type, and a library-neutral view of them."""

import array
from collections.abc import Sequence
import dataclasses
import importlib

import numpy as np
from rosidl_parser import definition as idl

# Every message type of the interface contract (shared/spec/interfaces.md).
CONTRACT_TYPES = [
    'fixture_msgs/msg/WrenchBatch', 'fixture_msgs/msg/AccelBatch', 'fixture_msgs/msg/Tool',
    'fixture_msgs/msg/ToolPath', 'fixture_msgs/msg/ClampState',
    'fixture_msgs/msg/MassProperties', 'fixture_msgs/msg/WorkpieceMotionBatch',
    'fixture_msgs/msg/ContactMargins', 'fixture_msgs/msg/ClampSetpoints',
    'fixture_msgs/msg/FixtureState', 'geometry_msgs/msg/WrenchStamped',
    'geometry_msgs/msg/PointStamped', 'visualization_msgs/msg/Marker',
    'diagnostic_msgs/msg/DiagnosticArray', 'rosgraph_msgs/msg/Clock',
]
SERVICE_TYPES = ['fixture_msgs/srv/RecommendClamps']


def message_class(name: str):
    package, kind, cls = name.split('/')
    return getattr(importlib.import_module(f'{package}.{kind}'), cls)


class _Counter:
    def __init__(self, seed: int):
        self.n = seed

    def __call__(self) -> int:
        self.n += 1
        return self.n


def _value(slot, count: _Counter):
    if isinstance(slot, idl.BasicType):
        t = slot.typename
        if t == 'boolean':
            count()
            return True                     # never the default (two bools in a row were)
        if t in ('float', 'double'):
            return count() * 0.25 + 0.125   # dyadic: exact in float32 too, compared exactly
        if t == 'octet':
            return bytes([count() % 200])   # rclpy: a 'byte' field is bytes of length 1
        if t in ('uint8', 'char'):
            return count() % 200
        if t.startswith('int') or t.startswith('uint'):
            return count() % 1000
        raise TypeError(t)
    if isinstance(slot, (idl.UnboundedString, idl.BoundedString)):
        return f's{count()}-µ'
    if isinstance(slot, idl.NamespacedType):
        return fill(message_class('/'.join(slot.namespaces + [slot.name])), count)
    if isinstance(slot, idl.Array):
        return [_value(slot.value_type, count) for _ in range(slot.size)]
    if isinstance(slot, idl.AbstractSequence):
        n = 3 if not isinstance(slot.value_type, idl.NamespacedType) else 2
        return [_value(slot.value_type, count) for _ in range(n)]
    raise TypeError(slot)


def fill(cls, count: _Counter | None = None):
    """An instance of the rclpy message class with every field set to a distinct value."""
    count = count or _Counter(0)
    msg = cls()
    for name, slot in zip(msg.get_fields_and_field_types(), cls.SLOT_TYPES, strict=True):
        value = _value(slot, count)
        if name == 'sec':
            value = 1_700_000_000 + count()
        if name == 'nanosec':
            value = 123_456_789
        setattr(msg, name, value)
    return msg


def sample(name: str, seed: int = 0):
    return fill(message_class(name), _Counter(seed))


def plain(value):
    """Nested dicts / lists of Python scalars, whichever library produced ``value``."""
    if isinstance(value, (bool, int, float, str)):
        return value
    if isinstance(value, (bytes, bytearray)):
        # rclpy gives a single 'byte' field as bytes of length 1; samples' sequences are longer
        return value[0] if len(value) == 1 else list(value)
    if isinstance(value, (np.ndarray, array.array, Sequence)):     # str is above
        return [plain(v) for v in (value.tolist() if isinstance(value, np.ndarray) else value)]
    if isinstance(value, np.generic):
        return value.item()
    if hasattr(value, 'get_fields_and_field_types'):           # rclpy
        return {k: plain(getattr(value, k)) for k in value.get_fields_and_field_types()}
    if dataclasses.is_dataclass(value):                          # rosbags
        return {f.name: plain(getattr(value, f.name)) for f in dataclasses.fields(value)
                if f.name != '__msgtype__' and not f.name.isupper()}   # constants
    if hasattr(value, '__slots__'):                   # mcap_ros2 dynamic, ros.cdr views
        return {k: plain(getattr(value, k)) for k in value.__slots__}
    raise TypeError(type(value))
