"""Cutting coefficients fitted to measured forces: with the tooth phase known, and of
unknown tooth phase (no spindle encoder) on synthetic segments and the committed bags."""

import dataclasses
import math

import numpy as np
from numpy.testing import assert_allclose
import pytest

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

RATE = 10_000.0      # [Hz] dynamometer
# Coefficients other than the preset, so that a fit that returned the preset would fail.
TRUTH = CuttingCoefficients(*(PRESETS['al7075_t6_carbide'].as_array()
                              * np.array([1.3, 0.8, 1.1, 1.5, 0.7, 2.0])))


def _tool(helix=0.0, flutes=4):
    from fixture_nodes.model.config import Tool
    return Tool('t', 0.0254, 0.05, 0.0, flutes, helix)


def test_cutting_coefficients_fitted_from_noisy_forces():
    from fixture_nodes.model.machining.coefficient_fit import fit_coefficients
    from fixture_nodes.model.machining.milling import PRESETS
    truth = PRESETS['al7075_t6_carbide']
    cond = MillingCondition(_tool(math.radians(30)), 300.0, 1e-4, 0.0127, 0.004, 'down',
                            np.array([1.0, 0, 0]), coefficients=truth)
    t = np.arange(4000) * cond.tooth_period * 8 / 4000
    force, _ = milling_forces(cond, t)
    noisy = force + np.random.default_rng(0).normal(scale=0.01 * np.abs(force).max(),
                                                    size=force.shape)
    fitted, residual = fit_coefficients(cond, t, noisy)
    assert_allclose(fitted.as_array()[:3], truth.as_array()[:3], rtol=0.02)
    assert_allclose(fitted.as_array()[3:5], truth.as_array()[3:5], rtol=0.1)
    assert residual < 0.05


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


@pytest.mark.parametrize('bag', ['ch3-first-pass', 'ch3-last-pass'])
def test_coefficients_fitted_to_a_synthetic_bag(bag):
    # The committed bags: truth-model wrench with 15 um runout, an entry ramp and 1 % noise,
    # cut with the preset coefficients. Steady-cut segments of four tooth periods.
    import yaml

    from fixture_nodes.bag.io import read_recorded_force
    from fixture_nodes.model.machining.coefficient_fit import steady_cut

    from conftest import ROOT
    side = yaml.safe_load((ROOT / 'bags' / f'{bag}.yaml').read_text())
    from fixture_nodes.bag.sidecar import bag_config
    config = load_config(bag_config(ROOT / 'bags' / bag))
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
