"""Contact frames and the configuration matrix [S] against rigid-body kinematics."""

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.kinematics import (
    configuration_matrix,
    contact_configuration_matrix,
    contact_frame,
)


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


def test_configuration_matrix_is_the_blocks_of_every_contact():
    """The all-contacts-at-once [S] equals eq. 3.20's block per contact, for normals that
    are not unit length and normals with tied smallest components."""
    rng = np.random.default_rng(7)
    normals = np.vstack((rng.normal(size=(9, 3)) * 3.0, [[0, 0, 2.0], [1, 1, 0], [1, 1, 1]]))
    positions = rng.normal(size=(12, 3)) * 0.1
    cg = np.array([0.02, 0.01, -0.03])
    blocks = [contact_configuration_matrix(p - cg, contact_frame(n))
              for p, n in zip(positions, normals, strict=True)]
    assert_allclose(configuration_matrix(positions, normals, cg), np.hstack(blocks),
                    rtol=0, atol=1e-15)
    with pytest.raises(ValueError, match='must both be'):
        configuration_matrix(positions, normals[:5])
