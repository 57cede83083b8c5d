"""The stability criteria: lift-off and slip margins at rest, at a lift-off displacement
and over a window."""

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.mechanics.stability import LIFTOFF, StabilityCriteria, STICK


def test_criteria_at_rest(ch3_model):
    st = ch3_model.static
    k = ch3_model.local_stiffness
    rest = np.zeros((1, 6))
    thesis = ch3_model.criteria('thesis').evaluate(rest)
    assert_allclose(thesis.liftoff, -st.contact_deformation[:, 2])
    expect = (np.hypot(k[:, 0] * st.contact_deformation[:, 0],
                       k[:, 1] * st.contact_deformation[:, 1])
              - ch3_model.friction * k[:, 2] * st.contact_deformation[:, 2])
    assert_allclose(thesis.slip, expect)
    force = ch3_model.criteria('force').evaluate(rest)
    assert_allclose(force.slip, np.hypot(*st.tangential_force.T)
                    - ch3_model.friction * st.normal_force, atol=1e-6)
    assert_allclose(force.liftoff, -st.normal_force / k[:, 2])
    hertz = ch3_model.criteria('hertz').evaluate(rest)
    assert_allclose(hertz.slip, force.slip, atol=1e-6)
    # Lift-off at the approach of the contact plus the element's share of it.
    assert np.all(hertz.liftoff < thesis.liftoff)
    assert_allclose(hertz.liftoff, thesis.liftoff, rtol=0.02)


def test_liftoff_when_motion_exceeds_static_deformation(ch3_model):
    # Move the part along +z (away from the bottom locators L4-L6) by more than their
    # static deformation: they lift off, and exactly at the predicted displacement.
    crit = ch3_model.criteria('thesis')
    delta = ch3_model.static.contact_deformation[3:6, 2]
    below = crit.evaluate(np.array([[0, 0, 0.99 * delta.min(), 0, 0, 0]]))
    above = crit.evaluate(np.array([[0, 0, 1.01 * delta.max(), 0, 0, 0]]))
    assert np.all(below.liftoff[3:6] < 0)
    assert np.all(above.liftoff[3:6] > 0)
    assert np.all(above.status[3:6] == LIFTOFF)
    assert above.status[0] != LIFTOFF and not above.stable


def test_criteria_window_takes_the_worst_sample(ch3_model):
    crit = ch3_model.criteria()
    q = np.zeros((5, 6))
    q[3, 2] = 1e-3                            # one sample far off: the window is unstable
    m = crit.evaluate(q)
    assert m.liftoff_index[3] == 3 and m.status[3] == LIFTOFF
    calm = crit.evaluate(np.zeros((5, 6)))
    assert np.all(calm.status == STICK) and calm.stable


def test_unknown_criterion(ch3_model):
    with pytest.raises(ValueError, match='criterion must be one of'):
        StabilityCriteria(ch3_model.configuration, ch3_model.static,
                          ch3_model.local_stiffness, 0.3, 'heuristic')


def test_force_forms_keep_equilibrium(ch3_model):
    """The linearised contact forces (force form) of a motion q change by -K_c S^T q, whose
    wrench is -[K] q: the force and hertz forms read T = Q - k_t d_t, N = P - k_z d_z."""
    rng = np.random.default_rng(1)
    q = rng.normal(size=(1, 6)) * np.array([1e-6] * 3 + [1e-5] * 3)
    crit = ch3_model.criteria('force')
    d = crit.contact_displacement(q)[0]
    k = ch3_model.local_stiffness
    st = ch3_model.static
    t = st.tangential_force - k[:, :2] * d[:, :2]
    n = crit.normal_force(q)[0]
    assert_allclose(n, st.normal_force - k[:, 2] * d[:, 2])
    forces = np.column_stack((t, n)).ravel()
    assert_allclose(ch3_model.configuration @ (forces - st.forces),
                    -(ch3_model.stiffness_matrix @ q[0]), rtol=1e-9, atol=1e-6)
    _, slip = crit.values(q)
    assert_allclose(slip[0], np.hypot(*t.T) - ch3_model.friction * n, rtol=1e-9, atol=1e-6)


def test_hertz_form_is_the_nonlinear_contact(ch3_model):
    """N = P (1 - d_z / delta_z)^(3/2) for a rigid element; with the element spring, the
    same law as the truth model's; the linearised force to first order in d_z; 0 once the
    contact opens, where the lift-off value crosses 0."""
    from fixture_nodes.model.truth import _normal_force, TruthModel
    st = ch3_model.static
    rigid = np.column_stack((ch3_model.local_stiffness[:, :2],
                             1.5 * st.normal_force / st.contact_deformation[:, 2]))
    crit = StabilityCriteria(ch3_model.configuration, st, rigid, ch3_model.friction, 'hertz')
    lift = ch3_model.configuration[:, 2::3][:, 4] / np.linalg.norm(
        ch3_model.configuration[:, 2::3][:, 4]) ** 2        # q with d_z = 1 at L5
    delta = st.contact_deformation[4, 2]
    for fraction in (-0.5, 0.0, 0.3, 0.9, 1.2):
        q = (fraction * delta * lift)[None]
        d_z = (q @ ch3_model.configuration[:, 2::3])[0, 4]
        expect = st.normal_force[4] * max(1 - d_z / delta, 0.0) ** 1.5
        assert crit.normal_force(q)[0, 4] == pytest.approx(expect, rel=1e-10, abs=1e-9)
        assert (crit.values(q)[0][0, 4] > 0) == (fraction > 1)
    # With the element spring in series: the truth model's normal law.
    truth = TruthModel(ch3_model.config)           # the same static solution as ch3_model
    series = ch3_model.criteria('hertz')
    q = (0.6 * delta * lift)[None]
    d_z = (q @ ch3_model.configuration[:, 2::3])[0]
    springs = truth.spring_mask
    expect = _normal_force(truth.approach0[springs] - d_z[springs],
                           truth.hertz_coefficient[springs], truth.element_normal[springs], 6)
    assert_allclose(series.normal_force(q)[0, springs], expect, rtol=1e-8)
    # First order: the linearised force.
    small = (1e-4 * delta * lift)[None]
    linear = ch3_model.criteria('force').normal_force(small)
    assert_allclose(series.normal_force(small), linear, rtol=1e-7)


def test_every_form_through_the_stream_builder(ch3, ch3_model):
    """The stream core builds its criteria with ``criteria_builder`` (stability node and the
    offline replay): every form of CRITERIA, the same values as the model's criteria."""
    from fixture_nodes.model.mechanics.stability import CRITERIA
    from fixture_nodes.model.stream.stability import criteria_builder, FixtureStateData
    state = FixtureStateData.of_model(ch3_model)
    q = np.random.default_rng(3).normal(size=(4, 6)) * 1e-6
    assert CRITERIA == ('thesis', 'force', 'hertz')
    for form in CRITERIA:
        built = criteria_builder(ch3, form)(state)
        for a, b in zip(built.values(q), ch3_model.criteria(form).values(q), strict=True):
            assert_allclose(a, b)
    with pytest.raises(ValueError, match='criterion must be one of thesis, force, hertz'):
        criteria_builder(ch3, 'heuristic')


def test_contact_forces_are_the_force_form(ch3_model):
    """At rest the static forces; in motion, the force form's slip value is |T| - mu N and
    its lift-off value -N / k_z of these forces."""
    st = ch3_model.static
    crit = ch3_model.criteria('force')
    rest = crit.contact_forces(np.zeros(6))[0]
    assert_allclose(rest[:, :2], st.tangential_force)
    assert_allclose(rest[:, 2], st.normal_force)
    q = np.array([[3e-6, -2e-6, 4e-6, 2e-5, -1e-5, 3e-5]])
    f = crit.contact_forces(q)[0]
    liftoff, slip = crit.values(q)
    assert_allclose(slip[0], np.hypot(f[:, 0], f[:, 1]) - ch3_model.friction * f[:, 2],
                    rtol=1e-9, atol=1e-6)
    assert_allclose(liftoff[0], -f[:, 2] / ch3_model.local_stiffness[:, 2], rtol=1e-9)


@pytest.mark.parametrize('criterion', ['thesis', 'force', 'hertz'])
def test_compiled_evaluation_equals_the_values(ch3_model, criterion):
    """The compiled worst-value pass gives the maxima and first indices of values(), for
    motions that lift contacts off and slip them, and a NaN sample is the worst value."""
    crit = ch3_model.criteria(criterion)
    rng = np.random.default_rng(3)
    scale = ch3_model.static.contact_deformation[:, 2].max()
    motion = rng.normal(size=(500, 6)) * np.array([0.5 * scale] * 3 + [2 * scale] * 3)
    motion[100] = motion[50]          # a tie: the first index wins, as np.argmax
    fast, slow = crit.evaluate(motion), crit.evaluate(motion, compiled=False)
    liftoff, slip = crit.values(motion)
    assert np.any(liftoff > 0) and np.any(liftoff < 0) and np.any(slip > 0)
    for name in ('liftoff', 'slip'):
        assert_allclose(getattr(fast, name), getattr(slow, name), rtol=1e-12, atol=1e-18)
    for name in ('liftoff_index', 'slip_index', 'status'):
        np.testing.assert_array_equal(getattr(fast, name), getattr(slow, name))
    motion[7, 2] = np.nan
    for compiled in (True, False):
        bad = crit.evaluate(motion, compiled=compiled)
        assert np.all(np.isnan(bad.liftoff)) and np.all(bad.liftoff_index == 7)
        assert np.all(bad.status == LIFTOFF) and not bad.stable
