"""Tool solids: a ball-end sweep against its closed-form volume; principal axes."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.config import Tool
from fixture_nodes.model.machining import geometry as geo


def test_ball_end_sweep_against_capsule():
    # A ball-end mill (hemisphere + shank) moved horizontally by L sweeps
    # V_tool + L x (half disc + rectangle), within the facet tolerance times its surface.
    r, lf, length, tol = 0.005, 0.02, 0.03, 2e-5
    tool = Tool('ball', 2 * r, lf, r, 2, 0.0)
    pts = geo.tool_points(tool, tol)
    sweep = geo.tool_sweep(pts, np.zeros(3), np.array([length, 0, 0]))
    v_tool = 2 / 3 * math.pi * r ** 3 + math.pi * r * r * (lf - r)
    exact = v_tool + length * (math.pi * r * r / 2 + 2 * r * (lf - r))
    area = sweep.surface_area()
    assert abs(sweep.volume() - exact) <= area * tol
    assert sweep.volume() < exact                     # inscribed polygons: from inside
    # The tip of the ball is at the tool position (lowest point of the sweep).
    assert np.asarray(sweep.bounding_box())[2] == pytest.approx(0.0, abs=1e-12)


def test_principal_axes_of_a_box_are_the_fixture_axes():
    values, quat = geo.principal_axes(np.diag([3.0, 1.0, 2.0]))
    assert_allclose(values, [1.0, 2.0, 3.0])
    from scipy.spatial.transform import Rotation
    axes = Rotation.from_quat(quat).as_matrix()
    assert_allclose(np.abs(axes), [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-12)
