"""Dynamic clamping along a tool path (thesis Ch. 7): which pass the tool is on, and the
cutting forces measured on each pass, joined into the steady-cut segments of the
coefficient fit.

The clamp forces of pass k + 1 are planned while pass k is cut (:class:`PassTracker` says
when the tool enters a pass), and planned again on cutting coefficients fitted to the
forces of the passes already cut (:class:`ForceSegmentCollector` keeps them; the tracker
says when a pass's cutting move has been left, so that a fit is due). Plain data: tool
positions [m] and forces [N] in the fixture frame, stamps and sample periods [s].
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fixture_nodes.model.machining.coefficient_fit import ForceSegment, steady_cut
from fixture_nodes.model.machining.geometry import Schedule
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.machining.toolpath import ToolPath
from fixture_nodes.model.machining.tracking import ScheduleTracker

STEADY_FRACTION = 0.8      # a steady-cut segment has >= this x the pass's high RMS force
SEGMENT_TEETH = 4          # consecutive batches are joined to >= this many tooth periods
TRACK_DISTANCE = 0.005     # [m] tool positions farther from the path are not used
MIN_SEGMENT_SAMPLES = 8    # shorter segments are not fitted (fit_measured_forces needs 8)


@dataclasses.dataclass(frozen=True)
class PassEvents:
    """What a tool position or a reported pass means for the planner: ``entered``, a pass
    later than any before (plan the next one); ``cut_left``, the pass whose cutting move
    the tool has just left for a non-cutting one (fit its forces)."""

    entered: int | None = None
    cut_left: int | None = None


class PassTracker:
    """The pass and the move (path segment) of one tool path that the tool is on.

    Two sources: tool positions, matched to the path's removal schedule by a
    :class:`~fixture_nodes.model.machining.tracking.ScheduleTracker` (positions farther
    than ``max_distance`` [m] are not used), and the pass of the geometry node's mass
    properties, which may lag the positions. Passes only move forward. The state belongs
    to the path: a new path (a new operation) gets a new tracker, before its pass 1.
    """

    def __init__(self, path: ToolPath, schedule: Schedule,
                 max_distance: float = TRACK_DISTANCE):
        self.max_distance = float(max_distance)
        self.path, self.schedule = path, schedule
        self._tracker = ScheduleTracker(schedule, self.max_distance)
        self.current_pass = 0      # 0: before the first pass
        self.move = -1             # path segment being cut (its end waypoint); -1: unknown

    @property
    def cutting_move(self) -> int | None:
        """The move being cut if it is a cutting move (its forces are cutting forces),
        else None."""
        if self.move < 0 or not self.path.cutting[self.move]:
            return None
        return self.move

    def tool_at(self, position: np.ndarray) -> PassEvents:
        """The tool tip at ``position`` [m] (fixture frame): the move and the pass of the
        increment being cut there. A position off the path (or NaN) changes nothing."""
        position = np.asarray(position, dtype=float)
        if not np.all(np.isfinite(position)):
            return PassEvents()
        row, distance = self._tracker.update(position)
        if not distance <= self.max_distance:
            return PassEvents()
        s = self.schedule
        ahead = min(row + 1, len(s) - 1)       # the increment being cut (row: completed)
        move, pass_index = int(s.segment[ahead]), int(s.pass_index[ahead])
        previous, self.move = self.move, move
        cutting = self.path.cutting
        left = (int(self.path.pass_index[previous]) if previous >= 0 and move != previous
                and cutting[previous] and not cutting[move] else None)
        return PassEvents(self._enter(pass_index), left)

    def pass_reported(self, pass_index: int) -> PassEvents:
        """The pass of the mass properties (the geometry node's, which may lag the tool
        positions: an earlier pass than the current one changes nothing)."""
        return PassEvents(self._enter(int(pass_index)))

    def _enter(self, pass_index: int) -> int | None:
        if pass_index <= self.current_pass:
            return None
        self.current_pass = pass_index
        return pass_index


@dataclasses.dataclass
class _Run:
    """Consecutive batches of one move: the first stamp [s], the sample period [s], the
    move and the force (n, 3) [N]."""

    t0: float
    dt: float
    move: int
    force: np.ndarray

    @property
    def end(self) -> float:
        return self.t0 + self.force.shape[0] * self.dt


class ForceSegmentCollector:
    """The measured cutting force of every pass of one tool path, for the coefficient fit
    (:func:`~fixture_nodes.model.machining.coefficient_fit.fit_measured_forces`).

    Batches measured on a cutting move are joined while they are contiguous (same move,
    same sample period, the next stamp within half a period of the previous end) into runs
    of at least ``segment_teeth`` tooth periods; of each pass, the runs of steady cutting
    (:func:`~fixture_nodes.model.machining.coefficient_fit.steady_cut` with
    ``steady_fraction``) are its segments. ``condition`` gives the engagement and the
    tooth period (its coefficients are not used); each segment's feed direction is that of
    its move.
    """

    def __init__(self, path: ToolPath, condition: MillingCondition,
                 segment_teeth: float = SEGMENT_TEETH,
                 steady_fraction: float = STEADY_FRACTION):
        self.path = path
        self.condition = condition
        self.run_length = segment_teeth * condition.tooth_period      # [s]
        self.steady_fraction = steady_fraction
        self._runs: dict[int, list[_Run]] = {}

    @property
    def passes(self) -> list[int]:
        """The passes with measured forces (not yet dropped), in order."""
        return sorted(self._runs)

    def add(self, move: int, t0: float, dt: float, force: np.ndarray) -> None:
        """A batch of the force (n, 3) [N] (fixture frame) sampled every ``dt`` [s] from
        ``t0`` [s], measured while the tool was on the cutting ``move``. ValueError names
        what is wrong with it."""
        force = np.asarray(force, dtype=float)
        if not 0 < move < len(self.path.cutting) or not self.path.cutting[move]:
            raise ValueError(f'move {move} is not a cutting move of the path')
        if force.ndim != 2 or force.shape[1] != 3 or force.shape[0] == 0:
            raise ValueError(f'need (n, 3) forces, got {force.shape}')
        if not dt > 0:
            raise ValueError(f'sample period {dt:g} s is not > 0')
        if not np.all(np.isfinite(force)):
            raise ValueError('NaN/inf samples')
        runs = self._runs.setdefault(int(self.path.pass_index[move]), [])
        last = runs[-1] if runs else None
        if last is not None and last.move == move and abs(last.dt - dt) < 1e-3 * dt and \
                abs(last.end - t0) < 0.5 * dt and last.force.shape[0] * dt < self.run_length:
            last.force = np.vstack((last.force, force))
        else:
            runs.append(_Run(float(t0), float(dt), int(move), force))

    def segments(self, passes: list[int], per_pass: int) -> list[ForceSegment]:
        """The steady-cut segments of ``passes``: per pass, at most ``per_pass`` of its
        runs of at least MIN_SEGMENT_SAMPLES samples, those that steady_cut keeps."""
        out = []
        for p in passes:
            runs = [r for r in self._runs.get(p, []) if r.force.shape[0] >= MIN_SEGMENT_SAMPLES]
            if not runs:
                continue
            for i in steady_cut([r.force for r in runs], per_pass, self.steady_fraction):
                r = runs[i]
                a, b = self.path.points[r.move - 1], self.path.points[r.move]
                condition = dataclasses.replace(
                    self.condition, feed_direction=(b - a) / np.linalg.norm(b - a))
                out.append(ForceSegment(condition, r.t0 + np.arange(r.force.shape[0]) * r.dt,
                                        r.force, p))
        return out

    def segments_for_fit(self, pass_index: int, fit_passes: int,
                         per_pass: int) -> list[ForceSegment]:
        """The segments of a fit after ``pass_index``: those of the last ``fit_passes``
        passes measured up to it. Earlier passes are dropped (never fitted again)."""
        done = [p for p in self.passes if p <= pass_index]
        for p in done[:-fit_passes]:
            del self._runs[p]
        return self.segments(done[-fit_passes:], per_pass)
