"""The frames of the cell: contact frames as the thesis's (z = inward normal), the
workpiece pose as the rigid motion q about the CG."""

import numpy as np
from scipy.spatial.transform import Rotation

from fixture_nodes.model.config import load_config
from fixture_nodes.model.frames import static_frames, workpiece_pose
from fixture_nodes.model.kinematics import configuration_matrix

from conftest import CONFIG_DIR


def test_workpiece_pose_moves_points_as_the_configuration_matrix():
    """A contact point moved by the pose, in its contact frame, is d = [S]^T q (eq. 3.21)
    to first order: the pose and the model agree."""
    config = load_config(CONFIG_DIR / 'deng2006_ch3.yaml')
    cg = np.array([0.01, -0.02, 0.03])
    q = np.array([2e-6, -1e-6, 3e-6, 1e-5, -2e-5, 5e-6])
    pose = workpiece_pose(q, cg)
    positions = np.array([e.position for e in config.elements])
    normals = np.array([e.normal for e in config.elements])
    d_model = (q @ configuration_matrix(positions, normals, cg)).reshape(-1, 3)
    frames = {f.child: f for f in static_frames(config)}
    for i, e in enumerate(config.elements):
        moved = pose.rotation @ e.position + pose.translation
        local = frames[f'contact_{e.name}'].rotation.T @ (moved - e.position)
        np.testing.assert_allclose(local, d_model[i], atol=1e-10)


def test_magnified_pose_and_rest():
    cg = np.array([0.0, 0.0, 0.05])
    rest = workpiece_pose(np.zeros(6), cg)
    np.testing.assert_allclose(rest.translation, 0.0)
    np.testing.assert_allclose(rest.rotation, np.eye(3))
    q = np.array([1e-6, 0, 0, 0, 0, 1e-5])
    pose = workpiece_pose(q, cg, magnification=1000.0)
    np.testing.assert_allclose(Rotation.from_matrix(pose.rotation).as_rotvec(), [0, 0, 1e-2])
    # The CG moves by the magnified translation only.
    np.testing.assert_allclose(pose.rotation @ cg + pose.translation - cg, [1e-3, 0, 0],
                               atol=1e-15)


def test_pose_closed_form_is_scipys_rotation():
    """The closed form of the pose (quaternion and matrix of the rotation vector) is
    scipy's Rotation.from_rotvec to rounding: zero, the Taylor range (micro-radians as
    measured, magnified ones), both sides of its 1e-3 rad switch, large angles and beyond
    pi."""
    from fixture_nodes.model.frames import quaternion_matrix, rotation_vector_quaternion
    rng = np.random.default_rng(7)
    axes = rng.normal(size=(40, 3))
    axes /= np.linalg.norm(axes, axis=1)[:, None]
    angles = [0.0, 1e-12, 1e-6, 3e-5, 1e-3 * (1 - 1e-9), 1e-3, 1e-3 * (1 + 1e-9), 2e-3,
              0.1, 1.0, 3.0, np.pi, 4.0, 6.0]
    vectors = [np.zeros(3)] + [a * axis for a in angles for axis in axes]
    cg = np.array([0.01, -0.02, 0.03])
    for r in vectors:
        expect = Rotation.from_rotvec(r)
        quaternion = rotation_vector_quaternion(r)
        np.testing.assert_allclose(quaternion, expect.as_quat(), rtol=0, atol=1e-15)
        np.testing.assert_allclose(quaternion_matrix(quaternion), expect.as_matrix(),
                                   rtol=0, atol=1e-15)
        q = np.concatenate(([1e-6, -2e-6, 3e-6], r / 1000.0))
        pose = workpiece_pose(q, cg, magnification=1000.0)
        np.testing.assert_allclose(pose.quaternion, expect.as_quat(), rtol=0, atol=1e-15)
        np.testing.assert_allclose(pose.translation,
                                   cg + [1e-3, -2e-3, 3e-3] - expect.as_matrix() @ cg,
                                   rtol=0, atol=1e-15)
    rest = workpiece_pose(np.zeros(6), cg)
    assert np.array_equal(rest.rotation, np.eye(3)) and np.array_equal(rest.quaternion,
                                                                         [0, 0, 0, 1])
