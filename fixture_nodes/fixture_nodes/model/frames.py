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
import math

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
    # (x, y, z, w) of ``rotation`` when it is known already (the pose's closed form).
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


def rotation_vector_quaternion(r) -> tuple[float, float, float, float]:
    """(x, y, z, w) of the rotation by the rotation vector ``r`` (3,) [rad]: the axis
    r / |r| by the angle |r|, q = (sin(|r|/2) r / |r|, cos(|r|/2)); below 1e-3 rad the
    factor sin(|r|/2) / |r| is its Taylor series 1/2 - |r|^2/48 + |r|^4/3840 (as scipy's
    Rotation.from_rotvec, to rounding)."""
    x, y, z = (float(v) for v in r)
    angle = math.sqrt(x * x + y * y + z * z)
    if angle <= 1e-3:
        a2 = angle * angle
        scale = 0.5 - a2 / 48 + a2 * a2 / 3840
    else:
        scale = math.sin(angle / 2) / angle
    return x * scale, y * scale, z * scale, math.cos(angle / 2)


def quaternion_matrix(quaternion) -> np.ndarray:
    """The (3, 3) rotation matrix of the unit quaternion (x, y, z, w)."""
    return np.array(_matrix_rows(*quaternion))


def _matrix_rows(x: float, y: float, z: float, w: float) -> list[list[float]]:
    x2, y2, z2, w2 = x * x, y * y, z * z, w * w
    xy, zw, xz, yw, yz, xw = x * y, z * w, x * z, y * w, y * z, x * w
    return [[x2 - y2 - z2 + w2, 2 * (xy - zw), 2 * (xz + yw)],
            [2 * (xy + zw), -x2 + y2 - z2 + w2, 2 * (yz - xw)],
            [2 * (xz - yw), 2 * (yz + xw), -x2 - y2 + z2 + w2]]


def workpiece_pose(motion: np.ndarray, center_of_mass: np.ndarray,
                   magnification: float = 1.0) -> Transform:
    """``fixture`` -> ``workpiece`` for the motion ``q`` (6,) at ``center_of_mass`` [m]:
    rotation R(m r) about the CG and translation m d, with m the ``magnification``.

    In closed form on floats (:func:`rotation_vector_quaternion`, the matrix of
    :func:`quaternion_matrix`): the view computes a pose per motion batch, and scipy's
    Rotation costs ~18 us per pose (its array-API layer) where this costs a few."""
    m = float(magnification)
    q = [m * v for v in np.asarray(motion, dtype=float).tolist()]
    d = q[:3]
    quaternion = rotation_vector_quaternion(q[3:6])
    rows = _matrix_rows(*quaternion)
    cg = np.asarray(center_of_mass, dtype=float).tolist()
    translation = [cg[i] + d[i] - (rows[i][0] * cg[0] + rows[i][1] * cg[1]
                                   + rows[i][2] * cg[2]) for i in range(3)]
    return Transform(FIXTURE, WORKPIECE, np.array(translation), np.array(rows),
                     np.array(quaternion))
