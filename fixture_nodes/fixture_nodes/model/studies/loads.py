"""The loading of a study's operation: the Ch. 6 slot cut pass by pass, and at each
evaluated pass the mass state, the milling condition and the machining points."""

from __future__ import annotations

import dataclasses
import itertools
import math
from typing import Any

import numpy as np

from fixture_nodes.model.config import BoxShape, FixtureConfig
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.machining.solids import GeometryError
from fixture_nodes.model.machining.toolpath import slot_milling, ToolPath
from fixture_nodes.model.mechanics.system import MassState
from fixture_nodes.model.studies.spec import OperationSpec, StudyError


@dataclasses.dataclass(frozen=True)
class PassLoading:
    """One evaluation point of the operation: pass, mass state, condition, point M."""

    pass_index: int
    mass_state: MassState
    condition: MillingCondition
    machining_points: np.ndarray       # (k, 3) [m] along the pass


def _passes_wanted(spec: Any, last: int) -> list[int]:
    if spec == 'all':
        return list(range(1, last + 1))
    if spec == 'first-last':
        return sorted({1, last})
    if isinstance(spec, dict):
        n = spec['every']
        return sorted(set(range(1, last + 1, n)) | {last})
    bad = [p for p in spec if p > last]
    if bad:
        raise StudyError(f'operation.passes: pass {bad[0]} does not exist (the path has '
                         f'passes 1..{last})')
    return sorted(set(spec))


def slot_path(config: FixtureConfig, op: OperationSpec) -> ToolPath:
    """The slot of the spec on the config's box, in levels of the axial depth and passes
    of the radial depth (thesis Section 6.3.1, Table 6.2)."""
    o = config.operation
    # parse_spec refuses a slot study whose configs have no operation or axial depth.
    assert o is not None and o.axial_depth is not None
    level = o.axial_depth
    depth = op.slot_depth or level
    levels = depth / level
    if abs(levels - round(levels)) > 1e-6 or round(levels) < 1:
        raise StudyError(f'slot depth {depth * 1e3:g} mm is not a whole number of levels of '
                         f'the axial depth {level * 1e3:g} mm')
    return slot_milling(config, op.slot_x, depth, level, width=op.slot_width,
                        stepover=o.radial_depth if op.slot_width else None)


_SCHEDULES: dict[tuple[str, str], geo.Schedule] = {}     # per process


def _schedule(config_key: str, config: FixtureConfig, path: ToolPath) -> geo.Schedule:
    """The geometry schedule (one row per path segment), memoised in this process."""
    key = (config_key, path.digest())
    if key not in _SCHEDULES:
        if len(_SCHEDULES) > 16:
            _SCHEDULES.clear()
        _SCHEDULES[key] = geo.build_schedule(config, path, increment=1.0)
    return _SCHEDULES[key]


def pass_loadings(config: FixtureConfig, op: OperationSpec) -> list[PassLoading]:
    """Mass state, cutting condition and machining points of every evaluated pass."""
    assert config.operation is not None, 'a study needs the config operation'
    cond0 = MillingCondition.from_operation(config.operation)
    if op.path == 'point':
        point = config.operation.machining_point
        if point is None:
            raise StudyError('operation.path point needs operation.machining_point in the '
                             'config')
        return [PassLoading(1, MassState.initial(config), cond0, np.atleast_2d(point))]
    if not isinstance(config.workpiece.shape, BoxShape):
        raise StudyError('operation.path slot needs a box workpiece')
    path = slot_path(config, op)
    shape = config.workpiece.shape
    key = repr((shape.size.tolist(), shape.center.tolist(), config.workpiece.material.density,
                [e.position.tolist() + e.normal.tolist() for e in config.elements]))
    try:
        schedule = _schedule(key, config, path)
    except GeometryError as exc:
        raise StudyError(f'slot path: {exc}') from None
    tool = cond0.tool
    r = tool.diameter / 2.0
    pts = path.points
    cuts = np.flatnonzero(path.cutting)          # one cutting segment per pass
    lo, hi = shape.center - shape.size / 2.0, shape.center + shape.size / 2.0
    out = []
    last = int(path.pass_index[cuts[-1]])
    wanted = set(_passes_wanted(op.passes, last))
    centres: dict[float, list[float]] = {}       # level z -> tool x of earlier passes
    for seg in cuts:
        k = int(path.pass_index[seg])
        a, b = pts[seg - 1], pts[seg]
        z = round(float(a[2]), 9)
        earlier = centres.setdefault(z, [])
        x = float(a[0])
        feed = (b - a) / np.linalg.norm(b - a)
        if earlier:
            # Material is on the side away from the previous pass of this level.
            prev = earlier[-1]
            radial = min(abs(prev - x), tool.diameter)
            side = np.array([math.copysign(1.0, x - prev), 0.0, 0.0])
            cross = np.cross(cond0.tool_axis, feed)
            mode = 'up' if float(side @ cross) > 0 else 'down'
        else:
            radial, mode = tool.diameter, cond0.milling_mode
        earlier.append(x)
        if k not in wanted:
            continue
        cond = dataclasses.replace(cond0, feed_direction=feed, radial_depth=radial,
                                   milling_mode=mode)
        rows = np.flatnonzero(schedule.pass_index == k)
        cut_rows = rows[schedule.removed_volume[rows] > 0]
        if cut_rows.size == 0:
            raise StudyError(f'slot pass {k} removes no material')
        cut = int(cut_rows[0])
        start = cut - 1                          # the part before this pass's chip
        mass = MassState.from_schedule(schedule, start, rates_from=start)
        # Tool tip along the fully engaged stretch of the pass (entry 0 .. exit 1).
        corners = lo + (hi - lo) * np.array(list(itertools.product((0, 1), repeat=3)))
        s_min, s_max = float((corners @ feed).min()), float((corners @ feed).max())
        tips = [a + (s_min + r + f * (s_max - s_min - 2 * r) - a @ feed) * feed
                for f in op.positions]
        points = np.array(tips) + cond.machining_point_offset()
        out.append(PassLoading(k, mass, cond, points))
    return out
