"""Forces for a coming pass (issue 6, item 2): cutting coefficients fitted to measured
forces of unknown tooth phase, and loads from recorded forces."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.clamping import ClampProblem, pass_load, PassLoad, RecordedForce
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.coefficient_fit import (
    estimate_tooth_shift,
    fit_coefficients,
    fit_measured_forces,
    ForceSegment,
)
from fixture_nodes.model.machining.milling import (
    CuttingCoefficients,
    milling_forces,
    MillingCondition,
    PRESETS,
)
from fixture_nodes.model.mechanics.system import MassState

from conftest import CONFIG_DIR

RATE = 10_000.0      # [Hz] dynamometer
# Coefficients other than the preset, so that a fit that returned the preset would fail.
TRUTH = CuttingCoefficients(*(PRESETS['al7075_t6_carbide'].as_array()
                              * np.array([1.3, 0.8, 1.1, 1.5, 0.7, 2.0])))


@pytest.fixture(scope='module')
def ch7():
    config = load_config(CONFIG_DIR / 'deng2006_ch7.yaml')
    return config, MillingCondition.from_operation(config.operation)


def _segments(condition, truth, count=12, samples=100, noise=0.01, seed=0, speed=1.001,
              **truth_overrides):
    """Measured segments spread over 2 s, stamped by a clock with an unknown offset to the
    tool's phase, the spindle ``speed`` x nominal (so the phase drifts between segments),
    1 % noise. Returns the segments and the true phase time of each segment start."""
    rng = np.random.default_rng(seed)
    true_condition = dataclasses.replace(condition, coefficients=truth,
                                         spindle_speed=condition.spindle_speed * speed,
                                         **truth_overrides)
    out, phase_times = [], []
    for _ in range(count):
        t = rng.uniform(0.0, 2.0) + np.arange(samples) / RATE
        f, _ = milling_forces(true_condition, t)
        out.append(ForceSegment(condition, t + 0.1234, f + rng.normal(
            0, noise * np.abs(f).max(), f.shape), 1))
        phase_times.append(t[0] * speed)         # nominal-speed time of the same phase
    return out, np.array(phase_times)


def test_tooth_phase_is_estimated(ch7):
    _, cond = ch7
    segments, starts = _segments(cond, TRUTH, 4)
    period = cond.tooth_period
    for seg, t0 in zip(segments, starts, strict=True):
        tau, residual = estimate_tooth_shift(cond, seg.times, seg.force)
        error = (tau - t0 % period + period / 2) % period - period / 2
        assert abs(error) < 0.01 * period
        assert residual < 0.05


def test_coefficients_fitted_without_a_spindle_encoder(ch7):
    _, cond = ch7
    segments, _ = _segments(cond, TRUTH)
    fit = fit_measured_forces(segments)
    assert_allclose(fit.coefficients.as_array()[:3], TRUTH.as_array()[:3], rtol=0.02)
    assert_allclose(fit.coefficients.as_array()[3:5], TRUTH.as_array()[3:5], rtol=0.1)
    assert fit.relative_residual < 0.05 and fit.passes == (1,)
    assert fit.samples == 1200 and fit.condition_number < 100
    # Taking the stamps as the tooth phase (what an encoder-synchronised fit assumes) is
    # wrong for these data (clock offset, phase drift): the same regression misses badly.
    naive, residual = fit_coefficients(cond, np.concatenate([s.times for s in segments]),
                                       np.vstack([s.force for s in segments]))
    assert residual > 0.3
    assert abs(naive.ktc / TRUTH.ktc - 1) > 0.1


def test_fit_with_runout_predicts_the_mean_force(ch7):
    # The truth has 15 um of runout (as the synthetic bags); the fitted model has none, so
    # the flutes' forces differ from it, but the force averaged over a revolution agrees.
    _, cond = ch7
    segments, _ = _segments(cond, TRUTH, runout=15e-6, runout_angle=0.3)
    fit = fit_measured_forces(segments)
    assert fit.relative_residual < 0.2
    t = np.arange(4000) / RATE
    true_mean = milling_forces(dataclasses.replace(cond, coefficients=TRUTH, runout=15e-6,
                                                   runout_angle=0.3), t)[0].mean(axis=0)
    fitted_mean = milling_forces(dataclasses.replace(cond, coefficients=fit.coefficients),
                                 t)[0].mean(axis=0)
    assert np.linalg.norm(fitted_mean - true_mean) < 0.03 * np.linalg.norm(true_mean)


def test_fit_refuses_what_it_cannot_use(ch7):
    _, cond = ch7
    with pytest.raises(ValueError, match='no measured force'):
        fit_measured_forces([])
    bad = ForceSegment(cond, np.arange(5) / RATE, np.zeros((5, 3)), 2)
    with pytest.raises(ValueError, match='pass 2'):
        fit_measured_forces([bad])


def test_recorded_load_matches_the_model_it_recorded(ch7):
    config, cond = ch7
    model_load = pass_load(config, cond, 1)
    # A record: 700 samples in air, then the mechanistic force at the model's sample period.
    dt = model_load.dt
    n, n_air = model_load.force.shape[0], 700
    t = np.arange(n_air + 4 * n) * dt
    force, torque = milling_forces(cond, t - n_air * dt, slices=8)
    force[:n_air], torque[:n_air] = 0.0, 0.0
    load = pass_load(config, cond, 1, record=RecordedForce(t, force, torque))
    assert load.dt == pytest.approx(dt) and load.force.shape == model_load.force.shape
    starts = [i for i in range(len(t) - n + 1)
              if np.array_equal(force[i:i + n], load.force)
              and np.array_equal(torque[i:i + n], load.torque)]
    assert starts and starts[0] >= n_air           # the window is in the cut, not in air
    assert_allclose(load.machining_point, model_load.machining_point)
    lo, hi = np.full(3, 1000.0), np.full(3, 6000.0)
    forces = [6000.0, 6000.0, 6000.0]
    a = ClampProblem(config, model_load, lo, hi, damping_ratio=0.04).evaluate(forces)
    b = ClampProblem(config, load, lo, hi, damping_ratio=0.04).evaluate(forces)
    # Same cut, another tooth phase at the window start (the response starts from rest).
    assert b.slip == pytest.approx(a.slip, rel=0.1)
    assert b.limiting == a.limiting


def test_recorded_load_refuses_short_or_gapped_records(ch7):
    config, cond = ch7
    mass = MassState.initial(config)
    t = np.arange(50) / RATE
    with pytest.raises(ValueError, match='shorter than 4 revolutions'):
        PassLoad.from_record(1, mass, RecordedForce(t, np.ones((50, 3))),
                             config.operation.machining_point, cond.spindle_speed)
    gapped = np.concatenate((t, 1.0 + t))
    with pytest.raises(ValueError, match='not uniformly sampled'):
        PassLoad.from_record(1, mass, RecordedForce(gapped, np.ones((100, 3))),
                             config.operation.machining_point, cond.spindle_speed)


@pytest.mark.parametrize('bag', ['ch3-first-pass', 'ch3-last-pass'])
def test_coefficients_fitted_to_a_synthetic_bag(bag):
    # The committed bags: truth-model wrench with 15 um runout, an entry ramp and 1 % noise,
    # cut with the preset coefficients. Steady-cut segments of four tooth periods.
    import yaml

    from fixture_nodes.bag.io import read_recorded_force
    from fixture_nodes.model.machining.coefficient_fit import steady_cut

    from conftest import ROOT
    side = yaml.safe_load((ROOT / 'bags' / f'{bag}.yaml').read_text())
    config = load_config(ROOT / side['config'])
    cond = MillingCondition.from_operation(
        config.operation, feed_direction=np.array(side['operation']['feed_direction']))
    record = read_recorded_force(ROOT / 'bags' / bag, config)
    n = int(round(4 * cond.tooth_period * RATE))
    starts = range(0, record.times.size - n, n)
    forces = [record.force[i:i + n] for i in starts]
    pick = steady_cut(forces, 12)
    assert len(pick) == 12
    assert min(pick) * n / RATE > side['operation']['full_engagement_from_s'] - 4 * n / RATE
    fit = fit_measured_forces([ForceSegment(cond, record.times[i * n:(i + 1) * n], forces[i], 1)
                               for i in pick])
    truth = PRESETS[config.operation.material_preset].as_array()
    assert_allclose(fit.coefficients.as_array()[:3], truth[:3], rtol=0.03)
    assert fit.relative_residual < 0.1
