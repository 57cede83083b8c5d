"""NC programs (fixture_nodes.model.machining.gcode): the example programs against the
thesis generators, arcs against their circles, modal state, passes, and the refusals."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy.integrate import quad

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.model.machining.gcode import (
    ARC_RADIUS_TOLERANCE,
    CHORD_TOLERANCE,
    GCodeError,
    parse_program,
    read_program,
    resolve_work_offset,
)
from fixture_nodes.model.machining.tooltable import load_tool_table

from conftest import CONFIG_DIR

PROGRAMS = CONFIG_DIR / 'programs'
TOOLS = load_tool_table(PROGRAMS / 'tools.yaml')
HEAD = 'G17 G21 G90 G94\nT1 M6\nS2500 M3\n'


@pytest.fixture(scope='module')
def ch3():
    return load_config(CONFIG_DIR / 'deng2006_ch3.yaml')


def run(config, body, head=HEAD, **kwargs):
    """The program HEAD + body on the config (Ch. 3 cube: top face z = 0.15 m, G54 at
    its centre)."""
    return parse_program(head + body, TOOLS, config, source='test.nc', **kwargs)


def refused(config, body, head=HEAD, **kwargs) -> GCodeError:
    with pytest.raises(GCodeError) as info:
        run(config, body, head, **kwargs)
    return info.value


def pass_masses(config, path, cached=False):
    """The mass after every pass [kg] and the schedule. ``cached``: from the suite's disk
    cache (tests/data/cache, seeded in conftest) when it holds it, for the generators'
    paths: their schedules are tested in test_geometry and are the references here; the
    programs' schedules are always cut afresh."""
    if cached:
        schedule, _ = geo.cached_schedule(config, path, increment=1.0)
    else:
        schedule = geo.build_schedule(config, path, increment=1.0)
    rows = schedule.pass_rows()
    return np.array([schedule.mass[rows[p]] for p in sorted(rows)]), schedule


# --- the example programs = the thesis generators ---------------------------------------

@pytest.mark.parametrize('program, config, generator', [
    ('deng2006_ch3_step.nc', 'deng2006_ch3.yaml',
     lambda c: tp.step_milling(c, 0.254, 0.150, 0.0127, 0.005)),
    ('deng2006_ch6_slot.nc', 'deng2006_ch6_layout1.yaml',
     lambda c: tp.slot_milling(c, 0.0, 0.040, 0.005, width=0.19935, stepover=0.0127)),
])
def test_example_program_gives_the_generators_removal_schedule(program, config, generator):
    cfg = load_config(CONFIG_DIR / config)
    reference = generator(cfg)
    prog = read_program(PROGRAMS / program, TOOLS, cfg)
    path = prog.toolpath
    assert prog.work_offset_source == 'config operation.work_offset'
    assert prog.warnings == []
    assert prog.passes == int(reference.pass_index.max())
    assert path.tool == cfg.operation.tool
    # The same waypoints, cut flags and passes, so the same removal at every pass.
    assert_allclose(path.points, reference.points, atol=1e-12)
    assert np.array_equal(path.cutting, reference.cutting)
    assert np.array_equal(path.pass_index, reference.pass_index)
    mass, _ = pass_masses(cfg, path)
    expected, _ = pass_masses(cfg, reference, cached=True)
    assert len(mass) == len(expected) == prog.passes + 1
    assert_allclose(mass, expected, rtol=1e-6, atol=0)
    # S and F of the program: the config's operation (Table 3.4 / 6.2-6.3).
    op = cfg.operation
    assert path.spindle_speed == pytest.approx(op.spindle_speed, rel=1e-6)
    feed = op.feed_per_tooth * op.tool.flutes * op.spindle_speed / (2 * math.pi)
    assert path.feed_rate == pytest.approx(feed, rel=1e-6)


def _pocket_sliver(r: float, rho: float, stepover: float) -> tuple[float, float]:
    """Area [m^2] the pocket program's arc at the corner (x0, y0) leaves on the -X wall,
    and the length [m] of its curved boundary, with exact circles: at height v above the
    corner the uncut width is the least of what the arc's envelope (radius r + rho about
    the arc centre), the corner disk of straight pass 1 and the end disk of straight pass 2
    (stepover higher) leave: u_i(v) = R_i - sqrt(R_i^2 - (v - v_i)^2)."""
    big = r + rho

    def width(v: float) -> float:
        g1 = big - math.sqrt(max(big * big - (v - rho) ** 2, 0.0))
        g2 = r - math.sqrt(max(r * r - v * v, 0.0))
        g3 = r - math.sqrt(r * r - (v - stepover) ** 2) if abs(v - stepover) <= r else r
        return max(0.0, min(g1, g2, g3, r))

    area = quad(width, 0.0, rho, limit=400, epsabs=1e-16, points=[stepover - r])[0]
    v = np.linspace(0.0, rho, 20001)
    w = np.array([width(x) for x in v])
    inside = w > 0
    length = float(np.sum(np.hypot(np.diff(v), np.diff(w))[inside[1:] | inside[:-1]]))
    return area, length


def test_pocket_program_straight_passes_match_and_its_arcs_the_analytic_volume():
    """The Ch. 5 pocket: 10 passes a level, 9 straight ones as the generator's, then a
    contour whose three corners are arcs (G3 by I/J and by R) where the generator turns
    square corners. Two arcs run in material the straight passes removed already; the one
    at (x0, y0) leaves a sliver on the -X wall (closed form above): at every pass the
    program's part is the generator's plus that sliver for every contour cut so far,
    within the chord and facet tolerances along the sliver's curved edge."""
    cfg = load_config(CONFIG_DIR / 'deng2006_ch5.yaml')
    reference = tp.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0635, 0.00254,
                             0.0127)
    prog = read_program(PROGRAMS / 'deng2006_ch5_pocket.nc', TOOLS, cfg)
    path = prog.toolpath
    assert prog.passes == int(reference.pass_index.max()) == 250
    assert prog.toolpath.feed_rate == pytest.approx(20 * 0.0254 / 60)     # 20 in/min
    facet = geo.build_schedule.__defaults__[1]       # the tool polygons' chord error [m]
    mass, _ = pass_masses(cfg, path)
    expected, _ = pass_masses(cfg, reference, cached=True)
    r, rho, depth = 0.0127, 0.25 * 0.0254, 0.00254
    area, edge = _pocket_sliver(r, rho, 0.4375 * 0.0254)
    assert area > 5e-7                 # 0.68 mm^2: what the arc leaves is measurable
    density = cfg.workpiece.material.density
    contours = np.arange(len(mass)) // 10          # contour passes done by each pass
    left = mass - expected
    bound = contours * depth * edge * (CHORD_TOLERANCE + facet) * density
    assert np.all(np.abs(left - contours * depth * area * density) <= 1e-6 * mass + bound)
    # The straight passes remove exactly what the generator's remove.
    removed, removed_ref = -np.diff(mass), -np.diff(expected)
    straight = np.arange(1, len(mass)) % 10 != 0
    assert_allclose(removed[straight], removed_ref[straight], rtol=1e-6)
    # Without the sliver the check fails: it is larger than the tolerance.
    assert area > edge * (CHORD_TOLERANCE + facet)
    assert not np.all(np.abs(left) <= 1e-6 * mass + bound)


# --- arcs ------------------------------------------------------------------------------

def _arc_points(prog, first):
    """Waypoints from ``first`` on (the arc's chords) [m], program frame."""
    return prog.toolpath.points[first:] - prog.work_offset


def test_ij_and_r_arcs_give_the_same_chords_on_the_circle(ch3):
    """A quarter circle of 20 mm radius by I/J and by R: vertices on the circle, the
    sagitta of every chord at most the chord tolerance, the same points both ways."""
    body = 'G0 X0 Y-20 Z5\nG1 Z1 F600\n{}\nM30\n'
    ij = run(ch3, body.format('G3 X20 Y0 I0 J20'))
    rr = run(ch3, body.format('G3 X20 Y0 R20'))
    pts = _arc_points(ij, 2) * 1e3
    assert_allclose(pts, _arc_points(rr, 2) * 1e3, atol=1e-9)
    radius = np.hypot(pts[:, 0], pts[:, 1] - 0)   # centre (0, 0)
    assert_allclose(radius, 20.0, atol=1e-9)
    mid = (pts[1:] + pts[:-1]) / 2
    sagitta = 20.0 - np.hypot(mid[:, 0], mid[:, 1])
    assert sagitta.max() <= CHORD_TOLERANCE * 1e3 + 1e-12
    assert sagitta.max() > 0.5 * CHORD_TOLERANCE * 1e3        # not needlessly fine
    # Counterclockwise: the angle grows from -90 to 0 deg.
    angles = np.arctan2(pts[:, 1], pts[:, 0])
    assert np.all(np.diff(angles) > 0) and angles[0] > -math.pi / 2 and angles[-1] == 0
    # Planned time: the arc length at F600 mm/min.
    t = ij.toolpath.time_from_start
    assert t[-1] - t[1] == pytest.approx(math.pi / 2 * 0.020 / (0.6 / 60), rel=1e-6)


def test_r_sign_chooses_the_short_or_the_long_way(ch3):
    body = 'G0 X0 Y0 Z5\nG1 Z1 F600\nG2 X20 Y0 R{}\nM30\n'
    short = _arc_points(run(ch3, body.format('14.142135624')), 1) * 1e3
    long = _arc_points(run(ch3, body.format('-14.142135624')), 1) * 1e3
    # Clockwise from (0, 0) to (20, 0): a quarter turn about (10, -10) (R > 0), or three
    # quarters about (10, 10) (R < 0), both over +Y.
    sagitta = CHORD_TOLERANCE * 1e3 + 1e-9       # the top may lie between two vertices
    assert short[:, 1].max() == pytest.approx(14.142135624 - 10, abs=sagitta)
    assert long[:, 1].max() == pytest.approx(14.142135624 + 10, abs=sagitta)
    assert short[:, 1].min() >= -1e-12 and long[:, 1].min() >= -1e-12
    arc = [np.linalg.norm(np.diff(p, axis=0), axis=1).sum() for p in (short, long)]
    assert arc[1] == pytest.approx(3 * arc[0], rel=1e-6)
    assert_allclose(np.hypot(short[:, 0] - 10, short[:, 1] + 10), 14.142135624, atol=1e-6)
    assert_allclose(np.hypot(long[:, 0] - 10, long[:, 1] - 10), 14.142135624, atol=1e-6)


def test_full_circle_helix_and_absolute_centres(ch3):
    prog = run(ch3, 'G0 X10 Y0 Z5\nG1 Z0 F600\nG2 X10 Y0 Z-2 I-10 J0\n'
                    'G90.1 G3 X-10 Y0 I0 J0\nM30\n')
    pts = _arc_points(prog, 2) * 1e3
    circle = pts[: int(np.flatnonzero(np.isclose(pts[:, 2], -2.0))[0]) + 1]
    assert_allclose(np.hypot(circle[:, 0], circle[:, 1]), 10.0, atol=1e-9)
    angle = np.unwrap(np.arctan2(circle[:, 1], circle[:, 0]))
    assert angle[-1] == pytest.approx(-2 * math.pi)           # one full turn, clockwise
    assert_allclose(circle[:, 2], -2.0 * (-angle) / (2 * math.pi), atol=1e-9)   # helix
    half = pts[len(circle):]                                  # G90.1: centre at (0, 0)
    assert_allclose(np.hypot(half[:, 0], half[:, 1]), 10.0, atol=1e-9)
    assert half[len(half) // 2, 1] > 9.9                      # ccw from +X over +Y


@pytest.mark.parametrize('plane, move, centre, expect', [
    # G18 (ZX, seen from +Y): G3 turns from +Z towards +X; G19 (YZ, seen from +X): from +Y
    # towards +Z.
    ('G18', 'G3 X10 Z0 I0 K-10', 'K', (5 * math.sqrt(2), 0.0, 5 * math.sqrt(2))),
    ('G19', 'G3 Y0 Z10 J-10 K0', 'J', (0.0, 5 * math.sqrt(2), 5 * math.sqrt(2))),
])
def test_arcs_in_the_other_planes(ch3, plane, move, centre, expect):
    start = 'G0 X0 Y0 Z10\n' if plane == 'G18' else 'G0 X0 Y10 Z0\n'
    prog = run(ch3, f'{start}{plane} G1 F600 X0\n{move}\nM30\n')
    pts = _arc_points(prog, 0) * 1e3             # the start, then the chords
    mid = pts[np.argmin(np.abs(np.linalg.norm(pts - pts[0], axis=1)
                               - np.linalg.norm(pts - pts[-1], axis=1)))]
    assert_allclose(mid, expect, atol=0.05)
    assert_allclose(np.linalg.norm(pts, axis=1), 10.0, atol=1e-9)


# --- modal state, units, offsets -------------------------------------------------------

def test_inch_incremental_and_modal_words(ch3):
    prog = run(ch3, 'G20 G0 X1 Y2 Z0.5\nG91 G1 X1 F10\nY-0.5\nG90 X0\nM30\n')
    pts = _arc_points(prog, 0) / 0.0254
    assert_allclose(pts, [[1, 2, 0.5], [2, 2, 0.5], [2, 1.5, 0.5], [0, 1.5, 0.5]],
                    atol=1e-12)
    assert_allclose(prog.feed_rate[1:], 10 * 0.0254 / 60)
    # Work coordinates + the config's G54 offset = fixture coordinates.
    assert_allclose(prog.toolpath.points[0], [0.0254, 0.0508, 0.15 + 0.0127], atol=1e-15)


def test_work_offset_from_the_command_line_the_config_or_zero(ch3):
    given = np.array([0.01, -0.02, 0.2])
    prog = run(ch3, 'G0 X0 Y0 Z5\nX1\nM30\n', work_offset=given)
    assert_allclose(prog.toolpath.points[0], given + [0, 0, 0.005])
    assert prog.work_offset_source == 'given'
    assert resolve_work_offset(ch3)[1] == 'config operation.work_offset'
    bare = load_config(CONFIG_DIR / 'deng2006_ch7.yaml')         # no work_offset key
    offset, source = resolve_work_offset(bare)
    assert np.all(offset == 0) and source.startswith('zero')
    with pytest.raises(ValueError, match='3 finite'):
        resolve_work_offset(ch3, np.array([0.0, math.nan, 0.0]))


def test_rapids_never_cut_and_feed_moves_cut_only_in_the_blank(ch3):
    prog = run(ch3, 'G0 X150 Y170 Z5\nZ-5\nG1 Y163 F6000\nY-160\nG0 Z5\n'
                    'G1 X150 Y0 Z-20\nM30\n')
    # In air, into the part, along it, the retract, then a rapid-speed plunge is a feed
    # move through the part.
    assert prog.toolpath.cutting.tolist() == [False, False, False, True, False, True]
    t = prog.toolpath.time_from_start
    assert t[1] - t[0] == pytest.approx(0.010 / tp.RAPID_RATE)
    assert t[3] - t[2] == pytest.approx(0.323 / 0.1)


def test_passes_default_rule_and_markers(ch3):
    cut = 'G0 X150 Y170 Z5\nZ-5\nG1 Y-170 F6000\nG0 Z5\n'
    again = 'G0 X137.3 Y170\nZ-5\nG1 Y-170\nG0 Z5\n'
    prog = run(ch3, cut + again + 'G0 X0 Y0\nM30\n')
    # Pass 0 the start; the leading rapids belong to the pass they lead to, the retract
    # to the pass it leaves, the final park move to the last pass.
    assert prog.toolpath.pass_index.tolist() == [0, 1, 1, 1, 2, 2, 2, 2, 2]
    assert prog.passes == 2
    marked = run(ch3, cut.replace('G1 Y-170 F6000', 'G1 Y0 F6000\n(PASS)\nG1 Y-170')
                 + '(PASS two)\n' + again + 'M30\n')
    assert marked.toolpath.pass_index.tolist() == [0, 1, 1, 2, 2, 3, 3, 3, 3]
    assert marked.line[4] == 9       # the retract (HEAD + 6th line) is in pass 2


def test_nominal_feed_and_speed_and_per_pass_conditions(ch3):
    from fixture_nodes.model.machining.milling import MillingCondition
    prog = run(ch3, 'G0 X150 Y170 Z5\nZ-5\nG1 Y100 F3000\nY-170 F6000\nG0 Z5\n'
                    'S3000\nG0 X137.3 Y-170\nZ-5\nG1 Y0 F1200\nG0 Z5\nM30\n')
    path = prog.toolpath
    assert path.feed_rate == pytest.approx(0.1) and path.spindle_speed == pytest.approx(
        2500 * math.pi / 30)
    assert any('spindle speed changes to 3000 rpm' in w for w in prog.warnings)
    base = MillingCondition.from_operation(ch3.operation)
    second = prog.condition(base, 2)
    assert second.spindle_speed == pytest.approx(3000 * math.pi / 30)
    assert second.feed_per_tooth == pytest.approx(0.02 * 2 * math.pi / (4 * 100 * math.pi))
    assert_allclose(second.feed_direction, [0, 1, 0])
    first = prog.condition(base, 1)
    assert_allclose(first.feed_direction, [0, -1, 0])
    assert first.feed_per_tooth == pytest.approx(6e-4, rel=1e-9)   # the longest move's F
    assert prog.condition(base, 1, first=True).feed_per_tooth == pytest.approx(3e-4)
    with pytest.raises(ValueError, match='pass 3 has no cutting move'):
        prog.pass_cut(3)


def test_dwell_comments_line_numbers_and_program_end(ch3):
    prog = run(ch3, '%\nO1234 (name)\nN10 G0 X0 Y0 Z5 ; go\nN20 G4 P1.5\n'
                    'N30 G1 X10 F600 (feed)\nM30\nG1 X99\n')
    assert prog.toolpath.time_from_start[-1] == pytest.approx(1.5 + 0.010 / 0.01)
    assert prog.toolpath.points[-1][0] == pytest.approx(0.010)   # nothing after M30


# --- refusals --------------------------------------------------------------------------

@pytest.mark.parametrize('body, line, reason', [
    ('G0 X0 Y0 Z5\nG1 X10 A5 F100\n', 5, 'unsupported word A5: rotary axis A'),
    ('G0 X0 Y0 Z5\nG41 G1 X10 F100\n', 5, 'unsupported G41: cutter radius compensation'),
    ('G0 X0 Y0 Z5\nG81 X10 Z-5 R1\n', 5, 'unsupported G81: canned cycles'),
    ('G0 X0 Y0 Z5\nG7.5 X1\n', 5, 'unsupported G-code G7.5'),
    ('G0 X0 Y0 Z5\nM98 P100\n', 5, 'unsupported M98: subprogram calls'),
    ('G0 X#1 Y0 Z5\n', 4, 'parameters (#) are not supported'),
    ('G0 X0 Y0 Z5\nG1 X10\n', 5, 'feed move without a feed rate'),
    ('G0 X0 Y0 Z5\nG1 F100\nG2 X10 Y0.5 I5 J0\n', 6, 'the end point is not on the arc: '
     'radius 5.0000 mm at the start, 5.0249 mm at the end (they may differ by 0.01 mm)'),
    ('G0 X0 Y0 Z5\nG1 F100\nG2 X10 Y0 I4 J0\n', 6, 'the end point is not on the arc: '
     'radius 4.0000 mm at the start, 6.0000 mm at the end'),
    ('G0 X0 Y0 Z5\nG1 F100\nG2 X10 Y0 R4\n', 6, 'arc radius R4 (4 mm) does not reach the '
     'end point: half the distance to it is 5 mm'),
    ('G0 X0 Y0 Z5\nG1 F100\nG2 X0 Y0 R4\n', 6, 'an R arc cannot be a full circle'),
    ('G0 X0 Y0 Z5\nG1 F100\nG2 X10 Y0 I5 K1\n', 6, 'K is not in the G17 plane'),
    ('T7 M6\n', 4, 'unknown tool T7: '),
    ('G1 X0 Y0 Z5 F100\n', 4, 'the start of this feed move is not known'),
    ('G0 X0 Y0 Z5\nG0 G1 X1\n', 5, 'G0 and G1 on one line (both motion)'),
    ('G0 X0 Y0 Z5\n/G1 X1 F100\n', 5, 'block delete'),
    ('G0 X0 Y0 Z5 (open\n', 4, 'comment "(" is not closed'),
    ('G0 X0 Y0 Z5 X1\n', 4, 'two X words on one line'),
    ('G0 X0 Y0 Z5\nG1 X1 I1 F100\n', 5, 'I only go with arcs'),
    ('G0 X0 Y0 Z5\nG43 H2 Z4\n', 5, 'G43 H2 is not the loaded tool T1'),
    ('G0 X0 Y0 Z5\nG28 Z0\n', 5, 'G28 returns to the machine home'),
    ('G0 X0 Y0 Z5\nG55 X1\n', 5, 'only the G54 work offset is known'),
])
def test_refusals_name_the_file_line_text_and_reason(ch3, body, line, reason):
    error = refused(ch3, body)
    assert error.source == 'test.nc' and error.line == line
    text = (HEAD + body).splitlines()[line - 1]
    assert error.text == text.strip()
    assert reason in error.reason, error.reason
    assert str(error).startswith(f'test.nc, line {line} "{text.strip()}": ')


def test_cut_with_the_spindle_stopped_or_without_a_tool_is_refused(ch3):
    error = refused(ch3, 'G0 X150 Y170 Z-5\nG1 Y0 F6000\n', head='G21 G90\nT1 M6\n')
    assert 'spindle stopped' in error.reason and error.line == 4
    assert 'no tool loaded' in refused(ch3, 'G0 X0 Y0 Z5\nG1 X1 F100\n', head='G21\n').reason
    # In air the spindle may be off.
    prog = run(ch3, 'G0 X0 Y0 Z50\nG1 X10 F100\nM30\n', head='G21\nT1 M6\n')
    assert not prog.toolpath.cutting.any()
    assert 'removes nothing' in prog.warnings[-1]


def test_a_second_tool_after_cutting_is_refused(ch3):
    error = refused(ch3, 'G0 X150 Y170 Z-5\nG1 Y0 F6000\nG0 Z5\nT3 M6\n')
    assert 'a second tool (T3 after T1 cut)' in error.reason and error.line == 7


def test_arc_end_within_the_radius_tolerance_is_accepted(ch3):
    off = ARC_RADIUS_TOLERANCE * 0.5e3           # [mm] half the tolerance
    prog = run(ch3, f'G0 X0 Y0 Z5\nG1 F100\nG2 X{10 + off:.6f} Y0 I5 J0\nM30\n')
    assert prog.toolpath.points[-1][0] == pytest.approx((10 + off) * 1e-3, abs=1e-12)


def test_unreadable_file_and_missing_tool_table(ch3, tmp_path):
    with pytest.raises(GCodeError, match='cannot read'):
        read_program(tmp_path / 'none.nc', TOOLS, ch3)
    with pytest.raises(GCodeError, match='no tool table given'):
        parse_program(HEAD, None, ch3)
