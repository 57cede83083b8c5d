"""The material-removal-effect levels MRE0..MRE5 (thesis Section 5.5): each adds one effect."""

import dataclasses
import math

import numpy as np
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

from conftest import CONFIG_DIR


def test_mre_levels_add_one_effect_each():
    cfg = load_config(CONFIG_DIR / 'deng2006_ch5.yaml')
    initial = MassState.initial(cfg)
    # A cut part: 30 % lighter, C.G. lower and off-centre, rotated inertia, removing mass.
    rot = np.array([[math.cos(0.2), -math.sin(0.2), 0], [math.sin(0.2), math.cos(0.2), 0],
                    [0, 0, 1]])
    current = MassState(0.7 * initial.mass, np.array([0.004, -0.003, -0.008]),
                        0.6 * rot @ initial.inertia @ rot.T, mass_rate=-0.02,
                        inertia_rate=-1e-4 * np.eye(3))
    models = {level: FixtureModel(cfg, mass_state=current, mre_level=level,
                                  workpiece_stiffness=4e8 if level == 5 else math.inf)
              for level in range(6)}
    uncut = FixtureModel(cfg)
    np.testing.assert_allclose(models[0].natural_frequencies, uncut.natural_frequencies)
    m1, m2, m3, m4, m5 = (models[k] for k in range(1, 6))
    assert m1.mass_state.mass == pytest.approx(current.mass)
    np.testing.assert_array_equal(m1.mass_state.center_of_mass, initial.center_of_mass)
    np.testing.assert_allclose(np.linalg.eigvalsh(m1.mass_state.inertia),
                               np.linalg.eigvalsh(current.inertia))
    np.testing.assert_array_equal(m2.mass_state.center_of_mass, current.center_of_mass)
    np.testing.assert_array_equal(m2.mass_state.inertia, current.inertia)
    assert not np.any(m2.mass_rate_matrix) and np.any(m3.mass_rate_matrix)
    # Below MRE4 the contact forces are the uncut part's; MRE4 re-solves with the new weight.
    np.testing.assert_allclose(m3.static.normal_force, uncut.static.normal_force)
    assert not np.allclose(m4.static.normal_force, uncut.static.normal_force)
    assert np.all(m5.natural_frequencies < m4.natural_frequencies)
    with pytest.raises(ValueError, match='MRE5 needs'):
        FixtureModel(cfg, mass_state=current, mre_level=5)
    with pytest.raises(ValueError, match='0..5'):
        FixtureModel(cfg, mre_level=6)
    assert dataclasses.replace(current).mass == current.mass
