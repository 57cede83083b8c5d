"""Tool paths of the thesis operations, as plain data (the ToolPath message without ROS).

Cutter-location points are tool-tip (bottom centre) positions in the fixture frame [m];
``time_from_start`` [s] is the planned arrival time at each waypoint (cutting moves at the
feed rate, rapid moves at ``rapid_rate``). Files: YAML or JSON with the same keys as the
ToolPath message (``operation_id``, ``tool``, ``spindle_speed``, ``feed_rate``, ``x``, ``y``,
``z``, ``time_from_start``, ``pass_index``, ``cutting``), SI units.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import pathlib

import numpy as np
from numpy.typing import ArrayLike
import yaml

from fixture_nodes.model.config import BoxShape, FixtureConfig, Tool

RAPID_RATE = 0.5        # [m/s] rapid traverse used for planned times
CLEARANCE = 0.005       # [m] approach distance outside the part and retract height


@dataclasses.dataclass
class ToolPath:
    operation_id: str
    tool: Tool
    spindle_speed: float            # [rad/s]
    feed_rate: float                # [m/s]
    x: np.ndarray
    y: np.ndarray
    z: np.ndarray
    time_from_start: np.ndarray     # [s]
    pass_index: np.ndarray          # uint32, pass of each waypoint (1-based; 0 before cutting)
    cutting: np.ndarray             # bool: the move *to* this waypoint cuts

    @property
    def points(self) -> np.ndarray:
        """(n, 3) waypoints [m]."""
        return np.column_stack((self.x, self.y, self.z))

    def validate(self) -> None:
        """Raise ValueError naming the field when the path is not usable."""
        n = len(self.x)
        for name in ('y', 'z', 'time_from_start', 'pass_index', 'cutting'):
            if len(getattr(self, name)) != n:
                raise ValueError(f'tool path: {name} has {len(getattr(self, name))} entries, '
                                 f'x has {n}')
        if n < 2:
            raise ValueError('tool path: needs at least two waypoints')
        pts = self.points
        if not np.all(np.isfinite(pts)) or not np.all(np.isfinite(self.time_from_start)):
            bad = int(np.flatnonzero(~np.all(np.isfinite(np.column_stack(
                (pts, self.time_from_start))), axis=1))[0])
            raise ValueError(f'tool path: waypoint {bad} is not finite')
        dt = np.diff(self.time_from_start)
        if np.any(dt <= 0):
            bad = int(np.flatnonzero(dt <= 0)[0]) + 1
            raise ValueError(f'tool path: time_from_start is not increasing at waypoint {bad}')
        if not self.tool.diameter > 0:
            raise ValueError('tool path: tool.diameter must be > 0')

    def digest(self) -> str:
        """SHA-256 of everything that determines the removed material."""
        h = hashlib.sha256()
        for arr in (self.x, self.y, self.z, self.time_from_start, self.pass_index,
                    self.cutting):
            h.update(np.ascontiguousarray(arr, dtype=float).tobytes())
        t = self.tool
        h.update(repr((t.diameter, t.flute_length, t.corner_radius)).encode())
        return h.hexdigest()

    def to_dict(self) -> dict:
        t = self.tool
        return {
            'operation_id': self.operation_id,
            'tool': {'id': t.id, 'diameter': t.diameter, 'flute_length': t.flute_length,
                     'corner_radius': t.corner_radius, 'flutes': t.flutes,
                     'helix_angle': t.helix_angle},
            'spindle_speed': self.spindle_speed, 'feed_rate': self.feed_rate,
            'x': self.x.tolist(), 'y': self.y.tolist(), 'z': self.z.tolist(),
            'time_from_start': self.time_from_start.tolist(),
            'pass_index': [int(p) for p in self.pass_index],
            'cutting': [bool(c) for c in self.cutting]}

    @classmethod
    def from_dict(cls, data: dict) -> ToolPath:
        try:
            t = data['tool']
            path = cls(
                operation_id=str(data.get('operation_id', '')),
                tool=Tool(str(t.get('id', '')), float(t['diameter']),
                          float(t.get('flute_length', 2 * float(t['diameter']))),
                          float(t.get('corner_radius', 0.0)), int(t.get('flutes', 2)),
                          float(t.get('helix_angle', 0.0))),
                spindle_speed=float(data.get('spindle_speed', 0.0)),
                feed_rate=float(data.get('feed_rate', 0.0)),
                x=np.asarray(data['x'], dtype=float), y=np.asarray(data['y'], dtype=float),
                z=np.asarray(data['z'], dtype=float),
                time_from_start=np.asarray(data['time_from_start'], dtype=float),
                pass_index=np.asarray(data['pass_index'], dtype=np.uint32),
                cutting=np.asarray(data['cutting'], dtype=bool))
        except KeyError as exc:
            raise ValueError(f'tool path: missing key {exc.args[0]!r}') from None
        except (TypeError, ValueError) as exc:
            raise ValueError(f'tool path: {exc}') from None
        path.validate()
        return path

    def save(self, path: str | pathlib.Path) -> None:
        """Write YAML (.yaml/.yml) or JSON (anything else)."""
        path = pathlib.Path(path)
        data = self.to_dict()
        if path.suffix in ('.yaml', '.yml'):
            path.write_text(yaml.safe_dump(data, sort_keys=False))
        else:
            path.write_text(json.dumps(data))

    @classmethod
    def load(cls, path: str | pathlib.Path) -> ToolPath:
        path = pathlib.Path(path)
        try:
            text = path.read_text()
        except OSError as exc:
            raise ValueError(f'{path}: cannot read: {exc.strerror}') from None
        try:
            data = yaml.safe_load(text)      # JSON is YAML
        except yaml.YAMLError as exc:
            raise ValueError(f'{path}: not YAML or JSON: {exc}') from None
        if not isinstance(data, dict):
            raise ValueError(f'{path}: expected a mapping of ToolPath fields')
        try:
            return cls.from_dict(data)
        except ValueError as exc:
            raise ValueError(f'{path}: {exc}') from None


class _Builder:
    def __init__(self, start: ArrayLike, feed_rate: float):
        self.points = [np.asarray(start, dtype=float)]
        self.times = [0.0]
        self.passes = [0]
        self.cutting = [False]
        self.feed_rate = feed_rate

    def move(self, point, cutting: bool, pass_index: int) -> None:
        point = np.asarray(point, dtype=float)
        rate = self.feed_rate if cutting else RAPID_RATE
        length = float(np.linalg.norm(point - self.points[-1]))
        if length == 0.0:
            return
        self.times.append(self.times[-1] + length / rate)
        self.points.append(point)
        self.passes.append(pass_index)
        self.cutting.append(cutting)

    def build(self, operation_id: str, tool: Tool, spindle_speed: float) -> ToolPath:
        pts = np.array(self.points)
        return ToolPath(operation_id, tool, spindle_speed, self.feed_rate, pts[:, 0],
                        pts[:, 1], pts[:, 2], np.array(self.times),
                        np.array(self.passes, dtype=np.uint32), np.array(self.cutting))


def _box(config: FixtureConfig) -> tuple[np.ndarray, np.ndarray]:
    shape = config.workpiece.shape
    if not isinstance(shape, BoxShape):
        raise ValueError('tool path generators need a box workpiece (give the extents)')
    return shape.center - shape.size / 2, shape.center + shape.size / 2


def _operation(config: FixtureConfig, feed_rate: float | None):
    op = config.operation
    if op is None or op.tool is None:
        raise ValueError('the config has no operation.tool')
    speed = op.spindle_speed or 0.0
    if feed_rate is None:
        if not (op.feed_per_tooth and speed):
            raise ValueError('give a feed rate or operation.feed_per_tooth and spindle_speed')
        feed_rate = op.feed_per_tooth * op.tool.flutes * speed / (2 * math.pi)
    return op.tool, speed, feed_rate


def step_milling(config: FixtureConfig, width: float, depth: float, stepover: float,
                 depth_per_level: float, feed_rate: float | None = None,
                 direction: float = -1.0, operation_id: str = 'step') -> ToolPath:
    """Step along Y on the top face at the +X edge (thesis Ch. 3 and 7): ``width`` [m] in X
    removed in passes of ``stepover``, ``depth`` [m] in levels of ``depth_per_level``.
    Pass k (1-based) of a level has its tool axis at x = x_max - (k - 1) stepover, every
    pass feeds along ``direction`` x Y (-1: down milling with the material on -X)."""
    tool, speed, feed = _operation(config, feed_rate)
    lo, hi = _box(config)
    r = tool.diameter / 2
    passes = int(round(width / stepover))
    levels = int(round(depth / depth_per_level))
    if not math.isclose(passes * stepover, width) or not math.isclose(
            levels * depth_per_level, depth):
        raise ValueError('width and depth must be whole multiples of stepover and level depth')
    y_in, y_out = (hi[1] + r + CLEARANCE, lo[1] - r - CLEARANCE)
    if direction > 0:
        y_in, y_out = y_out, y_in
    safe = hi[2] + CLEARANCE
    b = _Builder([hi[0], y_in, safe], feed)
    k = 0
    for level in range(levels):
        z = hi[2] - (level + 1) * depth_per_level
        for p in range(passes):
            k += 1
            x = hi[0] - p * stepover
            b.move([x, y_in, safe], False, k)
            b.move([x, y_in, z], False, k)
            b.move([x, y_out, z], True, k)
            b.move([x, y_out, safe], False, k)
    return b.build(operation_id, tool, speed)


def slot_milling(config: FixtureConfig, x: float, depth: float, depth_per_level: float,
                 feed_rate: float | None = None, operation_id: str = 'slot',
                 width: float | None = None, stepover: float | None = None) -> ToolPath:
    """A slot along Y on the top face (thesis Ch. 6), through the whole part, ``depth`` [m]
    in levels of ``depth_per_level``; alternate feed directions.

    Without ``width`` the slot is the tool's width with its axis at ``x`` [m] (one pass per
    level). With ``width`` [m] (>= the tool diameter) the slot spans
    [x - width/2, x + width/2] and each level is cut as thesis Section 6.3.1 describes: the
    first pass at the +X end of the slot, then passes stepping along -X by ``stepover``
    [m] (default: half the tool diameter), the last one at the -X wall."""
    tool, speed, feed = _operation(config, feed_rate)
    lo, hi = _box(config)
    r = tool.diameter / 2
    levels = int(round(depth / depth_per_level))
    if width is None:
        centres = [x]
    else:
        if width < tool.diameter - 1e-12:
            raise ValueError(f'slot width {width * 1e3:g} mm is below the tool diameter '
                             f'{tool.diameter * 1e3:g} mm')
        step = stepover or r
        if not 0 < step <= tool.diameter:
            raise ValueError('slot stepover must be in (0, tool diameter]')
        first, last = x + width / 2 - r, x - width / 2 + r
        n = int(math.ceil((first - last) / step - 1e-9))
        centres = [first - i * step for i in range(n)] + [last]
    ends = (hi[1] + r + CLEARANCE, lo[1] - r - CLEARANCE)
    safe = hi[2] + CLEARANCE
    b = _Builder([centres[0], ends[0], safe], feed)
    k = 0
    for level in range(levels):
        z = hi[2] - (level + 1) * depth_per_level
        for cx in centres:
            k += 1
            start, end = ends if k % 2 == 1 else ends[::-1]
            b.move([cx, start, safe], False, k)
            b.move([cx, start, z], False, k)
            b.move([cx, end, z], True, k)
            b.move([cx, end, safe], False, k)
    return b.build(operation_id, tool, speed)


def pocketing(config: FixtureConfig, center: np.ndarray, size: np.ndarray, depth: float,
              depth_per_level: float, stepover: float, feed_rate: float | None = None,
              operation_id: str = 'pocket') -> ToolPath:
    """A rectangular pocket (thesis Ch. 5) of ``size`` (x, y) [m] centred at ``center``
    (x, y) on the top face: per level a plunge, straight zig-zag passes along X spaced by
    ``stepover``, then a contour pass along the pocket wall. Each straight pass and the
    contour are passes of their own."""
    tool, speed, feed = _operation(config, feed_rate)
    _, hi = _box(config)
    r = tool.diameter / 2
    cx, cy = center
    sx, sy = size
    if sx < tool.diameter or sy < tool.diameter:
        raise ValueError('pocket smaller than the tool')
    x0, x1 = cx - sx / 2 + r, cx + sx / 2 - r
    y0, y1 = cy - sy / 2 + r, cy + sy / 2 - r
    rows = max(1, int(math.ceil((y1 - y0) / stepover)))
    ys = np.linspace(y0, y1, rows + 1)
    levels = int(round(depth / depth_per_level))
    safe = hi[2] + CLEARANCE
    b = _Builder([x0, y0, safe], feed)
    k = 0
    for level in range(levels):
        z = hi[2] - (level + 1) * depth_per_level
        k += 1
        b.move([x0, y0, safe], False, k)
        b.move([x0, y0, z], True, k)            # plunge (cuts)
        for i, y in enumerate(ys):
            if i:
                b.move([b.points[-1][0], y, z], True, k)
                k += 1
            b.move([x1 if i % 2 == 0 else x0, y, z], True, k)
        k += 1                                   # contour pass along the wall
        last = b.points[-1]
        b.move([last[0], y1, z], True, k)
        for corner in ([x0, y1], [x0, y0], [x1, y0], [x1, y1]):
            b.move([corner[0], corner[1], z], True, k)
        b.move([x1, y1, safe], False, k)
    return b.build(operation_id, tool, speed)
