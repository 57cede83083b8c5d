"""The fixture-workpiece system: [M], [K] = [S][K_C][S]^T and its modes; clamp forces
and mass loss raise every natural frequency."""

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.mechanics.system import FixtureModel, MassState


def test_mass_matrix_and_modes_orthogonal(ch3_model):
    m, k = ch3_model.mass_matrix, ch3_model.stiffness_matrix
    assert m[0, 0] == pytest.approx(72.9)
    assert m[3, 3] == pytest.approx(72.9 * (0.09 + 0.09) / 12)
    phi = ch3_model.modes.shapes
    assert_allclose(phi.T @ m @ phi, np.eye(6), atol=1e-10)
    omega2 = ch3_model.modes.angular ** 2
    assert_allclose(phi.T @ k @ phi, np.diag(omega2), rtol=1e-9, atol=1e-6 * omega2.max())


def test_stiffness_matrix_is_s_kc_st(ch3_model):
    s, kc = ch3_model.configuration, ch3_model.local_stiffness.ravel()
    assert_allclose(ch3_model.stiffness_matrix, s @ np.diag(kc) @ s.T, rtol=1e-12)


def test_clamp_force_increase_raises_every_natural_frequency(ch3, ch3_model):
    stiffer = FixtureModel(ch3, clamp_forces=ch3_model.clamp_forces * 1.5)
    assert np.all(stiffer.natural_frequencies > ch3_model.natural_frequencies)


def test_less_mass_raises_frequencies(ch3, ch3_model):
    ms = ch3_model.mass_state
    lighter = MassState(ms.mass * 0.6, ms.center_of_mass, ms.inertia * 0.6)
    model = FixtureModel(ch3, mass_state=lighter)
    assert np.all(model.natural_frequencies > ch3_model.natural_frequencies)
