"""The machining point M(t) that the cutting wrench acts at (thesis eq. 3.9, Fig. 3.5): the
reported tool tip interpolated to each sample plus the engaged-arc offset."""

from __future__ import annotations

import bisect
import dataclasses
import math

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


def arc_centre_offset(diameter: float, radial_depth: float, side: float,
                      axial_mid: float) -> np.ndarray:
    """M - tool tip [m] in the tool's feed frame (x feed, y tool axis x feed, z tool axis):
    the centre of the engaged arc at mid axial depth (thesis Fig. 3.5).

    ``side`` < 0: the material is on the -y side of the tool (down milling with a
    clockwise spindle), > 0: on the +y side (up milling), 0: a full slot. ``axial_mid`` is
    the height of mid axial depth above the tip [m]. The engaged arc spans the immersion
    angles of :attr:`MillingCondition.engagement`; its centre is on the cutting circle at
    the middle angle.
    """
    r = diameter / 2.0
    ratio = 1.0 - 2.0 * min(max(radial_depth, 0.0), diameter) / diameter
    sweep = math.acos(max(-1.0, min(1.0, ratio)))
    mid = math.pi - sweep / 2.0 if side < 0 else sweep / 2.0
    if side == 0:
        mid = math.pi / 2.0
    return np.array([r * math.sin(mid), r * math.cos(mid), axial_mid])


def engagement_from_chip(diameter: float, chip_centre: np.ndarray, start: np.ndarray,
                         end: np.ndarray, tool_axis: np.ndarray | None = None
                         ) -> np.ndarray:
    """The Fig. 3.5 offset of M from the tool tip (feed frame, see
    :func:`arc_centre_offset`) of a straight cut from ``start`` to ``end`` (tool tip [m])
    that removed material with centroid ``chip_centre`` [m]; NaN when the move is too
    short to have a direction.

    Along a straight cut the removed material is a band across the feed, bounded on one
    side by the cutting circle (|y| = r) and on the other by the wall the previous pass
    left, so its centroid lies mid-band: y_c = -r + a_e / 2 with the material on the -y
    side, r - a_e / 2 on the +y side. This inverts it for the radial depth a_e; the
    centroid's height above the tip is mid axial depth. No operation section needed: the
    engagement comes from the removal itself.
    """
    a = np.array([0.0, 0.0, 1.0]) if tool_axis is None else np.asarray(tool_axis, float)
    move = np.asarray(end, dtype=float) - np.asarray(start, dtype=float)
    move = move - np.dot(move, a) * a
    length = float(np.linalg.norm(move))
    if not length > 1e-9 or not np.all(np.isfinite(chip_centre)):
        return np.full(3, np.nan)
    f = move / length
    c = np.cross(a, f)
    rel = np.asarray(chip_centre, dtype=float) - np.asarray(start, dtype=float)
    y, z = float(rel @ c), float(rel @ a)
    r = diameter / 2.0
    if abs(y) < 1e-3 * r:
        return arc_centre_offset(diameter, diameter, 0.0, z)
    radial = 2.0 * (r - abs(y))
    return arc_centre_offset(diameter, radial, math.copysign(1.0, y), z)


def feed_frame(direction: np.ndarray, tool_axis: np.ndarray) -> np.ndarray:
    """(3, 3) columns: feed f, a x f, tool axis a (fixture frame)."""
    a = np.asarray(tool_axis, dtype=float)
    f = np.asarray(direction, dtype=float)
    return np.column_stack((f, np.cross(a, f), a))
