"""Contact frames and the configuration matrix [S] against rigid-body kinematics."""

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.kinematics import configuration_matrix, contact_frame


@pytest.mark.parametrize('normal', [[1, 0, 0], [0, 0, -1], [0.6, 0.8, 0], [1, 1e-9, 0],
                                    [0.577, 0.577, 0.578]])
def test_contact_frame_orthonormal_right_handed(normal):
    n = np.asarray(normal, dtype=float)
    n /= np.linalg.norm(n)
    frame = contact_frame(n)
    assert_allclose(frame.T @ frame, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    assert_allclose(frame[:, 2], n, atol=1e-12)


def test_configuration_matrix_is_rigid_body_kinematics(ch3):
    rng = np.random.default_rng(1)
    cg = np.array([0.01, -0.02, 0.03])
    s = configuration_matrix(ch3.positions, ch3.normals, cg)
    q = rng.normal(size=6) * 1e-5
    d = (s.T @ q).reshape(-1, 3)
    for i, e in enumerate(ch3.elements):
        u = q[:3] + np.cross(q[3:], e.position - cg)     # small-motion displacement
        assert_allclose(d[i], contact_frame(e.normal).T @ u, atol=1e-18)
