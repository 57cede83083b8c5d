"""The contract's input messages as checked plain data, for the stream core.

Each reader takes a message-like object (an rclpy message, or the same message read from
a bag by rosbags: only the contract's field names are used), checks it completely and
returns plain arrays in SI units and the fixture frame, or raises :class:`InputError`
naming the field and the reason. Nothing here imports rclpy.
"""

from __future__ import annotations

import array
import dataclasses
import functools
import math

import numpy as np

from fixture_nodes.model.config import FixtureConfig, Tool
from fixture_nodes.model.machining.toolpath import ToolPath
from fixture_nodes.model.mechanics.system import MassState

FIXTURE_FRAME = 'fixture'
# Plausible sample periods of a stream [s] (10 Hz .. 1 MHz) unless the node is told more.
SAMPLE_PERIOD_RANGE = (1.0e-6, 0.1)


class InputError(ValueError):
    """A message that cannot be used; ``field`` names the offending field."""

    def __init__(self, field: str, reason: str):
        super().__init__(f'{field}: {reason}')
        self.field = field
        self.reason = reason


def stamp_ns(stamp) -> int:
    """A builtin_interfaces/Time as integer nanoseconds."""
    return int(stamp.sec) * 1_000_000_000 + int(stamp.nanosec)


def ns_to_seconds(t: int) -> float:
    return t * 1e-9


@dataclasses.dataclass(frozen=True)
class Samples:
    """Consecutive samples of a stream: ``stamp`` [ns] of the first, ``period`` [s], and
    ``values`` (N, k) in the fixture frame (wrench: force [N] then torque [N m] when the
    sensor gives it; accelerometer: [m/s^2] in its own frame)."""

    stamp: int
    period: float
    values: np.ndarray
    has_torque: bool = False

    def __len__(self) -> int:
        return len(self.values)

    @property
    def period_ns(self) -> float:
        return self.period * 1e9

    def sample_stamps(self) -> np.ndarray:
        """(N,) int64 [ns] of every sample."""
        return self.stamp + _sample_offsets(len(self.values), self.period_ns)

    @property
    def end(self) -> int:
        """[ns] of the last sample."""
        return self.stamp + int(round((len(self.values) - 1) * self.period_ns))

    @property
    def next(self) -> int:
        """[ns] where the sample after the last one would be."""
        return self.stamp + int(round(len(self.values) * self.period_ns))


@functools.lru_cache(maxsize=32)
def _sample_offsets(n: int, period_ns: float) -> np.ndarray:
    """(n,) int64 [ns] of samples k = 0 .. n - 1 after the first (read-only: shared by
    every batch of that size and period)."""
    offsets = np.round(np.arange(n) * period_ns).astype(np.int64)
    offsets.flags.writeable = False
    return offsets


def _array(msg, name: str, field: str) -> np.ndarray:
    try:
        return np.asarray(getattr(msg, name), dtype=float)
    except (TypeError, ValueError) as exc:
        raise InputError(f'{field}.{name}', f'not numbers ({exc})') from None


def _period(value, field: str, limits: tuple[float, float]) -> float:
    dt = float(value)
    low, high = limits
    if not (math.isfinite(dt) and low <= dt <= high):
        raise InputError(f'{field}.sample_period', f'{dt!r} s is outside the plausible range '
                         f'{low:g} .. {high:g} s ({1 / high:g} Hz .. {1 / low:g} Hz)')
    return dt


def _float64_buffer(values) -> bool:
    """A float64[] field as rclpy (array('d')) or rosbags (1-D float64 ndarray) gives it."""
    if type(values) is array.array:
        return values.typecode == 'd'
    return (type(values) is np.ndarray and values.dtype == np.float64 and values.ndim == 1
            and values.flags.c_contiguous)


def _columns(msg, names: tuple[str, ...], field: str) -> np.ndarray:
    """(N, k) of the message's k float64[] fields ``names``, all N samples finite, or an
    InputError naming the first field and sample that is not."""
    fields = [getattr(msg, n) for n in names]
    # One copy of the k buffers (each field's bytes end to end) and one check of the block;
    # anything else, or a bad block, goes the field-by-field way, which names the problem.
    n = len(fields[0]) if _float64_buffer(fields[0]) else 0
    if n and all(len(f) == n and _float64_buffer(f) for f in fields):
        block = np.frombuffer(b''.join(fields), dtype=np.float64).reshape(len(fields), n)
        if np.isfinite(block).all():
            return block.T.copy()
    return _checked_columns(msg, names, field)


def _checked_columns(msg, names: tuple[str, ...], field: str) -> np.ndarray:
    arrays = [_array(msg, n, field) for n in names]
    n = len(arrays[0])
    if n == 0:
        raise InputError(f'{field}.{names[0]}', 'no samples')
    for name, a in zip(names, arrays, strict=True):
        if a.ndim != 1 or len(a) != n:
            raise InputError(f'{field}.{name}', f'{len(a)} samples, {names[0]} has {n}')
    out = np.column_stack(arrays)
    bad = ~np.isfinite(out)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise InputError(f'{field}.{names[j]}', f'NaN/inf at sample {i}')
    return out


def wrench_batch(msg, config: FixtureConfig,
                 period_range: tuple[float, float] = SAMPLE_PERIOD_RANGE) -> Samples:
    """A fixture_msgs/WrenchBatch: force [N] (and torque [N m]) rotated into the fixture
    frame with the config's dynamometer rotation; the frame must be the dynamometer's or
    ``fixture``."""
    field = 'WrenchBatch'
    frame = msg.header.frame_id
    dyn = config.sensors['dynamometer']
    if frame not in (dyn.frame_id, FIXTURE_FRAME):
        raise InputError(f'{field}.header.frame_id', f'undeclared frame {frame!r} (config: '
                         f'{dyn.frame_id!r} or {FIXTURE_FRAME!r})')
    dt = _period(msg.sample_period, field, period_range)
    force = _columns(msg, ('force_x', 'force_y', 'force_z'), field)
    torque = None
    if len(msg.torque_x) or len(msg.torque_y) or len(msg.torque_z):
        torque = _columns(msg, ('torque_x', 'torque_y', 'torque_z'), field)
        if len(torque) != len(force):
            raise InputError(f'{field}.torque_x', f'{len(torque)} samples, force_x has '
                             f'{len(force)}')
    if frame != FIXTURE_FRAME and frame == dyn.frame_id and not _identity(dyn.rotation):
        force = force @ dyn.rotation.T
        if torque is not None:
            torque = torque @ dyn.rotation.T
    values = force if torque is None else np.hstack((force, torque))
    return Samples(stamp_ns(msg.header.stamp), dt, values, torque is not None)


_IDENTITY: dict[int, tuple[np.ndarray, bool]] = {}


def _identity(rotation: np.ndarray) -> bool:
    """The sensor's rotation is the identity (a dynamometer mounted with the fixture's
    axes: nothing to rotate), remembered per rotation matrix of the config."""
    known = _IDENTITY.get(id(rotation))
    if known is None or known[0] is not rotation:
        if len(_IDENTITY) > 64:
            _IDENTITY.clear()
        known = _IDENTITY[id(rotation)] = (rotation, bool(np.array_equal(rotation,
                                                                         np.eye(3))))
    return known[1]


def single_wrench(msg, config: FixtureConfig) -> tuple[int, np.ndarray]:
    """A geometry_msgs/WrenchStamped: (stamp [ns], (6,) force [N] and torque [N m] in the
    fixture frame)."""
    field = 'WrenchStamped'
    frame = msg.header.frame_id
    dyn = config.sensors['dynamometer']
    if frame not in (dyn.frame_id, FIXTURE_FRAME):
        raise InputError(f'{field}.header.frame_id', f'undeclared frame {frame!r} (config: '
                         f'{dyn.frame_id!r} or {FIXTURE_FRAME!r})')
    f, g = msg.wrench.force, msg.wrench.torque
    values = np.array([f.x, f.y, f.z, g.x, g.y, g.z], dtype=float)
    if not np.all(np.isfinite(values)):
        raise InputError(f'{field}.wrench', 'NaN/inf')
    if frame == dyn.frame_id and frame != FIXTURE_FRAME:
        values = np.concatenate((dyn.rotation @ values[:3], dyn.rotation @ values[3:]))
    return stamp_ns(msg.header.stamp), values


def accel_batch(msg, frame: str,
                period_range: tuple[float, float] = SAMPLE_PERIOD_RANGE) -> Samples:
    """A fixture_msgs/AccelBatch in the accelerometer's ``frame`` [m/s^2] (not rotated)."""
    field = 'AccelBatch'
    if msg.header.frame_id != frame:
        raise InputError(f'{field}.header.frame_id', f'{msg.header.frame_id!r}, expected '
                         f'{frame!r}')
    dt = _period(msg.sample_period, field, period_range)
    values = _columns(msg, ('accel_x', 'accel_y', 'accel_z'), field)
    return Samples(stamp_ns(msg.header.stamp), dt, values)


def motion_batch(msg, period_range: tuple[float, float] = SAMPLE_PERIOD_RANGE) -> Samples:
    """A fixture_msgs/WorkpieceMotionBatch: q (N, 6) [m, rad]."""
    field = 'WorkpieceMotionBatch'
    dt = _period(msg.sample_period, field, period_range)
    values = _columns(msg, ('dx', 'dy', 'dz', 'rx', 'ry', 'rz'), field)
    return Samples(stamp_ns(msg.header.stamp), dt, values)


def tool_position(msg) -> tuple[int, np.ndarray]:
    """A geometry_msgs/PointStamped in the fixture frame: (stamp [ns], tip [m])."""
    field = 'PointStamped'
    if msg.header.frame_id not in ('', FIXTURE_FRAME):
        raise InputError(f'{field}.header.frame_id', f'{msg.header.frame_id!r}, expected '
                         f'{FIXTURE_FRAME!r}')
    p = np.array([msg.point.x, msg.point.y, msg.point.z], dtype=float)
    if not np.all(np.isfinite(p)):
        raise InputError(f'{field}.point', 'NaN/inf')
    return stamp_ns(msg.header.stamp), p


def clamp_state(msg, clamp_names: list[str]) -> tuple[int, np.ndarray]:
    """A fixture_msgs/ClampState: (stamp [ns], force [N] per clamp in config order)."""
    field = 'ClampState'
    names, forces = list(msg.name), list(msg.force)
    if len(names) != len(forces):
        raise InputError(f'{field}.force', f'{len(forces)} forces for {len(names)} names')
    values = dict(zip(names, forces, strict=True))
    missing = [n for n in clamp_names if n not in values]
    unknown = [n for n in names if n not in clamp_names]
    if missing or unknown:
        raise InputError(f'{field}.name', f'missing {missing}, unknown {unknown} (config '
                         f'clamps {clamp_names})')
    out = np.array([values[n] for n in clamp_names], dtype=float)
    if not np.all(np.isfinite(out)) or np.any(out < 0):
        raise InputError(f'{field}.force', f'forces must be finite and >= 0 N, got '
                         f'{out.tolist()}')
    return stamp_ns(msg.header.stamp), out


@dataclasses.dataclass(frozen=True)
class MassInput:
    """The workpiece after an increment (fixture_msgs/MassProperties)."""

    state: MassState
    machining_point: np.ndarray     # (3,) [m] centroid of the last increment (NaN: air)
    engagement: np.ndarray          # (3,) [m] M - tool tip, feed frame (NaN: none)

    def same_state(self, other: MassInput | None) -> bool:
        if other is None:
            return False
        a, b = self.state, other.state
        return (a.mass == b.mass and a.mass_rate == b.mass_rate
                and np.array_equal(a.center_of_mass, b.center_of_mass)
                and np.array_equal(a.inertia, b.inertia)
                and np.array_equal(a.inertia_rate, b.inertia_rate))


def mass_properties(msg) -> tuple[int, MassInput]:
    """A fixture_msgs/MassProperties (frame ``fixture``): (stamp [ns], MassInput)."""
    field = 'MassProperties'
    if msg.header.frame_id not in ('', FIXTURE_FRAME):
        raise InputError(f'{field}.header.frame_id', f'{msg.header.frame_id!r}, expected '
                         f'{FIXTURE_FRAME!r}')
    c = msg.center_of_mass
    inertia = np.asarray(msg.inertia, dtype=float)
    rate = np.asarray(msg.inertia_rate, dtype=float)
    if inertia.size != 9 or rate.size != 9:
        raise InputError(f'{field}.inertia', f'{inertia.size} and {rate.size} values, '
                         f'expected 9 each')
    values = np.concatenate(([msg.mass, c.x, c.y, c.z, msg.mass_rate], inertia, rate))
    if not np.all(np.isfinite(values)):
        raise InputError(f'{field}', 'NaN/inf in mass, centre of mass or inertia')
    if not msg.mass > 0:
        raise InputError(f'{field}.mass', f'{msg.mass} kg, must be > 0')
    inertia = inertia.reshape(3, 3)
    if not np.allclose(inertia, inertia.T, rtol=1e-9, atol=1e-12) or \
            np.linalg.eigvalsh(0.5 * (inertia + inertia.T)).min() <= 0:
        raise InputError(f'{field}.inertia', 'not symmetric positive definite')
    state = MassState(float(msg.mass), np.array([c.x, c.y, c.z]), inertia,
                      float(msg.mass_rate), rate.reshape(3, 3))
    m = getattr(msg, 'machining_point', None)
    point = np.array([m.x, m.y, m.z]) if m is not None else np.full(3, np.nan)
    e = getattr(msg, 'engagement_offset', None)
    engagement = np.array([e.x, e.y, e.z]) if e is not None else np.full(3, np.nan)
    return stamp_ns(msg.header.stamp), MassInput(state, point, engagement)


def tool_path(msg) -> ToolPath:
    """The model's ToolPath from a ToolPath message (rclpy or rosbags), validated; an
    InputError (a ValueError) names a frame that is not ``fixture``, ValueError the rest."""
    if msg.header.frame_id not in ('', FIXTURE_FRAME):
        raise InputError('header.frame_id', f'tool path frame {msg.header.frame_id!r} is not '
                                            f'{FIXTURE_FRAME!r}')
    t = msg.tool
    path = ToolPath(
        operation_id=msg.operation_id,
        tool=Tool(t.id, t.diameter, t.flute_length, t.corner_radius, t.flutes, t.helix_angle),
        spindle_speed=msg.spindle_speed, feed_rate=msg.feed_rate,
        x=np.asarray(msg.x, dtype=float), y=np.asarray(msg.y, dtype=float),
        z=np.asarray(msg.z, dtype=float),
        time_from_start=np.asarray(msg.time_from_start, dtype=float),
        pass_index=np.asarray(msg.pass_index, dtype=np.uint32),
        cutting=np.asarray(msg.cutting, dtype=bool))
    path.validate()
    return path
