"""What the 3D view shows: reserves as fractions of the static reserve, the colour of a
contact, the progress along a path."""

import numpy as np
from numpy.testing import assert_allclose

from fixture_nodes.analysis.scene import (
    classify,
    colour,
    contact_views,
    NEAR_COLOUR,
    PathProgress,
    reserves,
    STICK_COLOUR,
    UNSTABLE_COLOUR,
)


def test_reserves_are_fractions_of_the_static_reserve():
    delta_z = np.array([2e-6, 2e-6, 0.0])
    p = np.array([1000.0, 1000.0, 0.0])
    r_lift, r_slip = reserves([-2e-6, -0.5e-6, 1e-6], [-250.0, -25.0, 10.0], delta_z, p, 0.25)
    assert_allclose(r_lift, [1.0, 0.25, 0.0])        # no preload: no reserve
    assert_allclose(r_slip, [1.0, 0.1, 0.0])


def test_colour_of_a_contact():
    states = classify(np.array([0, 0, 1, 2]), np.array([0.9, 0.1, 0.5, 0.5]), 0.25)
    assert states == ['stick', 'near', 'unstable', 'unstable']
    assert [colour(s) for s in states[:3]] == [STICK_COLOUR, NEAR_COLOUR, UNSTABLE_COLOUR]
    assert classify(np.array([0]), np.array([0.1]), 0.0) == ['stick']


def test_contact_views_force_in_the_fixture_frame():
    # A contact on the bottom face (normal +z): its normal force points up.
    views = contact_views(['L1'], ['locator'], np.zeros((1, 3)), np.array([[0, 0, 1.0]]),
                          np.array([[10.0, 0.0, 500.0]]), np.array([-1e-6]),
                          np.array([-100.0]), np.array([0]), np.array([2e-6]),
                          np.array([500.0]), 0.25, 0.25)
    (v,) = views
    assert_allclose(v.force[2], 500.0) and assert_allclose(np.linalg.norm(v.force),
                                                           np.hypot(10.0, 500.0))
    assert v.state == 'stick' and 'reserve 50 %' in v.text and v.reserve == 0.5


def test_path_progress_is_monotone_on_a_path_that_passes_twice():
    # Out along x and back on the same line: a position on the way back is not matched
    # to the way out.
    path = np.array([[0, 0, 0], [1, 0, 0], [0, 0, 0.0]])
    progress = PathProgress(path)
    assert progress.update(np.array([0.5, 0, 0])) == 0
    assert progress.update(np.array([0.9, 0, 0])) == 0
    assert progress.update(np.array([1.0, 0, 0])) in (0, 1)
    assert progress.update(np.array([0.6, 0, 0.001])) == 1
    assert progress.update(np.array([0.5, 0, 0])) == 1
    assert_allclose(progress.remaining(np.array([0.5, 0, 0])), [[0.5, 0, 0], [0, 0, 0]])
