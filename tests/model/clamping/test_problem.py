"""The clamp problem of a pass: bounds checked against the clamp ratings; loads from the
model and from recorded forces."""


import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.clamping import (
    ClampProblem,
    pass_load,
    PassLoad,
    RecordedForce,
)
from fixture_nodes.model.machining.milling import (
    milling_forces,
)
from fixture_nodes.model.mechanics.system import MassState

RATE = 10_000.0      # [Hz] dynamometer


def test_bounds_beyond_the_rating_are_refused(problem):
    with pytest.raises(ValueError, match='above its rated force'):
        ClampProblem(problem.config, problem.load, np.full(2, 1000.0), np.full(2, 2e4))
    with pytest.raises(ValueError, match='0 <= lower <= upper'):
        ClampProblem(problem.config, problem.load, np.full(2, 5000.0), np.full(2, 4000.0))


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


def _compared(index: int, change):
    """Random pass ``index`` of tests/clampcases.py as two problems, the default one and
    one changed by ``change``, and their evaluations of 12 random clamp forces, both
    stable and unstable ones, with the same verdict (stable or not, which contact limits
    and how): (default, changed, [(evaluation, evaluation)])."""
    from clampcases import random_cases
    case = random_cases(index + 1)[index]
    new, other = case.problem(), case.problem()
    change(other)
    rng = np.random.default_rng(index)
    points = new.lower + rng.random((12, new.lower.size)) * (new.upper - new.lower)
    pairs = [(new.evaluate(x), other.evaluate(x)) for x in points]
    assert {a.feasible for a, _ in pairs} == {True, False}   # both sides of the boundary
    for a, b in pairs:
        assert (a.feasible, a.kind, a.limiting) == (b.feasible, b.kind, b.limiting)
    return new, other, pairs


@pytest.mark.parametrize('index', [0, 1, 4])
def test_evaluations_reusing_the_pass_equal_the_reference_path(index):
    """ClampProblem reuses [S], [M], the pass's generalised force and the integrator
    between evaluations (reuse=True, the default); every value equals the reference path
    that builds a FixtureModel per evaluation, bit for bit, stable or not."""
    fast, reference, pairs = _compared(index, lambda p: setattr(p, 'reuse', False))
    for a, b in pairs:
        assert a.liftoff == b.liftoff and a.slip == b.slip
        assert np.array_equal(a.constraints, b.constraints)
    assert fast._base is not None and reference._base is None


@pytest.mark.parametrize('index', [0, 1, 2])
def test_modal_evaluations_equal_the_integrators_to_rounding(index):
    """The modal evaluation (modal=True, the default: the passes decouple, no [dM/dt])
    gives the streaming integrator's evaluations (modal=False): stable or not, which
    contact limits and how, every normalised lift-off and slip value to 1e-10 of
    max(|value|, 1) (as the stored reference, test_evaluation_reference.py)."""
    modal, integrator, pairs = _compared(index, lambda p: setattr(p, 'modal', False))
    for a, b in pairs:
        scale = np.maximum(np.abs(b.constraints), 1.0)
        assert np.max(np.abs(a.constraints - b.constraints) / scale) <= 1e-10
    assert modal._decoupled and integrator._integrator is not None
