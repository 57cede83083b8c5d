"""The machining point M(t) that the cutting wrench acts at (thesis eq. 3.9, Fig. 3.5): the
reported tool tip interpolated to each sample plus the engaged-arc offset."""

from __future__ import annotations

import bisect
import dataclasses

import numpy as np

from fixture_nodes.model.machining.milling import MillingCondition


class MachiningPointTrack:
    """The machining point M(t) of a running operation from the reported tool tip.

    M is the centre of the tool's instantaneous contact area with the workpiece (thesis
    Fig. 3.5, r_m(t) of eq. 3.9): M(t) = p(t) + ``condition.machining_point_offset()``,
    with the tool tip p(t) [m] interpolated linearly between the reported positions and
    the offset turned with the feed direction, which is taken from the tool's motion
    (its component across the tool axis; the condition's direction while the tool has not
    moved). Before the first report p is held; beyond the last one it is extrapolated with
    the last velocity for at most ``max_extrapolation`` [s], then held. Reports may run
    ahead of the queries (a replay); those older than ``keep`` [s] before the latest query
    are forgotten.
    """

    def __init__(self, condition: MillingCondition, keep: float = 1.0,
                 max_extrapolation: float = 0.05, min_travel: float = 1e-6):
        self.condition = condition
        self.keep = float(keep)
        self.max_extrapolation = float(max_extrapolation)
        self.min_travel = float(min_travel)           # [m] shorter moves keep the direction
        self.times: list[float] = []                  # [s] ascending
        self.tips: list[np.ndarray] = []              # [m]
        self.offsets: list[np.ndarray] = []           # [m] M - p after each report
        self._axis = np.asarray(condition.tool_axis, dtype=float)
        self._direction = np.asarray(condition.feed_direction, dtype=float)
        self._offset = condition.machining_point_offset()

    def __len__(self) -> int:
        return len(self.times)

    def add(self, time: float, tip: np.ndarray) -> bool:
        """Report the tool tip at ``time`` [s]; False (ignored) when it is not after the
        previous report."""
        tip = np.asarray(tip, dtype=float)
        if self.times and not time > self.times[-1]:
            return False
        if self.times:
            move = tip - self.tips[-1]
            move = move - np.dot(move, self._axis) * self._axis
            length = float(np.linalg.norm(move))
            if length > self.min_travel:
                direction = move / length
                if not np.allclose(direction, self._direction, atol=1e-9):
                    self._direction = direction
                    self._offset = dataclasses.replace(
                        self.condition, feed_direction=direction).machining_point_offset()
                    self.offsets[-1] = self._offset    # the move starts there
        self.times.append(float(time))
        self.tips.append(tip)
        self.offsets.append(self._offset)
        return True

    def at(self, times: np.ndarray) -> np.ndarray:
        """M [m] at ``times`` [s] (ascending), (N, 3); needs at least one report."""
        if not self.times:
            raise ValueError('no tool position reported yet')
        times = np.atleast_1d(np.asarray(times, dtype=float))
        first = bisect.bisect_right(self.times, times[0] - self.keep) - 1
        if first > 64:                                # forget what no query needs again
            del self.times[:first], self.tips[:first], self.offsets[:first]
        lo = max(bisect.bisect_right(self.times, times[0]) - 1, 0)
        hi = bisect.bisect_left(self.times, times[-1]) + 1
        t = np.asarray(self.times[lo:hi])
        p = np.asarray(self.tips[lo:hi]) + np.asarray(self.offsets[lo:hi])
        if len(t) == 1:
            point = np.broadcast_to(p[0], (times.size, 3)).copy()
        else:
            point = np.column_stack([np.interp(times, t, p[:, j]) for j in range(3)])
        if hi >= len(self.times) and len(self.times) > 1 and times[-1] > self.times[-1]:
            late = times > self.times[-1]
            velocity = (self.tips[-1] - self.tips[-2]) / (self.times[-1] - self.times[-2])
            ahead = np.minimum(times[late] - self.times[-1], self.max_extrapolation)
            point[late] = self.tips[-1] + self.offsets[-1] + ahead[:, None] * velocity
        return point
