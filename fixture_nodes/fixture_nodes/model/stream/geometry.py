"""The geometry stream core: reported tool positions along a removal schedule in, the
workpiece's mass properties out (thesis Sections 3.5, 5.3), stamped with the position
that reached them.

A row is output when the tool completes an increment, and again every ``heartbeat`` [s] of
data time while it does not, so that a consumer knows how far the mass properties are
known (its watermark) without waiting for the next increment. Each output carries the
engagement of the increment being cut (thesis Fig. 3.5, from the material it removes:
:func:`~fixture_nodes.model.machining.machining_point.engagement_from_chip`).
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fixture_nodes.model.machining.geometry import Schedule
from fixture_nodes.model.machining.machining_point import engagement_from_chip
from fixture_nodes.model.machining.tracking import ScheduleTracker
from fixture_nodes.model.mechanics.system import MassState
from fixture_nodes.model.stream.inputs import MassInput
from fixture_nodes.model.stream.timeline import NEVER


def schedule_engagement(schedule: Schedule, tool_diameter: float) -> np.ndarray:
    """(n, 3) [m] the Fig. 3.5 offset of M from the tool tip (feed frame) of each row's
    increment; NaN where the increment removes nothing."""
    out = np.full((len(schedule), 3), np.nan)
    for k in np.flatnonzero(schedule.removed_volume > 0):
        if k > 0:
            out[k] = engagement_from_chip(tool_diameter, schedule.machining_point[k],
                                          schedule.position[k - 1], schedule.position[k])
    return out


@dataclasses.dataclass(frozen=True)
class RowOutput:
    """The part after schedule row ``row``, from data time ``stamp`` [ns] on, and the
    engagement of the increment being cut (row + 1; NaN in air)."""

    stamp: int
    row: int
    engagement: np.ndarray


class GeometryStream:
    """Tool positions -> schedule rows (see the module docstring). ``add_position``
    returns the rows to publish and the distance [m] of the position from the path (a
    position farther than ``max_distance`` is not used)."""

    def __init__(self, schedule: Schedule, tool_diameter: float, max_distance: float,
                 heartbeat: float = 0.05, start_row: int = 0):
        self.schedule = schedule
        self.tracker = ScheduleTracker(schedule, max_distance, start_row=start_row)
        self.engagement = schedule_engagement(schedule, tool_diameter)
        self.heartbeat = int(round(heartbeat * 1e9))
        self.row: int | None = None
        self._last = NEVER

    def add_position(self, stamp: int, tip: np.ndarray) -> tuple[list[RowOutput], float]:
        row, distance = self.tracker.update(tip)
        if distance > self.tracker.max_distance:
            return [], distance
        if row == self.row and (self.heartbeat <= 0 or stamp - self._last < self.heartbeat):
            return [], distance
        self.row, self._last = row, stamp
        ahead = row + 1 if row + 1 < len(self.schedule) else row
        return [RowOutput(stamp, row, self.engagement[ahead])], distance


def mass_input(schedule: Schedule, row: int, engagement: np.ndarray) -> MassInput:
    """The MassInput of a schedule row, with the values its MassProperties message carries."""
    return MassInput(MassState(float(schedule.mass[row]),
                               np.array(schedule.center_of_mass[row], dtype=float),
                               np.array(schedule.inertia[row], dtype=float),
                               float(schedule.mass_rate[row]),
                               np.array(schedule.inertia_rate[row], dtype=float)),
                     np.array(schedule.machining_point[row], dtype=float),
                     np.asarray(engagement, dtype=float))
