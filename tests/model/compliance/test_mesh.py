"""Meshes of the FE compliance: the element-deletion inside test."""

import numpy as np

from fixture_nodes.model import compliance
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry, toolpath

from conftest import CONFIG_DIR


def test_points_inside_agrees_with_the_winding_number():
    """The element-deletion inside test (ray parity on a grid) against the generalised
    winding number (solid angles) on a machined part."""
    cfg = load_config(CONFIG_DIR / 'deng2006_ch5.yaml')
    path = toolpath.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0127, 0.00254,
                              0.0127)
    schedule, solid = geometry.build_schedule(cfg, path, keep_solid=True)
    mesh = solid.to_mesh64()
    v, f = np.asarray(mesh.vert_properties)[:, :3], np.asarray(mesh.tri_verts)
    rng = np.random.default_rng(1)
    pts = rng.uniform(v.min(axis=0) - 0.005, v.max(axis=0) + 0.005, size=(2000, 3))
    r = v[f][None, :, :, :] - pts[:, None, None, :]            # (P, T, 3, 3)
    length = np.linalg.norm(r, axis=3)
    num = np.einsum('ptj,ptj->pt', r[:, :, 0], np.cross(r[:, :, 1], r[:, :, 2]))
    den = (length[..., 0] * length[..., 1] * length[..., 2]
           + np.einsum('ptj,ptj->pt', r[:, :, 0], r[:, :, 1]) * length[..., 2]
           + np.einsum('ptj,ptj->pt', r[:, :, 1], r[:, :, 2]) * length[..., 0]
           + np.einsum('ptj,ptj->pt', r[:, :, 2], r[:, :, 0]) * length[..., 1])
    winding = 2 * np.arctan2(num, den).sum(axis=1) / (4 * np.pi)
    inside = compliance.points_inside(pts, v, f)
    np.testing.assert_array_equal(inside, winding > 0.5)
    assert 0.2 < inside.mean() < 0.9 and schedule.removed_fraction[-1] > 0.05
