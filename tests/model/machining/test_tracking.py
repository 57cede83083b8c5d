"""The schedule tracker: monotone under jitter, far positions reported and not used;
advance() reports only later rows."""

import numpy as np
import pytest

from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.model.machining.tracking import ScheduleTracker


def test_tracker_is_monotone_and_rejects_far_positions(ch3):
    path = tp.step_milling(ch3, 0.0381, 0.005, 0.0127, 0.005)
    schedule = geo.build_schedule(ch3, path)
    tracker = ScheduleTracker(schedule, max_distance=0.002)
    rows = []
    rng = np.random.default_rng(3)
    t = np.linspace(0, path.time_from_start[-1], 2000)
    positions = np.column_stack([np.interp(t, path.time_from_start, c) for c in path.points.T])
    for p in positions + rng.normal(scale=2e-4, size=positions.shape):
        row, distance = tracker.update(p)
        assert distance < 0.002
        rows.append(row)
    rows.append(tracker.update(positions[-1])[0])
    assert np.all(np.diff(rows) >= 0)
    assert rows[-1] == len(schedule) - 1
    # The pass reached at each sampled time is the planned one.
    mid = len(t) // 2
    expected_row = np.searchsorted(schedule.time, t[mid], side='right') - 1
    assert abs(rows[mid] - expected_row) <= 1
    # Jitter backwards does not move back; a far position is reported and not used.
    row, _ = tracker.update(positions[10])
    assert row == rows[-1]
    row, distance = tracker.update(np.array([1.0, 1.0, 1.0]))
    assert distance > 0.5 and row == rows[-1]


def test_tracker_advance_reports_only_later_rows(ch3):
    path = tp.step_milling(ch3, 0.0254, 0.005, 0.0127, 0.005)
    schedule = geo.build_schedule(ch3, path, increment=1.0)
    tracker = ScheduleTracker(schedule, max_distance=0.002)
    mid = path.points[2] * 0.5 + path.points[1] * 0.5
    assert tracker.advance(path.points[1]) == (1, 0.0)
    assert tracker.advance(mid)[0] is None                  # still on row 1's successor
    assert tracker.advance(path.points[2])[0] == 2
    assert tracker.advance(path.points[1])[0] is None       # behind: no row, none back
    row, distance = tracker.advance(path.points[3] + [0.0, 0.0, 0.01])
    assert row is None and distance == pytest.approx(0.01) and tracker.row == 2
