"""FE workpiece compliance (thesis Section 5.4): a cantilever bar against beam theory, and
errors that name their cause."""

import numpy as np
import pytest
import trimesh

from fixture_nodes.model import compliance
from fixture_nodes.model.compliance import ComplianceError, FEOptions
from fixture_nodes.model.config import load_config, Material
from fixture_nodes.model.machining import geometry

from conftest import CONFIG_DIR

ALUMINIUM = Material('al', 70.0e9, 0.33)


def _cantilever(order: int, size: float) -> np.ndarray:
    """k_w of the free end of a 200 x 20 x 20 mm bar whose other end face is fixed."""
    length, h = 0.2, 0.02
    box = trimesh.creation.box((length, h, h))
    pos = np.array([[-length / 2, 0.0, 0.0], [length / 2, 0.0, 0.0]])
    nor = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    mesh = compliance.tetra_mesh(box.vertices, box.faces, pos, size, size, 0.0)
    # A patch radius that covers the whole end face: clamped root, uniform tip traction.
    k, residual = compliance.restrained_stiffness(mesh, ALUMINIUM, pos, nor, 0.015, order)
    assert residual < 1e-8
    return k[1]


def test_cantilever_bar_against_beam_formula():
    e, nu, length, h = 70.0e9, 0.33, 0.2, 0.02
    g = e / (2 * (1 + nu))
    # Timoshenko: tip deflection P L^3 / 3EI + P L / (kappa G A), kappa = 5/6.
    bending = 1.0 / (length ** 3 / (3 * e * h ** 4 / 12) + length / (5 / 6 * g * h * h))
    axial = e * h * h / length
    # Quadratic elements of h / 1.5: within 0.2 % of those of h / 2 (converged).
    k = _cantilever(order=2, size=0.0133)
    # The end-face frame of the tip contact: x, y transverse, z along the bar.
    assert k[0] == pytest.approx(bending, rel=0.03)
    assert k[1] == pytest.approx(bending, rel=0.03)
    assert k[2] == pytest.approx(axial, rel=0.01)
    # Linear tetrahedra are too stiff in bending and converge from above.
    coarse, fine = _cantilever(1, 0.01), _cantilever(1, 0.005)
    assert coarse[0] > fine[0] > k[0]


def test_fe_errors_name_the_cause():
    cfg = load_config(CONFIG_DIR / 'deng2006_ch5.yaml')
    with pytest.raises(ComplianceError, match='patch_radius'):
        FEOptions(patch_radius=-1.0)
    with pytest.raises(ComplianceError, match='order'):
        FEOptions(order=3)
    # A contact that is not on the (cut) solid: a part 10 mm smaller than the config's.
    small = geometry.initial_solid(cfg).scale([0.9, 0.9, 0.9])
    with pytest.raises(ComplianceError, match=r'L1: the contact is \d\.\d+ mm off the'):
        compliance.workpiece_compliance(cfg, small, FEOptions(mesh_size=0.03), cache_dir=False)
