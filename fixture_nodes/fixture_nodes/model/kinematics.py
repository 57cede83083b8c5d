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
    Columns 3i..3i+2 belong to contact i, in the order x_i, y_i, z_i.
    """
    positions = np.atleast_2d(np.asarray(positions, dtype=float))
    normals = np.atleast_2d(np.asarray(normals, dtype=float))
    cg = np.zeros(3) if center_of_mass is None else np.asarray(center_of_mass, dtype=float)
    blocks = [contact_configuration_matrix(p - cg, contact_frame(n))
              for p, n in zip(positions, normals, strict=True)]
    return np.hstack(blocks)
