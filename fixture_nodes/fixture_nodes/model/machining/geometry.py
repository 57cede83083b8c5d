"""Geometric model of material removal (thesis Sections 3.5 and 5.3), with manifold3d.

The workpiece is a manifold3d solid. The tool (flat, bull-nose or ball end mill) is convex,
so its sweep along a straight segment is the convex hull of its two end placements
(``Manifold.hull_points``). Each increment of the path removes ``sweep ∩ solid``; the mass
properties are updated incrementally from that piece alone (its volume, first moment and
inertia about the fixture origin, from trimesh, are subtracted), which is exact because
mass, first moment and inertia about a fixed point are additive over disjoint volumes.

Faceting: the tool's circles are polygons whose vertex count is chosen so that the chord
error is below ``facet_tolerance`` [m]; the count is a multiple of 4, so straight passes
along X or Y have exact flat walls."""

from __future__ import annotations

import dataclasses
import math
import os
import pathlib

import numpy as np

from fixture_nodes.model.config import BoxShape, FixtureConfig
from fixture_nodes.model.machining.collisions import check_fixture_collisions
from fixture_nodes.model.machining.solids import (
    _bounds,
    _overlaps,
    EMPTY_VOLUME,
    initial_solid,
    Moments,
    principal_axes,
    tool_points,
    tool_sweep,
)
from fixture_nodes.model.machining.toolpath import ToolPath

CACHE_VERSION = 1


FIELDS = ('time', 'segment', 'position', 'pass_index', 'volume', 'mass', 'center_of_mass',
          'inertia', 'principal_axes', 'removed_fraction', 'removed_volume',
          'machining_point', 'mass_rate', 'inertia_rate', 'arc_length')


@dataclasses.dataclass
class Schedule:
    """Mass properties after every increment of a tool path (row 0: before cutting).

    Arrays of length n (or (n, 3), (n, 3, 3), (n, 4)): ``time`` [s] since the path start,
    ``segment`` index of the path segment the increment belongs to, ``position`` of the
    tool tip at its end [m], ``pass_index``, ``volume`` [m^3], ``mass`` [kg],
    ``center_of_mass`` [m], ``inertia`` about the CG [kg m^2], ``principal_axes``
    quaternion (x, y, z, w), ``removed_fraction``, ``removed_volume`` of the increment,
    ``machining_point`` M [m] (centroid of the material the increment removed; NaN for an
    air move), ``mass_rate`` [kg/s] and ``inertia_rate`` [kg m^2/s] by forward differences
    in time (rate of row k = (row k+1 - row k) / dt; 0 on the last row).
    """

    time: np.ndarray
    segment: np.ndarray
    position: np.ndarray
    pass_index: np.ndarray
    volume: np.ndarray
    mass: np.ndarray
    center_of_mass: np.ndarray
    inertia: np.ndarray
    principal_axes: np.ndarray
    removed_fraction: np.ndarray
    removed_volume: np.ndarray
    machining_point: np.ndarray
    mass_rate: np.ndarray
    inertia_rate: np.ndarray
    arc_length: np.ndarray
    warnings: list = dataclasses.field(default_factory=list)

    def __len__(self) -> int:
        return len(self.time)

    def save(self, path: pathlib.Path) -> None:
        path.parent.mkdir(parents=True, exist_ok=True)
        tmp = path.with_suffix('.tmp.npz')
        np.savez_compressed(tmp, version=CACHE_VERSION, warnings=np.array(self.warnings),
                            **{f: getattr(self, f) for f in FIELDS})
        os.replace(tmp, path)

    @classmethod
    def load(cls, path: pathlib.Path) -> Schedule:
        with np.load(path) as data:
            if int(data['version']) != CACHE_VERSION:
                raise ValueError('cache version mismatch')
            return cls(**{f: data[f] for f in FIELDS}, warnings=list(data['warnings']))

    def pass_rows(self) -> dict[int, int]:
        """Last row of every pass (pass -> row index)."""
        out = {}
        for i, p in enumerate(self.pass_index):
            out[int(p)] = i
        return out


def build_schedule(config: FixtureConfig, path: ToolPath, increment: float | None = None,
                   facet_tolerance: float = 5e-5, check_fixture: bool = True,
                   keep_solid: bool = False, solids_at: frozenset[int] | None = None):
    """Cut ``path`` out of the config's workpiece and tabulate the mass properties.

    ``increment`` [m] is the longest piece of a cutting segment that is removed at once
    (default: the tool diameter); ``facet_tolerance`` [m] the chord error of the tool's
    polygons. Returns the Schedule (and the final solid when ``keep_solid``, or a dict
    row -> solid after that row for the rows in ``solids_at``). Raises GeometryError when a
    segment would cut into a fixture element, naming the element and the segment, before
    anything is cut.
    """
    if keep_solid and solids_at is not None:
        raise ValueError('give keep_solid or solids_at, not both')
    path.validate()
    assert config.workpiece.material.density is not None     # load_config: it has one
    density = float(config.workpiece.material.density)
    tool = path.tool
    step = increment or tool.diameter
    pts = tool_points(tool, facet_tolerance)
    waypoints = path.points
    if check_fixture:
        check_fixture_collisions(config, path, pts)
    solid = initial_solid(config)
    solid_box = _bounds(solid)          # the solid only shrinks: its first box bounds it
    reach = float(np.max(np.linalg.norm(pts, axis=1)))
    current = Moments.of(solid)
    initial_volume = current.volume
    n_rows = 1 + sum(max(1, int(math.ceil(np.linalg.norm(waypoints[i] - waypoints[i - 1])
                                          / step))) if path.cutting[i] else 1
                     for i in range(1, len(waypoints)))
    time_, arc = np.empty(n_rows), np.empty(n_rows)
    segment, pass_index = np.empty(n_rows, dtype=np.int64), np.empty(n_rows, dtype=np.int64)
    position, first = np.empty((n_rows, 3)), np.empty((n_rows, 3))
    volume, removed = np.empty(n_rows), np.zeros(n_rows)
    inertia_o, machining = np.empty((n_rows, 3, 3)), np.full((n_rows, 3), np.nan)

    def record(i, t, seg, pos, moments, s):
        time_[i], segment[i], position[i], pass_index[i] = t, seg, pos, path.pass_index[seg]
        volume[i], first[i], inertia_o[i], arc[i] = (moments.volume, moments.first,
                                                     moments.inertia_origin, s)

    record(0, float(path.time_from_start[0]), 0, waypoints[0], current, 0.0)
    solids = {0: solid} if solids_at is not None and 0 in solids_at else {}
    row, s_total = 1, 0.0
    for seg in range(1, len(waypoints)):
        a, b = waypoints[seg - 1], waypoints[seg]
        t0, t1 = path.time_from_start[seg - 1], path.time_from_start[seg]
        length = float(np.linalg.norm(b - a))
        cuts = bool(path.cutting[seg]) and _overlaps(solid_box, a, b, reach)
        pieces = max(1, int(math.ceil(length / step))) if path.cutting[seg] else 1
        # Increment k of the segment removes solid ∩ sweep(a -> p_k) in total: one boolean
        # of the segment-start solid with a convex hull, so the main solid only changes once
        # per segment and never accumulates the seams of the increments.
        start, chip_before = current, Moments(0.0, np.zeros(3), np.zeros((3, 3)))
        for k in range(1, pieces + 1):
            p1 = a + (b - a) * k / pieces
            if cuts:
                chip = solid ^ tool_sweep(pts, a, p1)
                chip_total = (Moments.of(chip) if not chip.is_empty()
                              and chip.volume() > EMPTY_VOLUME else chip_before)
                piece = chip_total - chip_before
                if piece.volume > EMPTY_VOLUME:
                    removed[row] = piece.volume
                    machining[row] = piece.center
                current = start - chip_total
                chip_before = chip_total
            s_total += length / pieces
            record(row, float(t0 + (t1 - t0) * k / pieces), seg, p1, current, s_total)
            if solids_at is not None and row in solids_at:
                solids[row] = (solid - tool_sweep(pts, a, p1)
                               if cuts and chip_before.volume > EMPTY_VOLUME else solid)
            row += 1
        if cuts and chip_before.volume > EMPTY_VOLUME:
            solid = solid - tool_sweep(pts, a, b)
    # Derived columns for all rows at once.
    center = first / volume[:, None]
    c2 = np.einsum('ij,ij->i', center, center)
    shift = volume[:, None, None] * (c2[:, None, None] * np.eye(3)
                                     - np.einsum('ij,ik->ijk', center, center))
    inertia = inertia_o - shift
    inertia = 0.5 * density * (inertia + np.swapaxes(inertia, 1, 2))
    quats = principal_axes(inertia)[1]
    data = dict(time=time_, segment=segment, position=position, pass_index=pass_index,
                volume=volume, mass=density * volume, center_of_mass=center, inertia=inertia,
                principal_axes=quats, removed_fraction=1.0 - volume / initial_volume,
                removed_volume=removed, machining_point=machining, arc_length=arc)
    dt = np.diff(time_)
    rate = np.zeros(n_rows)
    rate[:-1] = np.diff(data['mass']) / dt
    irate = np.zeros_like(inertia)
    irate[:-1] = np.diff(inertia, axis=0) / dt[:, None, None]
    schedule = Schedule(**data, mass_rate=rate, inertia_rate=irate)
    if schedule.removed_fraction[-1] <= 0.0:
        schedule.warnings.append('the tool path removes no material: it lies entirely '
                                 'outside the workpiece')
    if solids_at is not None:
        return schedule, solids
    return (schedule, solid) if keep_solid else schedule


def cache_path(config: FixtureConfig, path: ToolPath, increment: float | None,
               facet_tolerance: float, cache_dir: str | os.PathLike | None = None
               ) -> pathlib.Path:
    """Where the schedule of this config and path is cached (hash of both)."""
    import hashlib
    h = hashlib.sha256(path.digest().encode())
    shape = config.workpiece.shape
    h.update(repr((CACHE_VERSION, increment, facet_tolerance,
                   config.workpiece.material.density)).encode())
    if isinstance(shape, BoxShape):
        h.update(shape.size.tobytes() + shape.center.tobytes())
    else:
        h.update(pathlib.Path(shape.path).read_bytes())
    for e in config.elements:
        h.update(e.position.tobytes() + e.normal.tobytes())
    return cache_root(cache_dir) / f'schedule-{h.hexdigest()[:24]}.npz'


def cache_root(cache_dir: str | os.PathLike | None = None) -> pathlib.Path:
    """Directory of the disk caches: ``cache_dir``, else ``$FIXTURE_CELL_CACHE``, else
    ``~/.cache/fixture-cell``."""
    return pathlib.Path(cache_dir or os.environ.get('FIXTURE_CELL_CACHE')
                        or pathlib.Path.home() / '.cache' / 'fixture-cell')


def cached_schedule(config: FixtureConfig, path: ToolPath, increment: float | None = None,
                    facet_tolerance: float = 5e-5, cache_dir=None) -> tuple[Schedule, bool]:
    """The schedule from the disk cache when present, else built and cached.
    Returns (schedule, from_cache)."""
    file = cache_path(config, path, increment, facet_tolerance, cache_dir)
    if file.is_file():
        try:
            return Schedule.load(file), True
        except (OSError, ValueError, KeyError):
            pass                                  # unreadable: rebuild and overwrite
    schedule = build_schedule(config, path, increment, facet_tolerance)
    schedule.save(file)
    return schedule, False


class InProcessWorkpiece:
    """The workpiece as cut up to a row of a removal schedule, kept as a solid and advanced
    incrementally (for the mesh of the part as cut so far).

    Going to a later row subtracts, for every row in between that removed material, the
    sweep of the tool (``tool_points``, :func:`tool_points`) from the previous row's
    position to its own; the sweeps of a segment's increments add up to the segment's
    sweep, so the solid is the schedule's. Going to an earlier row starts again from the
    blank. Not thread-safe: one caller at a time.
    """

    def __init__(self, config: FixtureConfig, schedule: Schedule, tool_points: np.ndarray):
        self.config = config
        self.schedule = schedule
        self.tool_points = tool_points
        self.row = 0
        self.solid = initial_solid(config)

    def cut_to(self, row: int):
        """The solid (manifold3d.Manifold) after schedule row ``row``."""
        if row < self.row:
            self.row, self.solid = 0, initial_solid(self.config)
        s = self.schedule
        for r in range(self.row + 1, row + 1):
            if s.removed_volume[r] > 0:
                self.solid = self.solid - tool_sweep(self.tool_points, s.position[r - 1],
                                                     s.position[r])
        self.row = row
        return self.solid
