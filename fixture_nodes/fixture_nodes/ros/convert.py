"""What every node of the suite shares: QoS profiles, parameters, diagnostics, and the
translation between fixture_msgs and the model's plain data. Nothing physical here."""

from __future__ import annotations

import array
import math
import struct
from typing import Any

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Quaternion, Vector3
import numpy as np
from rclpy.serialization import deserialize_message, serialize_message

from fixture_msgs.msg import MassProperties
from fixture_msgs.msg import Tool as ToolMsg
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.model.machining.toolpath import ToolPath
from fixture_nodes.model.stream import inputs
from fixture_nodes.model.stream.inputs import FIXTURE_FRAME


def float_array(values) -> array.array:
    """A float64[] message field from a 1-D array: array('d') is taken by the generated
    setter without its per-element checks (~10x faster than a list for 100 samples)."""
    out = array.array('d')
    out.frombytes(np.ascontiguousarray(values, dtype=np.float64).tobytes())
    return out


def float_arrays(block) -> list[array.array]:
    """The k columns of an (N, k) array as k float64[] message fields (one copy of the
    block, then one slice per column)."""
    block = np.asarray(block, dtype=np.float64)
    n = block.shape[0]
    out = array.array('d')
    out.frombytes(block.T.tobytes())
    return [out[j * n:(j + 1) * n] for j in range(block.shape[1])]


# builtin_interfaces/Time as CDR lays it out: int32 sec, uint32 nanosec.
_TIME = np.dtype([('sec', '<i4'), ('nanosec', '<u4')])
_F8 = np.dtype('<f8')
_TIME_PACK = struct.Struct('<iI').pack_into
_F8_PACK = struct.Struct('<d').pack_into
_PACK_TIME, _PACK_F8, _VIEW, _TIME_VIEW = range(4)
_KINDS = {'float64': _F8, 'uint8': np.dtype('u1'), 'uint32': np.dtype('<u4'),
          'bool': np.dtype('u1'), 'time': _TIME}


def _mark(kind: str, byte: int):
    """A value whose bytes all differ from the zero value's (how a field is found)."""
    if kind == 'float64':
        return float(np.frombuffer(bytes([byte] * 7) + b'\x3f', '<f8')[0])
    if kind == 'time':
        return byte * 0x01010101 * 1_000_000_001    # sec and nanosec 0xbbbbbbbb
    if kind == 'uint32':
        return byte * 0x01010101
    return True if kind == 'bool' else byte


class MessageTemplate:
    """A message whose layout never changes (the same strings and sequence lengths), kept
    as its serialised CDR bytes, whose numeric fields are written straight into those
    bytes: :meth:`fill` returns what ``Publisher.publish`` takes as a serialised message.

    rclpy's serialize_message converts a message field by field through Python (a nested
    builtin_interfaces/Time costs ~1 us, a ContactMargins with its 16 Times ~17 us, more
    than the node's own work on the window); neither rclpy nor rosbags (slower still) fill a
    kept buffer, so this does, for the few per-batch messages. Where each field lies is not
    computed from CDR rules but found: the message is serialised by rclpy once with the
    fields zero and once per field with that field set, and the bytes that change are the
    field's. A filled template is checked against rclpy's own serialisation at
    construction, so a layout it cannot find is a ValueError, never a wrong message.

    ``msg`` has the constant parts (frame_id, names) and the sequences at their lengths;
    ``fields`` names the fields written per message (dotted paths, e.g. 'header.stamp')
    with their kind: 'float64' (a float64 or float64[]), 'uint8' (uint8[]), 'uint32' (a
    uint32), 'bool', 'time' (a builtin_interfaces/Time or Time[], given as integer
    nanoseconds); an element of a sequence of messages by its index ('transforms.0.x').
    """

    def __init__(self, msg, fields: dict[str, str]):
        self.type = type(msg)
        self._fields = dict(fields)
        for path, kind in self._fields.items():
            if kind not in _KINDS:
                raise ValueError(f'{path}: unknown kind {kind!r} (known: {", ".join(_KINDS)})')
            self._set(msg, path, kind, 0)
        base = serialize_message(msg)
        counts = {path: self._count(msg, path, kind) for path, kind in self._fields.items()}
        offsets = self._find(msg, counts)
        self._slots: dict[str, tuple[int, int, np.dtype]] = {
            path.replace('.', '__'): (offsets[path], counts[path], _KINDS[kind])
            for path, kind in self._fields.items()}
        self._buffer = bytearray(base)
        # How each field is written: scalars packed at their offset, arrays through numpy
        # views of the buffer (which therefore never changes size).
        self._writers: dict[str, tuple[int, Any]] = {}
        for key, (start, count, dtype) in self._slots.items():
            kind = self._fields[key.replace('__', '.')]
            if count == 1 and kind == 'time' and not isinstance(
                    _get(msg, key.replace('__', '.')), list):
                self._writers[key] = (_PACK_TIME, start)
            elif count == 1 and kind == 'float64' and self._scalar(msg, key):
                self._writers[key] = (_PACK_F8, start)
            else:
                view = np.ndarray((count,), dtype, buffer=self._buffer, offset=start)
                self._writers[key] = (_TIME_VIEW if kind == 'time' else _VIEW, view)
        self._check(msg)
        self._buffer[:] = base

    def fill(self, **values) -> bytes:
        """The serialised message with ``values`` (by field path, dots as '__') written
        in: float64 and uint8 arrays (or a scalar for all elements), float64, bool, time
        as int [ns] (an int, or an array for a Time[]); a field not given keeps its last
        value. A wrong number of values is a ValueError."""
        buf = self._buffer
        for key, value in values.items():
            code, slot = self._writers[key]
            if code == _PACK_TIME:
                _TIME_PACK(buf, slot, *divmod(value, 1_000_000_000))
            elif code == _PACK_F8:
                _F8_PACK(buf, slot, value)
            elif code == _VIEW:
                slot[:] = value
            else:
                slot['sec'], slot['nanosec'] = np.divmod(value, 1_000_000_000)
        return bytes(buf)

    def _check(self, msg) -> None:
        """Fill every field with distinct values and compare with rclpy's serialisation
        of the same message."""
        rng = np.random.default_rng(1)
        values = {}
        for path, kind in self._fields.items():
            count = self._slots[path.replace('.', '__')][1]
            value = (rng.normal(size=count) if kind == 'float64' else
                     rng.integers(0, 3, size=count) if kind == 'uint8' else
                     rng.integers(0, 2 ** 32, size=count) if kind == 'uint32' else
                     rng.integers(0, 2, size=count).astype(bool) if kind == 'bool' else
                     rng.integers(0, 2 ** 31 * 10 ** 9, size=count))
            values[path.replace('.', '__')] = value if count > 1 else value[0].item()
            self._set(msg, path, kind, value)
        if deserialize_message(self.fill(**values), self.type) != msg:
            raise ValueError(f'{self.type.__name__}: the filled template differs from '
                             "rclpy's serialisation")
        for path, kind in self._fields.items():
            self._set(msg, path, kind, 0)

    def _find(self, msg, counts: dict[str, int]) -> dict[str, int]:
        """The offset of each field's bytes in the CDR: where they are 0 with the fields 0
        and a mark of the field's own with them set to two sets of marks, in three rounds
        (rclpy leaves the alignment padding uninitialised: it changes between calls)."""
        marks = {path: (0, _mark(kind, 0x11 + i % 0x30), _mark(kind, 0x51 + i % 0x30))
                 for i, (path, kind) in enumerate(self._fields.items())}
        rounds = []
        for _ in range(3):
            for k in range(3):
                for path, kind in self._fields.items():
                    self._set(msg, path, kind, marks[path][k])
                rounds.append(serialize_message(msg))
        offsets = {}
        for path, kind in self._fields.items():
            self._set(msg, path, kind, 0)
            patterns = []
            for value in marks[path]:
                block = np.empty(counts[path], _KINDS[kind])
                block[...] = divmod(value, 1_000_000_000) if kind == 'time' else value
                patterns.append(block.tobytes())
            size, found = len(patterns[0]), []
            at = rounds[1].find(patterns[1])
            while at >= 0 and size:
                if all(raw[at:at + size] == patterns[k % 3] for k, raw in enumerate(rounds)):
                    found.append(at)
                at = rounds[1].find(patterns[1], at + 1)
            if len(found) != 1:
                raise ValueError(f'{self.type.__name__}.{path}: {len(found)} places in its CDR '
                                 f'hold its {size} bytes (need one)')
            offsets[path] = found[0]
        return offsets

    @staticmethod
    def _scalar(msg, key: str) -> bool:
        return isinstance(_get(msg, key.replace('__', '.')), (bool, float))

    @staticmethod
    def _count(msg, path: str, kind: str) -> int:
        value = _get(msg, path)
        if kind == 'time':
            return len(value) if isinstance(value, list) else 1
        return 1 if isinstance(value, (bool, float, int)) else len(value)

    @classmethod
    def _set(cls, msg, path: str, kind: str, value) -> None:
        """The field at ``path`` to ``value`` (scalar: every element)."""
        parent, _, name = path.rpartition('.')
        owner = _get(msg, parent) if parent else msg
        current = getattr(owner, name)
        n = cls._count(msg, path, kind)
        v = np.broadcast_to(np.asarray(value), (n,))
        if kind == 'time':
            stamps = current if isinstance(current, list) else [current]
            for stamp, t in zip(stamps, v.tolist(), strict=True):
                stamp.sec, stamp.nanosec = divmod(int(t), 1_000_000_000)
        elif kind == 'bool':
            setattr(owner, name, bool(v[0]))
        elif kind == 'uint32':
            setattr(owner, name, int(v[0]))
        elif kind == 'uint8':
            setattr(owner, name, bytes(v.astype(np.uint8)))
        elif isinstance(current, float):
            setattr(owner, name, float(v[0]))
        else:
            setattr(owner, name, float_array(v))


def _get(msg, path: str):
    for name in path.split('.'):
        msg = msg[int(name)] if name.isdigit() else getattr(msg, name)
    return msg


def set_stamp(stamp: Time, t: int) -> None:
    """Write integer nanoseconds of data time into an existing builtin_interfaces/Time (a
    message kept to be filled and published again)."""
    stamp.sec, stamp.nanosec = divmod(int(t), 1_000_000_000)


def ns_to_stamp(t: int) -> Time:
    """Integer nanoseconds of data time as a builtin_interfaces/Time."""
    sec, nanosec = divmod(int(t), 1_000_000_000)
    return Time(sec=sec, nanosec=nanosec)


def stamp_to_seconds(stamp: Time) -> float:
    return stamp.sec + stamp.nanosec * 1e-9


def seconds_parts(seconds: float) -> tuple[int, int]:
    """(sec, nanosec) of a builtin_interfaces/Time for ``seconds`` [s], for a message
    whose stamp is written in place."""
    sec = math.floor(seconds)
    nanosec = int(round((seconds - sec) * 1e9))
    if nanosec == 1_000_000_000:        # within 0.5 ns below a whole second
        return int(sec) + 1, 0
    return int(sec), nanosec


def seconds_to_stamp(seconds: float) -> Time:
    sec, nanosec = seconds_parts(seconds)
    return Time(sec=sec, nanosec=nanosec)


def toolpath_from_msg(msg: ToolPathMsg) -> ToolPath:
    """The model's ToolPath from the message (validated; ValueError names the problem):
    the stream inputs' reader, which the offline replay uses too."""
    return inputs.tool_path(msg)


def toolpath_to_msg(path: ToolPath) -> ToolPathMsg:
    t = path.tool
    msg = ToolPathMsg(operation_id=path.operation_id,
                      tool=ToolMsg(id=t.id, diameter=t.diameter, flute_length=t.flute_length,
                                   corner_radius=t.corner_radius, flutes=t.flutes,
                                   helix_angle=t.helix_angle),
                      spindle_speed=path.spindle_speed, feed_rate=path.feed_rate,
                      x=path.x.tolist(), y=path.y.tolist(), z=path.z.tolist(),
                      time_from_start=path.time_from_start.tolist(),
                      pass_index=[int(p) for p in path.pass_index],
                      cutting=[bool(c) for c in path.cutting])
    msg.header.frame_id = FIXTURE_FRAME
    return msg


def mass_properties_msg(schedule, row: int, stamp: Time,
                        engagement=(math.nan, math.nan, math.nan)) -> MassProperties:
    """MassProperties of one geometry schedule row, with the ``engagement`` offset [m]
    (feed frame) of the increment being cut."""
    msg = MassProperties()
    msg.header.stamp = stamp
    msg.header.frame_id = FIXTURE_FRAME
    msg.mass = float(schedule.mass[row])
    c = schedule.center_of_mass[row]
    msg.center_of_mass = Point(x=float(c[0]), y=float(c[1]), z=float(c[2]))
    msg.inertia = schedule.inertia[row].ravel().tolist()
    q = schedule.principal_axes[row]
    msg.principal_axes = Quaternion(x=float(q[0]), y=float(q[1]), z=float(q[2]),
                                    w=float(q[3]))
    msg.mass_rate = float(schedule.mass_rate[row])
    msg.inertia_rate = schedule.inertia_rate[row].ravel().tolist()
    msg.volume = float(schedule.volume[row])
    msg.removed_fraction = float(schedule.removed_fraction[row])
    msg.pass_index = int(schedule.pass_index[row])
    m = schedule.machining_point[row]
    msg.machining_point = Point(x=float(m[0]), y=float(m[1]), z=float(m[2]))
    msg.time_from_start = float(schedule.time[row])
    msg.increment = int(row)
    msg.engagement_offset = Vector3(x=float(engagement[0]), y=float(engagement[1]),
                                    z=float(engagement[2]))
    return msg


def fixture_state_msg(model, stamp: Time):
    """FixtureState of a :class:`fixture_nodes.model.mechanics.system.FixtureModel`."""
    from fixture_msgs.msg import FixtureState
    st = model.static
    msg = FixtureState()
    msg.header.stamp = stamp
    msg.header.frame_id = FIXTURE_FRAME
    msg.contact_name = list(model.names)
    msg.contact_role = [e.role for e in model.config.elements]
    msg.normal_force = st.normal_force.tolist()
    msg.tangential_force_x = st.tangential_force[:, 0].tolist()
    msg.tangential_force_y = st.tangential_force[:, 1].tolist()
    d, k = st.contact_deformation, model.local_stiffness
    msg.deformation_x, msg.deformation_y, msg.deformation_z = (d[:, j].tolist() for j in range(3))
    msg.stiffness_x, msg.stiffness_y, msg.stiffness_z = (k[:, j].tolist() for j in range(3))
    msg.stiffness_matrix = model.stiffness_matrix.ravel().tolist()
    msg.mass_matrix = model.mass_matrix.ravel().tolist()
    msg.mass_rate_matrix = model.mass_rate_matrix.ravel().tolist()
    msg.natural_frequencies = model.natural_frequencies.tolist()
    msg.equilibrium_residual = float(st.residual)
    msg.clamp_force = model.clamp_forces.tolist()
    c = model.mass_state.center_of_mass
    msg.center_of_mass = Point(x=float(c[0]), y=float(c[1]), z=float(c[2]))
    msg.mass = float(model.mass_state.mass)
    msg.friction = float(model.friction)
    msg.mean_pressure_ratio = model.mean_pressure_ratio.tolist()
    msg.peak_pressure_ratio = model.peak_pressure_ratio.tolist()
    msg.damping_ratio = float(model.damping_ratio)
    return msg


def static_from_fixture_state(msg):
    """(StaticSolution, local stiffness (n, 3), CG (3,), mu) from a FixtureState message:
    what the stability criteria need, without re-solving the static model."""
    from fixture_nodes.model.mechanics.statics import StaticSolution
    n = len(msg.contact_name)
    fields = ('normal_force', 'tangential_force_x', 'tangential_force_y', 'deformation_x',
              'deformation_y', 'deformation_z', 'stiffness_x', 'stiffness_y', 'stiffness_z')
    for name in fields:
        if len(getattr(msg, name)) != n:
            raise ValueError(f'FixtureState.{name} has {len(getattr(msg, name))} entries for '
                             f'{n} contacts')
    p = np.asarray(msg.normal_force, dtype=float)
    q = np.column_stack((msg.tangential_force_x, msg.tangential_force_y)).astype(float)
    d = np.column_stack((msg.deformation_x, msg.deformation_y, msg.deformation_z)).astype(float)
    k = np.column_stack((msg.stiffness_x, msg.stiffness_y, msg.stiffness_z)).astype(float)
    nan = np.full(n, np.nan)
    static = StaticSolution(
        normal_force=p, tangential_force=q, contact_deformation=d,
        element_deformation=np.full((n, 3), np.nan), residual=float(msg.equilibrium_residual),
        relative_residual=np.nan, applied_load=np.nan, complementary_energy=np.nan,
        iterations=0, friction_utilisation=nan, yield_utilisation=nan)
    c = msg.center_of_mass
    return static, k, np.array([c.x, c.y, c.z]), float(msg.friction)
