"""Live tool positions matched to a removal schedule: O(log n), monotone, far positions
rejected."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from fixture_nodes.model.machining.geometry import Schedule


class ScheduleTracker:
    """Live lookup of the schedule row for reported tool positions.

    The path (consecutive rows are joined by straight moves) is resampled every
    ``spacing`` [m] into a k-d tree of (point, arc length), so a query is O(log n). The
    arc length never moves backwards: among the points near the reported position, the
    first one at or after the current arc length is taken, and a position that only
    matches earlier points keeps the current row (jitter, or a rapid retracing a plunge).
    """

    def __init__(self, schedule: Schedule, max_distance: float, start_row: int = 0,
                 spacing: float | None = None):
        self.schedule = schedule
        self.max_distance = float(max_distance)
        spacing = spacing or max(self.max_distance / 2, 1e-4)
        pos, arc = schedule.position, schedule.arc_length
        points, s_values = [pos[:1]], [arc[:1]]
        for i in range(1, len(pos)):
            n = max(1, int(math.ceil((arc[i] - arc[i - 1]) / spacing)))
            f = np.arange(1, n + 1) / n
            points.append(pos[i - 1] + np.outer(f, pos[i] - pos[i - 1]))
            s_values.append(arc[i - 1] + f * (arc[i] - arc[i - 1]))
        self.points = np.vstack(points)
        self.arc = np.concatenate(s_values)
        self.tree = cKDTree(self.points)
        self.row = int(start_row)
        self.s = float(arc[self.row])
        self._tolerance = spacing

    def update(self, position: np.ndarray) -> tuple[int, float]:
        """Advance along the path to ``position`` [m]. Returns (row, distance [m]): the
        last schedule row completed at that point, and the distance from the path. A
        distance above ``max_distance`` means the position was not used."""
        position = np.asarray(position, dtype=float)
        best, _ = self.tree.query(position)
        if not best <= self.max_distance:
            return self.row, float(best)
        near = np.asarray(self.tree.query_ball_point(position, best + self._tolerance))
        near = near[self.arc[near] >= self.s - self._tolerance]
        if near.size:
            # Candidates can lie on several stretches of the path that pass the same place
            # (a plunge retraced by a later pass): keep the first stretch ahead, and in it
            # the point nearest the reported position.
            near = near[np.argsort(self.arc[near])]
            breaks = np.flatnonzero(np.diff(self.arc[near]) > 2.5 * self._tolerance)
            first = near[:breaks[0] + 1] if breaks.size else near
            dist = np.linalg.norm(self.points[first] - position, axis=1)
            self.s = max(self.s, float(self.arc[first[int(np.argmin(dist))]]))
            self.row = max(self.row, int(np.searchsorted(self.schedule.arc_length, self.s,
                                                         side='right')) - 1)
        return self.row, float(best)

    def advance(self, position: np.ndarray) -> tuple[int | None, float]:
        """:meth:`update`, reporting progress only: (the row completed at ``position`` if
        it is a later one than before, else None; the distance [m] from the path)."""
        before = self.row
        row, distance = self.update(position)
        return (row if row != before else None), distance
