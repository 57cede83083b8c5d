"""Dynamic clamping's passes (model.clamping.passes): which pass the tool is on, when a
pass's cutting move is over, and the measured forces joined into steady-cut segments."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.clamping import (
    ForceSegmentCollector,
    MIN_SEGMENT_SAMPLES,
    PassEvents,
    PassTracker,
    SEGMENT_TEETH,
)
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.coefficient_fit import fit_measured_forces
from fixture_nodes.model.machining.milling import (
    CuttingCoefficients,
    milling_forces,
    MillingCondition,
    PRESETS,
)
from fixture_nodes.model.machining.toolpath import pocketing, step_milling

from conftest import CONFIG_DIR

RATE, BATCH = 10_000.0, 100           # [Hz] dynamometer, samples per batch
DT = 1.0 / RATE


@pytest.fixture(scope='module')
def cut():
    """The Ch. 3 fixture, three step-milling passes: waypoints 1-3 are pass 1 (plunge,
    cut along -Y, retract), 4-7 pass 2 (rapid, plunge, cut, retract), 8-11 pass 3."""
    config = load_config(CONFIG_DIR / 'deng2006_ch3.yaml')
    path = step_milling(config, 3 * 0.0127, 0.005, 0.0127, 0.005)
    schedule = geo.build_schedule(config, path, increment=1.0)
    assert list(np.flatnonzero(path.cutting)) == [2, 6, 10]
    return config, path, schedule, MillingCondition.from_operation(config.operation)


def along(path, move, f):
    """The point at fraction ``f`` of ``move`` (from waypoint move - 1 to move)."""
    a, b = path.points[move - 1], path.points[move]
    return a + f * (b - a)


def walk(tracker, path, fractions=(0.25, 0.5, 0.75, 1.0)):
    """The tool along the whole path: [(move, fraction, events)] of every position."""
    out = [(0, 1.0, tracker.tool_at(path.points[0]))]
    for move in range(1, len(path.points)):
        for f in fractions:
            out.append((move, f, tracker.tool_at(along(path, move, f))))
    return out


def test_pass_changes_and_the_fit_decision_along_the_path(cut):
    _, path, schedule, _ = cut
    tracker = PassTracker(path, schedule)
    assert tracker.current_pass == 0 and tracker.cutting_move is None
    steps = walk(tracker, path)
    entered = [(m, f, e.entered) for m, f, e in steps if e.entered is not None]
    left = [(m, f, e.cut_left) for m, f, e in steps if e.cut_left is not None]
    # A pass is entered with its first move: pass 1 at the start (its plunge is cut next),
    # pass k > 1 when the previous retract is complete (the rapid to pass k is cut next).
    assert entered == [(0, 1.0, 1), (3, 1.0, 2), (7, 1.0, 3)]
    # The cutting move of pass k is left when the tool reaches its end: fit pass k.
    assert left == [(2, 1.0, 1), (6, 1.0, 2), (10, 1.0, 3)]
    order = [e for _, _, ev in steps for e in (('fit', ev.cut_left), ('plan', ev.entered))
             if e[1] is not None]
    assert order.index(('fit', 1)) < order.index(('plan', 2))
    assert tracker.current_pass == 3


def test_a_fit_is_due_only_when_the_tool_stops_cutting(cut):
    config = cut[0]
    # A pocket level: plunge and three zig-zag passes and the contour, all cutting moves,
    # then the retract. The passes change while the tool cuts; the forces are fitted once
    # the tool leaves the material, after the contour (pass 4).
    path = pocketing(config, np.array([0.05, 0.0]), np.array([0.05, 0.05]), 0.005, 0.005,
                     0.015)
    assert list(path.cutting[1:]) == [True] * 10 + [False]
    tracker = PassTracker(path, geo.build_schedule(config, path, increment=1.0))
    steps = walk(tracker, path)
    assert [e.entered for _, _, e in steps if e.entered] == [1, 2, 3, 4]
    assert [(m, f, e.cut_left) for m, f, e in steps if e.cut_left] == [(10, 1.0, 4)]


def test_the_cutting_move_is_known_only_on_a_cutting_move(cut):
    _, path, schedule, _ = cut
    tracker = PassTracker(path, schedule)
    moves = []
    for move in (1, 2, 3, 4, 5, 6):
        tracker.tool_at(along(path, move, 0.5))
        moves.append(tracker.cutting_move)
    assert moves == [None, 2, None, None, None, 6]


def test_passes_only_move_forward(cut):
    _, path, schedule, _ = cut
    tracker = PassTracker(path, schedule)
    # The geometry node reports pass 2 before any tool position arrives.
    assert tracker.pass_reported(2) == PassEvents(entered=2)
    # Positions on pass 1 (behind the reported pass) track the move but enter no pass.
    events = [tracker.tool_at(along(path, m, 0.5)) for m in (1, 2)]
    assert all(e.entered is None for e in events) and tracker.current_pass == 2
    assert tracker.cutting_move == 2
    assert tracker.pass_reported(1) == PassEvents() and tracker.pass_reported(2) == PassEvents()
    assert tracker.pass_reported(3) == PassEvents(entered=3)
    # A position back on an earlier stretch of the path moves nothing back.
    tracker.tool_at(along(path, 6, 0.5))
    assert tracker.cutting_move == 6
    assert tracker.tool_at(along(path, 2, 0.5)) == PassEvents()
    assert tracker.cutting_move == 6


def test_positions_off_the_path_change_nothing(cut):
    _, path, schedule, _ = cut
    tracker = PassTracker(path, schedule, max_distance=0.005)
    tracker.tool_at(along(path, 2, 0.5))
    for p in (along(path, 2, 0.6) + [0.0, 0.0, 0.006], np.array([np.nan, 0.0, 0.1]),
              along(path, 3, 0.5) + [0.05, 0.0, 0.0]):
        assert tracker.tool_at(p) == PassEvents()
        assert tracker.cutting_move == 2 and tracker.current_pass == 1
    # 4 mm off the path is near enough.
    assert tracker.tool_at(along(path, 3, 0.5) + [0.004, 0.0, 0.0]) == PassEvents(cut_left=1)


def test_a_new_path_starts_before_its_first_pass(cut):
    config, path, schedule, _ = cut
    old = PassTracker(path, schedule)
    walk(old, path)
    assert old.current_pass == 3
    # The next operation: two passes one stepover further in.
    other = step_milling(config, 2 * 0.0127, 0.005, 0.0127, 0.005)
    new = PassTracker(other, geo.build_schedule(config, other, increment=1.0))
    assert new.current_pass == 0 and new.cutting_move is None
    steps = walk(new, other)
    assert [e.entered for _, _, e in steps if e.entered] == [1, 2]
    assert [e.cut_left for _, _, e in steps if e.cut_left] == [1, 2]
    assert old.current_pass == 3


def _steady(n, amplitude, seed=0):
    """(n, 3) forces [N] of RMS ~amplitude (steady cutting with 1 % noise)."""
    rng = np.random.default_rng(seed)
    return amplitude * (np.array([0.6, 0.64, 0.48]) + 0.01 * rng.normal(size=(n, 3)))


def _batches(collector, move, t0, count, amplitude=100.0, n=BATCH, dt=DT):
    """``count`` contiguous batches on ``move`` from ``t0`` [s]; returns the next stamp."""
    for k in range(count):
        collector.add(move, t0 + k * n * dt, dt, _steady(n, amplitude, seed=k))
    return t0 + count * n * dt


def test_contiguous_batches_are_joined_into_runs_of_segment_teeth(cut):
    _, path, _, condition = cut
    collector = ForceSegmentCollector(path, condition)
    # Tooth period 6 ms: a run is joined up to >= 4 x 6 = 24 ms, i.e. 3 batches of 10 ms.
    assert SEGMENT_TEETH * condition.tooth_period == pytest.approx(0.024, rel=1e-6)
    t0 = 1234.5678
    _batches(collector, 2, t0, 9)
    segments = collector.segments([1], per_pass=100)
    assert [s.force.shape[0] for s in segments] == [300, 300, 300]
    assert [s.pass_index for s in segments] == [1, 1, 1]
    times = np.concatenate([s.times for s in segments])
    assert_allclose(times, t0 + np.arange(900) * DT, rtol=0, atol=1e-9)
    # The engagement of the pass, fed along its cutting move (-Y).
    assert_allclose(segments[0].condition.feed_direction, [0.0, -1.0, 0.0], atol=1e-12)
    assert segments[0].condition.radial_depth == condition.radial_depth


def test_a_gap_another_rate_or_another_move_starts_a_new_run(cut):
    _, path, _, condition = cut
    collector = ForceSegmentCollector(path, condition)
    t = _batches(collector, 2, 10.0, 1)
    t = _batches(collector, 2, t + 10 * DT, 1)           # 1 ms gap: a new run
    t = _batches(collector, 2, t + 0.4 * DT, 1)          # within half a period: joined
    _batches(collector, 2, t, 1, dt=DT / 2)              # another sample period: a new run
    _batches(collector, 6, 20.0, 2)                      # pass 2's cutting move
    assert collector.passes == [1, 2]
    assert [s.force.shape[0] for s in collector.segments([1], 100)] == [100, 200, 100]
    (second,) = collector.segments([2], 100)
    assert second.force.shape[0] == 200 and second.pass_index == 2


def test_the_steady_cut_is_selected_per_pass(cut):
    _, path, _, condition = cut
    collector = ForceSegmentCollector(path, condition)
    # Entry (30 % of the full force), eight runs of full engagement, exit (50 %).
    t = 0.0
    for amplitude in [30.0] + [100.0] * 8 + [50.0]:
        t = _batches(collector, 2, t, 3, amplitude) + 1.0
    segments = collector.segments([1], per_pass=100)
    assert len(segments) == 8
    assert all(np.sqrt(np.mean(np.sum(s.force ** 2, axis=1))) > 90.0 for s in segments)
    # At most per_pass of them, spread over the pass: the first and the last full runs.
    few = collector.segments([1], per_pass=2)
    assert [s.times[0] for s in few] == [segments[0].times[0], segments[-1].times[0]]


def test_runs_too_short_to_fit_are_left_out(cut):
    _, path, _, condition = cut
    collector = ForceSegmentCollector(path, condition)
    collector.add(2, 0.0, DT, _steady(MIN_SEGMENT_SAMPLES - 1, 100.0))
    assert collector.passes == [1] and collector.segments([1], 12) == []
    collector.add(2, 1.0, DT, _steady(MIN_SEGMENT_SAMPLES, 100.0))
    assert [s.force.shape[0] for s in collector.segments([1], 12)] == [MIN_SEGMENT_SAMPLES]


def test_a_fit_uses_the_last_passes_and_forgets_older_ones(cut):
    _, path, _, condition = cut
    collector = ForceSegmentCollector(path, condition)
    for pass_index, move in ((1, 2), (2, 6), (3, 10)):
        _batches(collector, move, 10.0 * pass_index, 6)
    after_two = collector.segments_for_fit(2, fit_passes=1, per_pass=12)
    assert {s.pass_index for s in after_two} == {2} and len(after_two) == 2
    assert collector.passes == [2, 3]                     # pass 1 is never fitted again
    after_three = collector.segments_for_fit(3, fit_passes=2, per_pass=12)
    assert sorted({s.pass_index for s in after_three}) == [2, 3]
    assert collector.segments_for_fit(3, fit_passes=1, per_pass=1)[0].pass_index == 3
    assert collector.passes == [3]


@pytest.mark.parametrize('move, dt, force, reason', [
    (3, DT, np.ones((10, 3)), 'not a cutting move'),
    (2, 0.0, np.ones((10, 3)), 'sample period'),
    (2, DT, np.ones((10, 2)), '(n, 3)'),
    (2, DT, np.full((10, 3), np.nan), 'NaN'),
])
def test_bad_batches_are_refused_with_a_reason(cut, move, dt, force, reason):
    _, path, _, condition = cut
    collector = ForceSegmentCollector(path, condition)
    with pytest.raises(ValueError, match=reason.replace('(', r'\(').replace(')', r'\)')):
        collector.add(move, 0.0, dt, force)
    assert collector.passes == []


def test_the_segments_give_the_coefficients_the_cut_was_made_with(cut):
    _, path, _, condition = cut
    truth = CuttingCoefficients(*(PRESETS['al7075_t6_carbide'].as_array()
                                  * np.array([0.8, 0.9, 0.8, 1.2, 0.8, 1.5])))
    cutting = dataclasses.replace(condition, coefficients=truth,
                                  feed_direction=np.array([0.0, -1.0, 0.0]))
    collector = ForceSegmentCollector(path, condition)
    rng = np.random.default_rng(3)
    t0 = 1234.5678                   # a clock unrelated to the tooth phase
    for k in range(60):
        t = t0 + (k * BATCH + np.arange(BATCH)) * DT
        force, _ = milling_forces(cutting, t - 0.01234)
        collector.add(2, t[0], DT, force + rng.normal(0.0, 5.0, force.shape))
    fit = fit_measured_forces(collector.segments_for_fit(1, 3, 12))
    assert fit.passes == (1,) and fit.relative_residual < 0.1
    assert_allclose(fit.coefficients.as_array()[:3], truth.as_array()[:3], rtol=0.03)
