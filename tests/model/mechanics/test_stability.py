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
