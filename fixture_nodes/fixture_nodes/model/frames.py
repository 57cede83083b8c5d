"""The frames of the cell, as /tf_static and /tf carry them (REP 103, REP 105 style).

Static, from the fixture config: ``fixture`` -> each sensor frame (the dynamometer and the
accelerometer, at their mounting pose) and ``fixture`` -> ``contact_<name>`` for every
locator and clamp, at its contact point with the axes of the thesis's contact frame
(x_i, y_i, z_i = the inward normal of the workpiece, Section 3.4.2,
:func:`fixture_nodes.model.kinematics.contact_frame`).

Dynamic: ``fixture`` -> ``workpiece``, the predicted rigid-body pose of the workpiece, from
the motion q = (d, r) at the CG (translation [m], small rotation [rad], eq. 3.8): a point
p of the part moves to cg + R(r) (p - cg) + d. The motion is micrometres; for viewing it
is magnified by a factor (the pose of q * magnification). At rest the workpiece frame is
the fixture frame (the contract's frames: the fixture frame is the CG frame of the initial
workpiece in the thesis examples, and the part's geometry is given in it).
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy.spatial.transform import Rotation

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.kinematics import contact_frame

FIXTURE = 'fixture'
WORKPIECE = 'workpiece'


def contact_frame_id(name: str) -> str:
    """The TF frame of a locator or clamp contact: ``contact_<name>``."""
    return f'contact_{name}'


@dataclasses.dataclass(frozen=True)
class Transform:
    """The pose of ``child`` in ``parent``: p_parent = rotation @ p_child + translation."""

    parent: str
    child: str
    translation: np.ndarray     # (3,) [m]
    rotation: np.ndarray        # (3, 3)
    # (x, y, z, w) of ``rotation`` when it is known already (the pose's Rotation).
    known_quaternion: np.ndarray | None = dataclasses.field(default=None, repr=False)

    @property
    def quaternion(self) -> np.ndarray:
        """(x, y, z, w), as geometry_msgs/Quaternion."""
        if self.known_quaternion is not None:
            return self.known_quaternion
        return Rotation.from_matrix(self.rotation).as_quat()


def static_frames(config: FixtureConfig) -> list[Transform]:
    """``fixture`` -> sensors and contact frames: the content of /tf_static."""
    frames = []
    for sensor in config.sensors.values():
        position = np.zeros(3) if sensor.position is None else np.asarray(sensor.position)
        frames.append(Transform(FIXTURE, sensor.frame_id, position.astype(float),
                                sensor.rotation))
    for element in config.elements:
        frames.append(Transform(FIXTURE, contact_frame_id(element.name),
                                np.asarray(element.position, dtype=float),
                                contact_frame(element.normal)))
    return frames


def workpiece_pose(motion: np.ndarray, center_of_mass: np.ndarray,
                   magnification: float = 1.0) -> Transform:
    """``fixture`` -> ``workpiece`` for the motion ``q`` (6,) at ``center_of_mass`` [m]:
    rotation R(m r) about the CG and translation m d, with m the ``magnification``."""
    q = np.asarray(motion, dtype=float) * magnification
    cg = np.asarray(center_of_mass, dtype=float)
    r = Rotation.from_rotvec(q[3:6])
    rotation = r.as_matrix()
    return Transform(FIXTURE, WORKPIECE, cg + q[:3] - rotation @ cg, rotation, r.as_quat())
