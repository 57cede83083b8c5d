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


def test_steady_state_is_the_response_from_rest_once_the_transient_has_died(ch3):
    """With strong damping (30 %) the response from rest settles within a few
    revolutions; its last revolution is the periodic steady state (mean force included).
    The two differ only by how the sampled force is interpolated (linear between samples
    against its harmonics): second order in the sample period."""
    from fixture_nodes.model.machining.milling import MillingCondition
    from fixture_nodes.model.mechanics.system import simulate_operation
    model = FixtureModel(ch3, damping_ratio=0.3)
    condition = MillingCondition.from_operation(ch3.operation)
    point = ch3.operation.machining_point
    gaps = []
    for samples in (64, 128):
        rest = simulate_operation(model, condition, point, revolutions=6,
                                  samples_per_tooth=samples)
        steady = simulate_operation(model, condition, point, revolutions=6,
                                    samples_per_tooth=samples, steady_state=True)
        per_rev = condition.tool.flutes * samples
        assert_allclose(steady.motion[per_rev:2 * per_rev], steady.motion[:per_rev])
        scale = np.abs(steady.motion).max(axis=0)
        gaps.append(np.abs(rest.motion[-per_rev:] - steady.motion[-per_rev:]).max(axis=0)
                    / scale)
    assert np.all(gaps[0] < 5e-3) and np.all(gaps[1] < gaps[0] / 3.5)
    # Undamped, from rest the transient adds to the maxima: the thesis's max_t includes it.
    bare = FixtureModel(ch3)
    a = simulate_operation(bare, condition, point, revolutions=2).margins
    b = simulate_operation(bare, condition, point, revolutions=2, steady_state=True).margins
    assert not np.allclose(a.slip, b.slip)


@pytest.mark.parametrize('damping', [0.0, 0.04])
def test_other_clamp_forces_on_the_same_model_equal_a_new_model(ch3, damping):
    """with_clamp_forces (the clamp planner's evaluations) shares [S], the law and [M]:
    the same static solution, stiffness, modes and damping as a model built anew."""
    base = FixtureModel(ch3, damping_ratio=damping)
    forces = base.clamp_forces * np.array([0.6, 1.3])
    other = base.with_clamp_forces(forces, warm_start=base.static)
    new = FixtureModel(ch3, clamp_forces=forces, damping_ratio=damping)
    for name in ('stiffness_matrix', 'mass_matrix', 'velocity_matrix', 'local_stiffness',
                 'configuration', 'clamp_forces'):
        assert np.array_equal(getattr(other, name), getattr(new, name)), name
    assert np.array_equal(other.static.forces, new.static.forces)
    assert np.array_equal(other.natural_frequencies, new.natural_frequencies)
    assert not np.array_equal(other.static.forces, base.static.forces)   # base unchanged
    assert np.array_equal(base.clamp_forces, FixtureModel(ch3).clamp_forces)
