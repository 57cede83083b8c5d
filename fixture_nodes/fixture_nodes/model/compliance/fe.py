"""Workpiece structural stiffness k_w at the contacts by FE unit loads (thesis 5.4, steps
1-6): linear elasticity (scikit-fem), all contacts fixed but one, SuperLU."""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
import math

import numpy as np
from scipy.sparse.linalg import splu

from fixture_nodes.model.compliance.mesh import TetMesh
from fixture_nodes.model.compliance.options import ComplianceError
from fixture_nodes.model.config import Material
from fixture_nodes.model.kinematics import contact_frame


@dataclasses.dataclass(frozen=True)
class Compliance:
    """FE result of one workpiece geometry."""

    stiffness: np.ndarray        # (n, 3) k_xw, k_yw, k_zw [N/m] in each contact's frame
    nodes: int                   # mesh nodes
    elements: int                # tetrahedra
    mesh_volume: float           # [m^3]
    residual: float              # largest relative residual of the solves
    key: str = ''                # geometry hash the result is cached under


def restrained_stiffness(mesh: TetMesh, material: Material, positions: np.ndarray,
                         normals: np.ndarray, patch_radius: float, order: int = 1,
                         names: Sequence[str] | None = None) -> tuple[np.ndarray, float]:
    """Section 5.4 steps 2-6 on a mesh: (n, 3) k_w [N/m] per contact and direction of its
    frame (x_i, y_i, z_i), and the largest relative residual of the linear solves."""
    from skfem import (
        asm,
        Basis,
        ElementTetP1,
        ElementTetP2,
        ElementVector,
        FacetBasis,
        LinearForm,
        MeshTet,
    )
    from skfem.models.elasticity import lame_parameters, linear_elasticity

    positions = np.asarray(positions, dtype=float).reshape(-1, 3)
    normals = np.asarray(normals, dtype=float).reshape(-1, 3)
    n = len(positions)
    names = list(names) if names is not None else [f'contact {i + 1}' for i in range(n)]
    if n < 2:
        raise ComplianceError('the FE compliance needs at least two contacts (one loaded, '
                              'the others fixed)')
    m = MeshTet(np.ascontiguousarray(mesh.points.T), np.ascontiguousarray(mesh.tets.T))
    element = ElementVector(ElementTetP1() if order == 1 else ElementTetP2())
    basis = Basis(m, element)
    stiff = asm(linear_elasticity(*lame_parameters(material.youngs_modulus,
                                                   material.poisson_ratio)), basis).tocsr()
    facets = m.boundary_facets()
    corners = m.p[:, m.facets[:, facets]]                      # (3, 3 corners, nf)
    centroid = corners.mean(axis=1).T
    normal = np.cross((corners[:, 1] - corners[:, 0]).T, (corners[:, 2] - corners[:, 0]).T)
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    patches, loads, fixed = [], [], []
    for i in range(n):
        near = np.linalg.norm(centroid - positions[i], axis=1) <= patch_radius
        flat = np.abs(normal @ normals[i]) >= 0.9
        patch = facets[near & flat]
        off = (np.abs((centroid[near & flat] - positions[i]) @ normals[i]).min()
               if patch.size else math.inf)
        if patch.size and off > max(1e-4, 0.02 * patch_radius):
            raise ComplianceError(f'{names[i]}: the contact is {off * 1e3:.2f} mm off the '
                                  f'workpiece surface (cut away?)')
        if patch.size == 0:
            raise ComplianceError(
                f'{names[i]}: no mesh face within patch_radius {patch_radius * 1e3:.2f} mm '
                f'of the contact on its face: the contact is not on the current workpiece '
                f'surface (cut away?) or the mesh is too coarse there')
        patches.append(patch)
        fb = FacetBasis(m, element, facets=patch)
        frame = contact_frame(normals[i])
        cols = []
        for d in range(3):
            s = frame[:, d]
            form = LinearForm(lambda v, w, s=s: v[0] * s[0] + v[1] * s[1] + v[2] * s[2])
            cols.append(asm(form, fb))
        # A unit traction integrates to the patch area along s: divide by it, so that the
        # load is a unit total force and F . u is the patch's mean displacement along s.
        loads.append(np.column_stack(cols) / _patch_area(m, patch))
        fixed.append(basis.get_dofs(facets=patch).all())
    k_w = np.empty((n, 3))
    worst = 0.0
    for i in range(n):
        dofs = np.unique(np.concatenate([fixed[j] for j in range(n) if j != i]))
        free = np.setdiff1d(np.arange(basis.N), dofs)
        kff = stiff[free][:, free].tocsc()
        try:
            # K is symmetric: a symmetric ordering halves the fill and the time.
            lu = splu(kff, permc_spec='MMD_AT_PLUS_A', options={'SymmetricMode': True})
        except RuntimeError as exc:
            raise ComplianceError(f'{names[i]}: the other contacts do not restrain the '
                                  f'workpiece ({exc})') from exc
        f = loads[i][free]
        u = lu.solve(f)
        res = np.linalg.norm(kff @ u - f, axis=0) / np.linalg.norm(f, axis=0)
        mean = np.einsum('ij,ij->j', f, u)
        worst = max(worst, float(res.max()))
        if not (np.all(np.isfinite(mean)) and np.all(mean > 0)) or res.max() > 1e-6:
            raise ComplianceError(
                f'{names[i]}: FE solve failed (mean displacements {mean} m, relative '
                f'residual {res.max():.1e}): the other contacts may not restrain the part')
        k_w[i] = 1.0 / mean
    return k_w, worst


def _patch_area(m, patch: np.ndarray) -> float:
    c = m.p[:, m.facets[:, patch]]
    return float(0.5 * np.linalg.norm(np.cross((c[:, 1] - c[:, 0]).T,
                                               (c[:, 2] - c[:, 0]).T), axis=1).sum())
