"""The nonlinear truth model of the synthetic bags: at rest it stays at the static
equilibrium; for a small force it agrees with the linear predictor."""

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.model.truth import sampled_input, TruthModel, TruthSettings

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
CH6 = CONFIG_DIR / 'deng2006_ch6_layout1.yaml'


@pytest.mark.parametrize('clamp_model', ['hydraulic', 'spring'])
@pytest.mark.parametrize('path', [CH3, CH6])
def test_truth_at_rest_stays_at_the_static_equilibrium(path, clamp_model):
    model = TruthModel(load_config(path), settings=TruthSettings(clamp_model=clamp_model))
    result = model.simulate(1e-4, 201)
    static = model.static
    scale = static.normal_force.max()
    assert np.abs(result.normal_force - static.normal_force).max() <= 1e-6 * scale
    assert np.abs(result.tangential_force - static.tangential_force).max() <= 1e-6 * scale
    assert np.abs(result.motion).max() < 1e-12
    assert result.events == [] and np.abs(result.slip_distance).max() < 1e-12


def _small_cut(config, dt, n, peak=20.0):
    cond = MillingCondition.from_operation(config.operation)     # no runout
    force, torque = milling_forces(cond, np.arange(n) * dt)
    scale = peak / np.abs(force).max()
    return force * scale, torque * scale, config.operation.machining_point


def test_truth_agrees_with_the_linear_predictor_for_a_small_force():
    # Same damping, no runout, friction high enough that no static contact is on its cone
    # and spring clamps (the predictor's [K] has their normal stiffness): only the contact
    # nonlinearity is left, which a 20 N force barely excites.
    config = load_config(CH3)
    dt, n, mu, zeta = 1e-4, 1001, 5.0, 0.04
    force, torque, point = _small_cut(config, dt, n)
    predictor = FixtureModel(config, friction=mu, damping_ratio=zeta)
    q_lin = predictor.integrator(dt).step(predictor.generalized_force(force, torque, point))[0]
    truth = TruthModel(config, friction=mu,
                       settings=TruthSettings(damping_ratio=zeta, clamp_model='spring'))
    assert_allclose(truth.natural_frequencies, predictor.natural_frequencies, rtol=1e-9)
    result = truth.simulate(dt, n, sampled_input(dt, force, torque, point))
    assert result.events == []
    error = np.abs(result.motion - q_lin).max(axis=0) / np.abs(q_lin).max(axis=0)
    assert error.max() < 0.02, error
    # Hydraulic clamps are not the predictor's springs: much softer, visibly different...
    hydraulic = TruthModel(config, friction=mu, settings=TruthSettings(damping_ratio=zeta))
    q_h = hydraulic.simulate(dt, n, sampled_input(dt, force, torque, point)).motion
    assert (np.abs(q_h - q_lin).max(axis=0) / np.abs(q_lin).max(axis=0)).max() > 0.1
    # ...but the same as the linear model without the clamps' normal stiffness.
    integ = dynamics.StreamingIntegrator(dt)
    integ.set_system(hydraulic.mass_matrix, hydraulic.damping_matrix,
                     hydraulic.stiffness_matrix)
    q_hl = integ.step(dynamics.generalized_force(force, torque, point,
                                                 hydraulic.mass_state.center_of_mass))[0]
    assert (np.abs(q_h - q_hl).max(axis=0) / np.abs(q_hl).max(axis=0)).max() < 0.02
