"""Contact frames and the configuration matrix [S] (thesis Section 3.4.2, Appendix A.1)."""

import numpy as np

# Below this |n . axis| the global axis is used as the seed of the contact x axis.
_SEED_AXES = np.eye(3)


def contact_frame(normal: np.ndarray) -> np.ndarray:
    """Return the 3x3 matrix [s_x s_y s_z] of contact axes (columns) in the fixture frame.

    z_i is the given inward normal of the workpiece (unit length). x_i is the projection
    of the global axis least aligned with z_i onto the tangent plane, so the frame is well
    defined and continuous for every normal; y_i = z_i x x_i completes a right-handed frame.
    """
    z = np.asarray(normal, dtype=float)
    z = z / np.linalg.norm(z)
    seed = _SEED_AXES[int(np.argmin(np.abs(z)))]
    x = seed - np.dot(seed, z) * z
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    return np.column_stack((x, y, z))


def contact_configuration_matrix(position: np.ndarray, frame: np.ndarray) -> np.ndarray:
    """[S_i] of one contact, 6x3 (eq. 3.20): [[s_x s_y s_z], [p x s_x, p x s_y, p x s_z]].

    ``position`` [m] is the contact point relative to the workpiece CG (fixture axes);
    ``frame`` is the output of :func:`contact_frame`. d_i = [S_i]^T q maps the workpiece
    motion q = (translation [m], small rotation [rad]) at the CG to the contact
    displacement in the contact frame.
    """
    p = np.asarray(position, dtype=float)
    return np.vstack((frame, np.cross(p, frame.T).T))


def configuration_matrix(positions: np.ndarray, normals: np.ndarray,
                         center_of_mass: np.ndarray | None = None) -> np.ndarray:
    """Configuration matrix [S] of the system, 6 x 3(L+C) (eq. 3.21, A.1.8).

    ``positions`` and ``normals`` are (L+C) x 3 in the fixture frame [m]; the moment
    arms are taken about ``center_of_mass`` [m] (the fixture origin when omitted).
    Columns 3i..3i+2 belong to contact i, in the order x_i, y_i, z_i: the blocks of
    :func:`contact_configuration_matrix` with the frames of :func:`contact_frame`, computed
    for every contact at once (the studies and the clamp planner build [S] per case).
    """
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    normals = np.atleast_2d(np.asarray(normals, dtype=float))
    if positions.shape != normals.shape or positions.shape[1:] != (3,):
        raise ValueError(f'positions {positions.shape} and normals {normals.shape} must both '
                         'be (L+C) x 3')
    cg = np.zeros(3) if center_of_mass is None else np.asarray(center_of_mass, dtype=float)
    z = normals / np.sqrt(np.einsum('ij,ij->i', normals, normals))[:, None]
    seed = _SEED_AXES[np.argmin(np.abs(z), axis=1)]
    x = seed - np.einsum('ij,ij->i', seed, z)[:, None] * z
    x /= np.sqrt(np.einsum('ij,ij->i', x, x))[:, None]
    y = _cross(z, x)
    axes = np.stack((x, y, z), axis=1)               # (n, 3 axes, 3 components)
    arm = (positions - cg)[:, None, :]
    moments = _cross(np.broadcast_to(arm, axes.shape), axes)
    n = positions.shape[0]
    # Column 3i + k: (s_k, p x s_k) of contact i.
    return np.concatenate((axes, moments), axis=2).reshape(3 * n, 6).T.copy()


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a x b over the last axis (np.cross without its per-call axis handling, which costs
    more than the product for 3-vectors)."""
    out = np.empty(np.broadcast_shapes(a.shape, b.shape))
    out[..., 0] = a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1]
    out[..., 1] = a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2]
    out[..., 2] = a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0]
    return out
