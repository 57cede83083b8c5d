"""Material removal (thesis Sections 3.5, 5.3) against closed forms."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.model.machining.solids import _circle_count
from fixture_nodes.model.mechanics.dynamics import box_inertia

RHO = 2700.0
REL = 1e-9


def box_moments(lo, hi):
    """Mass, CG, inertia about the CG of a homogeneous box [lo, hi] of density RHO."""
    lo, hi = np.asarray(lo, float), np.asarray(hi, float)
    size = hi - lo
    m = RHO * np.prod(size)
    return m, (lo + hi) / 2, box_inertia(m, size)


def minus(a, b):
    """Mass properties of body a with the box b removed (parallel-axis theorem)."""
    (ma, ca, ia), (mb, cb, ib) = a, b
    m = ma - mb
    c = (ma * ca - mb * cb) / m

    def shift(mass, cg, inertia):
        d = cg - c
        return inertia + mass * (np.dot(d, d) * np.eye(3) - np.outer(d, d))
    return m, c, shift(ma, ca, ia) - shift(mb, cb, ib)


def assert_matches(schedule, row, expected):
    m, c, inertia = expected
    assert schedule.mass[row] == pytest.approx(m, rel=REL)
    assert_allclose(schedule.center_of_mass[row], c, rtol=0, atol=REL * 0.3)
    assert_allclose(schedule.inertia[row], inertia, rtol=0, atol=REL * np.abs(inertia).max())


def single_pass(config, x, z, direction=-1.0):
    """One cutting pass along Y through the whole part at tool-axis x, tip height z."""
    tool = config.operation.tool
    r = tool.diameter / 2
    y0, y1 = 0.15 + r + 0.01, -0.15 - r - 0.01
    if direction > 0:
        y0, y1 = y1, y0
    pts = np.array([[x, y0, 0.2], [x, y0, z], [x, y1, z], [x, y1, 0.2]])
    return tp.ToolPath('pass', tool, 262.0, 0.1, pts[:, 0], pts[:, 1], pts[:, 2],
                       np.array([0.0, 1.0, 5.0, 6.0]), np.array([1, 1, 1, 1], np.uint32),
                       np.array([False, False, True, False]))


def test_step_cut_matches_box_minus_box(ch3):
    # Tool axis on the edge x = 150 mm: the pass removes [137.3, 150] x Y x [145, 150] mm.
    r = ch3.operation.tool.diameter / 2
    schedule = geo.build_schedule(ch3, single_pass(ch3, 0.15, 0.145))
    full = box_moments([-0.15] * 3, [0.15] * 3)
    assert_matches(schedule, 0, full)
    expected = minus(full, box_moments([0.15 - r, -0.15, 0.145], [0.15, 0.15, 0.15]))
    assert_matches(schedule, -1, expected)
    assert schedule.removed_fraction[-1] == pytest.approx(r * 0.3 * 0.005 / 0.027, rel=REL)


def test_two_level_step_matches_closed_form(ch3):
    path = tp.step_milling(ch3, 0.0254, 0.010, 0.0127, 0.005)
    schedule = geo.build_schedule(ch3, path)
    expected = minus(box_moments([-0.15] * 3, [0.15] * 3),
                     box_moments([0.15 - 0.0254, -0.15, 0.14], [0.15, 0.15, 0.15]))
    assert_matches(schedule, -1, expected)


def test_slot_matches_box_minus_box(ch3):
    r = ch3.operation.tool.diameter / 2
    path = tp.slot_milling(ch3, 0.02, 0.010, 0.005)
    schedule = geo.build_schedule(ch3, path)
    expected = minus(box_moments([-0.15] * 3, [0.15] * 3),
                     box_moments([0.02 - r, -0.15, 0.14], [0.02 + r, 0.15, 0.15]))
    assert_matches(schedule, -1, expected)


def test_pocket_volume_and_cg_closed_form(ch3):
    # The pocket's corners are quarter polygons of the tool (n-gon of radius R), so its
    # area is sx sy - 4 (R^2 - n/4 * R^2 sin(2 pi / n) / 2) exactly.
    tool = ch3.operation.tool
    r = tool.diameter / 2
    n = _circle_count(r, 5e-5)
    size, depth = np.array([0.1, 0.08]), 0.005
    center = np.array([-0.02, 0.03])
    path = tp.pocketing(ch3, center, size, depth, depth, 0.6 * tool.diameter)
    schedule = geo.build_schedule(ch3, path)
    corner = r * r - (n / 4) * 0.5 * r * r * math.sin(2 * math.pi / n)
    removed = (size[0] * size[1] - 4 * corner) * depth
    assert schedule.volume[0] - schedule.volume[-1] == pytest.approx(removed, rel=REL)
    cg_removed = np.array([center[0], center[1], 0.15 - depth / 2])
    expect_cg = -cg_removed * removed / schedule.volume[-1]     # initial CG at the origin
    assert_allclose(schedule.center_of_mass[-1], expect_cg, atol=REL * 0.3)


def test_chapter3_operation_removes_about_43_percent(ch3):
    path = tp.step_milling(ch3, 0.254, 0.150, 0.0127, 0.005)
    assert int(path.pass_index.max()) == 600
    schedule = geo.build_schedule(ch3, path, increment=1.0)
    assert 0.42 <= schedule.removed_fraction[-1] <= 0.43
    assert schedule.removed_fraction[-1] == pytest.approx(0.254 * 0.15 * 0.3 / 0.027, rel=1e-9)


def test_mass_rate_is_density_times_removal_rate(ch3):
    # Inside the part, a half-immersion pass removes a_e a_p v per second.
    path = single_pass(ch3, 0.15, 0.145)
    schedule = geo.build_schedule(ch3, path, increment=0.01)
    r = ch3.operation.tool.diameter / 2
    speed = np.linalg.norm(path.points[2] - path.points[1]) / 4.0
    inside = (schedule.segment == 2) & (np.abs(schedule.position[:, 1]) < 0.1)
    assert inside.sum() > 5
    assert_allclose(schedule.mass_rate[inside], -RHO * r * 0.005 * speed, rtol=1e-9)
    # Forward differences: rate of row k is (row k+1 - row k) / dt.
    k = int(np.flatnonzero(inside)[0])
    assert schedule.mass_rate[k] == pytest.approx(
        (schedule.mass[k + 1] - schedule.mass[k]) / (schedule.time[k + 1] - schedule.time[k]))
    # The machining point is in the engaged material: within the tool radius of the axis.
    m = schedule.machining_point[inside]
    axis = schedule.position[inside]
    assert np.all(np.hypot(m[:, 0] - axis[:, 0], m[:, 1] - axis[:, 1]) <= r + 1e-9)
    assert np.all(m[:, 0] < 0.15)


def test_path_outside_the_part_removes_nothing(ch3):
    path = single_pass(ch3, 0.3, 0.145)
    schedule = geo.build_schedule(ch3, path)
    assert schedule.removed_fraction[-1] == 0.0
    assert any('removes no material' in w for w in schedule.warnings)
    assert np.all(np.isnan(schedule.machining_point))


def test_schedule_cache(ch3, tmp_path):
    path = tp.step_milling(ch3, 0.0254, 0.005, 0.0127, 0.005)
    first, cached = geo.cached_schedule(ch3, path, cache_dir=tmp_path)
    assert not cached
    second, cached = geo.cached_schedule(ch3, path, cache_dir=tmp_path)
    assert cached
    for name in geo.FIELDS:
        assert_allclose(getattr(second, name), getattr(first, name))
    other = tp.step_milling(ch3, 0.0254, 0.010, 0.0127, 0.005)
    assert geo.cache_path(ch3, other, None, 5e-5, tmp_path) != geo.cache_path(
        ch3, path, None, 5e-5, tmp_path)


def test_in_process_workpiece_is_the_schedule_solid(ch3):
    path = tp.step_milling(ch3, 0.0254, 0.005, 0.0127, 0.005)     # increments of D
    pts = geo.tool_points(path.tool, 5e-5)
    rows = frozenset({3, 8, 20})
    schedule, solids = geo.build_schedule(ch3, path, solids_at=rows)
    assert len(schedule) > 21 and schedule.segment[8] == schedule.segment[3] == 2
    part = geo.InProcessWorkpiece(ch3, schedule, pts)
    for row in sorted(rows):
        solid = part.cut_to(row)
        # Volume of the schedule (from the chips) and of build_schedule's solid.
        assert solid.volume() == pytest.approx(schedule.volume[row], rel=1e-9)
        assert solid.volume() == pytest.approx(solids[row].volume(), rel=1e-9)
    last = len(schedule) - 1
    assert part.cut_to(last).volume() == pytest.approx(schedule.volume[last], rel=1e-9)
    # Back to an earlier row: from the blank again.
    assert part.cut_to(8).volume() == pytest.approx(schedule.volume[8], rel=1e-9)
    assert part.row == 8
