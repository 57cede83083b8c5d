"""What the 3D view of a cell shows, independent of ROS: every contact with its state and
force, the tool, the rest of the tool path and the clamp setpoints.

A contact is **red** when its window is unstable (lift-off or macro-slip, thesis eq. 3.1),
**amber** when it is stable but has less than ``amber_reserve`` of its static reserve left,
**green** otherwise. The reserve is the margin as a fraction of what the static solution
holds at rest: lift-off ``-liftoff / delta_z`` (the normal approach left, over the static
approach delta_z), macro-slip ``-slip / (mu P)`` (the friction force left, over the static
friction capacity mu P). 1: the margin at rest or more; 0: at the limit.

The contact force is the linearised contact force of the force form of the criterion
(:meth:`fixture_nodes.model.mechanics.stability.StabilityCriteria.contact_forces`) at the
last sample of the window, as the force the element applies to the workpiece.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fixture_nodes.model.kinematics import contact_frame

STICK_COLOUR = (0.10, 0.70, 0.20, 1.0)     # green
NEAR_COLOUR = (1.00, 0.65, 0.00, 1.0)      # amber
UNSTABLE_COLOUR = (0.90, 0.10, 0.10, 1.0)  # red
STATES = ('stick', 'near', 'unstable')


def reserves(liftoff: np.ndarray, slip: np.ndarray, deformation_z: np.ndarray,
             normal_force: np.ndarray, friction: float) -> tuple[np.ndarray, np.ndarray]:
    """The lift-off and slip reserves (fractions of the static reserve, see the module
    docstring) of contacts with margins ``liftoff`` [m] and ``slip`` [N]."""
    liftoff, slip = np.asarray(liftoff, dtype=float), np.asarray(slip, dtype=float)
    with np.errstate(divide='ignore', invalid='ignore'):
        r_lift = -liftoff / np.asarray(deformation_z, dtype=float)
        r_slip = -slip / (friction * np.asarray(normal_force, dtype=float))
    # A contact without static preload has no reserve to lose.
    return np.where(np.isfinite(r_lift), r_lift, 0.0), np.where(np.isfinite(r_slip),
                                                                 r_slip, 0.0)


def classify(status: np.ndarray, reserve: np.ndarray, amber_reserve: float) -> list[str]:
    """'unstable' (status not STICK), 'near' (reserve below ``amber_reserve``) or 'stick'."""
    return ['unstable' if s != 0 else 'near' if r < amber_reserve else 'stick'
            for s, r in zip(np.asarray(status).tolist(), np.asarray(reserve).tolist(),
                            strict=True)]


def colour(state: str) -> tuple[float, float, float, float]:
    """RGBA of a contact state."""
    return {'stick': STICK_COLOUR, 'near': NEAR_COLOUR, 'unstable': UNSTABLE_COLOUR}[state]


@dataclasses.dataclass(frozen=True)
class ContactView:
    name: str
    role: str                   # locator or clamp
    position: np.ndarray        # [m] contact point, fixture frame
    force: np.ndarray           # [N] force of the element on the workpiece, fixture frame
    reserve: float              # [1] the smaller of the lift-off and slip reserves
    state: str                  # stick, near or unstable
    text: str                   # label: name and what it is close to


def contact_frames(normals) -> list[np.ndarray]:
    """The 3x3 contact frame of each inward normal (:func:`~fixture_nodes.model.kinematics.
    contact_frame`), for a caller that draws the same contacts many times."""
    return [contact_frame(n) for n in normals]


def contact_views(names, roles, positions, normals, forces_local, liftoff, slip, status,
                  deformation_z, normal_force, friction: float,
                  amber_reserve: float, frames=None) -> list[ContactView]:
    """One :class:`ContactView` per contact. ``forces_local`` (n, 3) are (Q_x, Q_y, N) in
    the contact frames [N]; the other arrays are per contact (config order). ``frames``:
    the contact frames of ``normals`` if already known (:func:`contact_frames`)."""
    r_lift, r_slip = reserves(liftoff, slip, deformation_z, normal_force, friction)
    reserve = np.minimum(r_lift, r_slip)
    states = classify(status, reserve, amber_reserve)
    positions = np.asarray(positions, dtype=float)
    # Per contact on Python numbers (the view draws 20 arrays per s of data).
    codes = np.asarray(status).tolist()
    lifts, slips, reserve_list = r_lift.tolist(), r_slip.tolist(), reserve.tolist()
    views = []
    for i, name in enumerate(names):
        frame = contact_frame(normals[i]) if frames is None else frames[i]
        force = frame @ np.asarray(forces_local[i], dtype=float)
        if codes[i] == 2:
            what = 'LIFT-OFF'
        elif codes[i] == 1:
            what = 'MACRO-SLIP'
        else:
            what = f'{"lift-off" if lifts[i] <= slips[i] else "slip"} reserve ' \
                   f'{100 * max(reserve_list[i], 0.0):.0f} %'
        views.append(ContactView(name, roles[i], positions[i], force, reserve_list[i],
                                 states[i], f'{name}: {what}'))
    return views


class PathProgress:
    """How far along a tool path (waypoints in order of travel) the tool is: the nearest
    point of the path to each reported position at or after the arc length reached so far
    (a path that passes the same place twice is followed in order, as
    :class:`fixture_nodes.model.machining.tracking.ScheduleTracker` does), searched a few
    segments ahead."""

    def __init__(self, waypoints: np.ndarray, lookahead: int = 64, tolerance: float = 1e-4):
        self.points = np.asarray(waypoints, dtype=float).reshape(-1, 3)
        lengths = np.linalg.norm(np.diff(self.points, axis=0), axis=1)
        self.arc = np.concatenate(([0.0], np.cumsum(lengths)))     # [m] at each waypoint
        self.segment = 0
        self.s = 0.0                                               # [m] arc length reached
        self.lookahead = int(lookahead)
        self.tolerance = float(tolerance)                          # [m] jitter allowed back

    def update(self, position: np.ndarray) -> int:
        """Advance to ``position`` [m]; the index of the segment the tool is on."""
        p = self.points
        if len(p) < 2:
            return 0
        lo = self.segment
        hi = min(len(p) - 1, lo + self.lookahead)
        a, b = p[lo:hi], p[lo + 1:hi + 1]
        ab = b - a
        length2 = np.einsum('ij,ij->i', ab, ab)
        with np.errstate(divide='ignore', invalid='ignore'):
            t = np.einsum('ij,ij->i', np.asarray(position) - a, ab) / length2
        t = np.where(length2 > 0, t, 0.0)
        # Not behind the arc length reached (on the current segment: from there on).
        t_min = np.zeros_like(t)
        if length2[0] > 0:
            t_min[0] = max(0.0, (self.s - self.tolerance - self.arc[lo])) / np.sqrt(length2[0])
        t = np.clip(t, np.minimum(t_min, 1.0), 1.0)
        distance = np.linalg.norm(a + t[:, None] * ab - position, axis=1)
        k = int(np.argmin(distance))
        self.segment = lo + k
        self.s = max(self.s, self.arc[self.segment] + t[k] * np.sqrt(length2[k]))
        return self.segment

    def remaining(self, position: np.ndarray) -> np.ndarray:
        """The rest of the path from ``position``: (k, 3) points [m]."""
        return np.vstack((np.asarray(position, dtype=float)[None],
                          self.points[self.segment + 1:]))
