"""A message read straight from the CDR bytes a raw subscription takes.

rclpy builds every message it takes as a Python object, field by field through the
generated setters: an empty callback costs the EventsExecutor's thread 92-123 us per
WrenchBatch of 120 samples taken as a message, 37-41 us taken as bytes (1 kHz from another
thread; the floor of bench/bench_replay.py with and without ``raw``). The stream nodes take
their 100 Hz inputs as bytes and read them here: :func:`reader` gives, per message type, a
function from the bytes to a light view with the message's field names, whose numeric
sequences and arrays are read-only numpy arrays over the bytes (no copy). The readers in
:mod:`fixture_nodes.model.stream.inputs` take views, rclpy messages and rosbags messages
alike.

Neither library fits: rosbags' ``deserialize_cdr`` rejects the trailing alignment bytes
that rclpy and Fast DDS leave after a message ("CDR message size mismatch"), and rclpy's
``deserialize_message`` is the per-field construction above.

The layout is plain CDR (XCDR1, what ROS 2 Jazzy's RMWs write): a 4-byte encapsulation
header, then each field aligned to its size relative to the end of that header, a string as
uint32 length (with its NUL) and bytes, a sequence as uint32 count and elements (no
alignment when the count is 0). Either byte order. A message that does not fit its bytes
(a count or length past the end, a string without its NUL, another encapsulation) raises
:class:`CdrError` naming the field; bytes after the last field are ignored, as Fast DDS
does.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import functools
import importlib
import struct

import numpy as np

# rosidl's field type names: (struct format, size = alignment [bytes]).
_PRIMITIVES = {
    'boolean': ('?', 1), 'octet': ('B', 1), 'uint8': ('B', 1),
    'int8': ('b', 1), 'uint16': ('H', 2), 'int16': ('h', 2), 'uint32': ('I', 4),
    'int32': ('i', 4), 'uint64': ('Q', 8), 'int64': ('q', 8), 'float': ('f', 4),
    'double': ('d', 8),
}
_NUMPY = {'?': '?', 'B': 'u1', 'b': 'i1', 'H': 'u2', 'h': 'i2', 'I': 'u4', 'i': 'i4',
          'Q': 'u8', 'q': 'i8', 'f': 'f4', 'd': 'f8'}
_PRIMITIVE, _STRING, _NESTED, _PRIMITIVE_SEQ, _STRING_SEQ, _NESTED_SEQ = range(6)
_ENCAPSULATIONS = {b'\x00\x01': '<', b'\x00\x00': '>'}     # CDR_LE, CDR_BE


class CdrError(ValueError):
    """CDR bytes that are not a message of the type; ``field`` names where it failed."""

    def __init__(self, field: str, reason: str):
        super().__init__(f'{field}: {reason}')
        self.field = field
        self.reason = reason


class View:
    """A message read from CDR bytes: the fields as attributes, ``copy.copy`` and ``==``
    as for messages. Each message type has its own subclass (named after it)."""

    __slots__ = ()

    def __repr__(self) -> str:
        fields = ', '.join(f'{n}={getattr(self, n)!r}' for n in self.__slots__)
        return f'{type(self).__name__}({fields})'

    def __eq__(self, other) -> bool:
        if type(other) is not type(self):
            return NotImplemented
        return all(_equal(getattr(self, n), getattr(other, n)) for n in self.__slots__)

    __hash__ = None


def _equal(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return bool(np.array_equal(a, b))
    return a == b


class StructSequence(Sequence):
    """A sequence of fixed-layout messages (e.g. builtin_interfaces/Time[]): one numpy
    record array over the bytes; an element is read into a view when asked for."""

    __slots__ = ('records', '_element')

    def __init__(self, records: np.ndarray, element: Callable):
        self.records, self._element = records, element

    def __len__(self) -> int:
        return len(self.records)

    def __getitem__(self, i):
        if isinstance(i, slice):
            return [self._element(r) for r in self.records[i]]
        return self._element(self.records[i])

    def __iter__(self):
        return (self._element(r) for r in self.records)

    def __eq__(self, other) -> bool:
        if not isinstance(other, (Sequence, np.ndarray)):
            return NotImplemented
        return list(self) == list(other)

    __hash__ = None

    def __repr__(self) -> str:
        return repr(list(self))


def _message_class(name: str):
    """'std_msgs/Header' or 'std_msgs/msg/Header' as its rclpy class; a ValueError for a
    name that is neither (a primitive this module does not read, e.g. char)."""
    if '/' not in name:
        raise ValueError(f'field type {name!r}')
    package, *_, base = name.split('/')
    return getattr(importlib.import_module(f'{package}.msg'), base)


def _kind(type_name: str):
    """(kind, argument, fixed count) of one rosidl field type: the count of a fixed-size
    array (``double[9]``), None for a sequence (its count is in the bytes) and a scalar.
    Bounded strings and sequences are read as unbounded ones: the bound is the writer's
    promise, the bytes say how many there are. A ValueError for a kind not read here."""
    fixed = None
    if type_name.startswith('sequence<'):
        inner = type_name[len('sequence<'):-1].split(',')[0].strip()
    elif type_name.endswith(']'):
        inner, _, count = type_name[:-1].partition('[')
        fixed = int(count)
    else:
        if type_name in _PRIMITIVES:
            return _PRIMITIVE, _PRIMITIVES[type_name], None
        if type_name.startswith('wstring'):
            raise ValueError('wstring')
        if type_name.startswith('string'):
            return _STRING, None, None
        return _NESTED, _Layout.of(_message_class(type_name)), None
    if inner in _PRIMITIVES:
        return _PRIMITIVE_SEQ, _PRIMITIVES[inner], fixed
    if inner.startswith('wstring'):
        raise ValueError(f'a sequence of {inner}')
    if inner.startswith('string'):
        return _STRING_SEQ, None, fixed
    return _NESTED_SEQ, _Layout.of(_message_class(inner)), fixed


class _Layout:
    """The fields of one message type in CDR order, and its view class."""

    _known: dict[type, _Layout] = {}

    @classmethod
    def of(cls, msg_type) -> _Layout:
        layout = cls._known.get(msg_type)
        if layout is None:
            layout = cls._known[msg_type] = cls(msg_type)
        return layout

    def __init__(self, msg_type):
        fields = msg_type.get_fields_and_field_types()
        self.name = msg_type.__name__
        self._readers: dict[str, Callable] = {}
        # (name, kind, argument, fixed count) in CDR order
        self.fields = [(name, *_kind(type_name)) for name, type_name in fields.items()]
        self.view = type(self.name, (View,), {'__slots__': tuple(fields),
                                              '__module__': __name__})
        # A message of primitives only, each at its natural alignment with no padding
        # and a size that the next one needs none after (Time: int32, uint32): a
        # sequence of it is one record array, when it starts at the largest alignment.
        self.record = None
        offset, names, formats, largest = 0, [], [], 1
        for name, kind, arg, _ in self.fields:
            if kind != _PRIMITIVE or offset % arg[1]:
                break
            names.append(name)
            formats.append(arg[0])
            offset += arg[1]
            largest = max(largest, arg[1])
        else:
            if offset and offset % largest == 0:
                self.record = (tuple(names), tuple(formats), offset, self.fields[0][2][1],
                               largest)

    def reader(self, order: str):
        """The compiled reader of this layout in byte ``order`` (made once)."""
        read = self._readers.get(order)
        if read is None:
            read = self._readers[order] = _compile(self, order)
        return read

    def element(self, record) -> View:
        """The view of one record of a :class:`StructSequence`."""
        out = self.view.__new__(self.view)
        for name in self.record[0]:
            setattr(out, name, record[name].item())
        return out


def _align(pos: int, size: int) -> int:
    """``pos`` (an index into the bytes, the CDR body starting at 4) aligned to ``size``."""
    return pos + (-(pos - 4) % size)


def _short(data, pos: int, size: int, path: str, name: str):
    """The CdrError of a field that needs more bytes than are left."""
    return CdrError(f'{path}.{name}', f'needs {size} bytes at offset {pos - 4}, the message '
                                      f'has {len(data) - 4}')


def _compile(layout: _Layout, order: str):
    """The reader of one ``layout`` in byte ``order`` ('<' or '>'): ``read(data, pos,
    path) -> (view, position after it)``. Generated code, one straight line per field
    (a loop over the fields costs twice as much per message)."""
    env = {'View': layout.view, 'np': np, '_short': _short, '_string': _string,
           '_strings': _strings, '_sequence': _sequence, 'CdrError': CdrError}
    lines = ['def read(data, pos, path):', '    end = len(data)',
             '    view = View.__new__(View)']

    def need(size: str, name: str) -> None:
        lines.append(f'    if pos + {size} > end:')
        lines.append(f'        raise _short(data, pos, {size}, path, {name!r})')

    def align(size: int) -> None:
        if size > 1:
            lines.append(f'    pos += -(pos - 4) % {size}')

    for i, (name, kind, arg, fixed) in enumerate(layout.fields):
        if kind == _PRIMITIVE:
            fmt, size = arg
            env[f'unpack{i}'] = struct.Struct(order + fmt).unpack_from
            align(size)
            need(str(size), name)
            lines += [f'    view.{name} = unpack{i}(data, pos)[0]', f'    pos += {size}']
            continue
        if kind == _NESTED:
            env[f'nested{i}'] = arg.reader(order)
            lines.append(f'    view.{name}, pos = nested{i}(data, pos, path + {"." + name!r})')
            continue
        if fixed is not None:
            lines.append(f'    n = {fixed}')
        else:
            env['count'] = struct.Struct(order + 'I').unpack_from
            align(4)
            need('4', name)
            lines += ['    n = count(data, pos)[0]', '    pos += 4']
        if kind == _STRING:
            lines.append(f'    view.{name}, pos = _string(data, pos, n, path, {name!r})')
        elif kind == _PRIMITIVE_SEQ:
            fmt, size = arg
            env[f'dtype{i}'] = np.dtype(order + _NUMPY[fmt])
            lines.append('    if n:')
            if size > 1:
                lines.append(f'        pos += -(pos - 4) % {size}')
            lines += [f'        if pos + n * {size} > end:',
                      f'            raise _short(data, pos, n * {size}, path, {name!r})',
                      f'    view.{name} = np.frombuffer(data, dtype{i}, n, pos)',
                      f'    pos += n * {size}']
        elif kind == _STRING_SEQ:
            lines.append(f'    view.{name}, pos = _strings(data, pos, n, {order!r}, path, '
                         f'{name!r})')
        else:
            env[f'layout{i}'] = arg
            lines.append(f'    view.{name}, pos = _sequence(layout{i}, data, pos, n, '
                         f'{order!r}, path + {"." + name!r})')
    lines.append('    return view, pos')
    exec(compile('\n'.join(lines), f'<cdr reader of {layout.name}>', 'exec'), env)  # noqa: S102
    return env['read']


def _string(data, pos: int, length: int, path: str, name: str) -> tuple[str, int]:
    field = f'{path}.{name}'
    if length == 0:         # some writers give an empty string no NUL
        return '', pos
    if pos + length > len(data):
        raise _short(data, pos, length, path, name)
    if data[pos + length - 1] != 0:
        raise CdrError(field, 'string without its terminating NUL')
    try:
        return bytes(data[pos:pos + length - 1]).decode('utf-8'), pos + length
    except UnicodeDecodeError as exc:
        raise CdrError(field, f'not UTF-8 ({exc.reason} at byte {exc.start})') from None


def _strings(data, pos: int, count: int, order: str, path: str,
             name: str) -> tuple[list[str], int]:
    unpack, out = struct.Struct(order + 'I').unpack_from, []
    for i in range(count):
        pos += -(pos - 4) % 4
        if pos + 4 > len(data):
            raise _short(data, pos, 4, path, f'{name}[{i}]')
        text, pos = _string(data, pos + 4, unpack(data, pos)[0], path, f'{name}[{i}]')
        out.append(text)
    return out, pos


def _elements(layout: _Layout, data, pos: int, count: int, order: str, field: str):
    read, value = layout.reader(order), []
    for i in range(count):
        element, pos = read(data, pos, f'{field}[{i}]')
        value.append(element)
    return value, pos


def _sequence(layout: _Layout, data, pos: int, count: int, order: str, field: str):
    if layout.record is None or not count:
        return _elements(layout, data, pos, count, order, field)
    names, formats, size, first, largest = layout.record
    start = _align(pos, first)
    if (start - 4) % largest:
        return _elements(layout, data, pos, count, order, field)
    pos = start
    if pos + count * size > len(data):
        raise CdrError(field, f'needs {count * size} bytes at offset {pos - 4}, the '
                              f'message has {len(data) - 4}')
    records = np.frombuffer(data, _record_dtype(names, formats, order), count, pos)
    return StructSequence(records, layout.element), pos + count * size


@functools.cache
def _record_dtype(names: tuple[str, ...], formats: tuple[str, ...], order: str) -> np.dtype:
    return np.dtype({'names': list(names), 'formats': [order + _NUMPY[f] for f in formats]})


@functools.cache
def reader(msg_type) -> Callable[[bytes], View]:
    """The function from CDR bytes (with their encapsulation header) to a view of one
    ``msg_type`` (an rclpy message class); a ValueError here for a type with fields it
    cannot read (wstring), a :class:`CdrError` from it for bytes that
    are not such a message."""
    layout = _Layout.of(msg_type)
    name = layout.name

    def read(data) -> View:
        order = _ENCAPSULATIONS.get(bytes(data[:2]))
        if order is None:
            raise CdrError(name, f'encapsulation {bytes(data[:4]).hex() or "missing"} '
                                 f'(plain CDR, 0001 or 0000, is read)')
        return layout.reader(order)(data, 4, name)[0]
    read.__name__ = f'read_{name}'
    return read
