"""Fixture collisions: a tool path into a fixture element is refused before cutting."""

import numpy as np
import pytest

from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.model.machining.solids import GeometryError


def test_path_into_a_fixture_element_is_refused_before_cutting(ch3):
    # Plunge onto locator L4 (under the part at (-75, 75, -150) mm): the sweep goes through
    # the part and into the element's tip.
    tool = ch3.operation.tool
    pts = np.array([[-0.075, 0.075, 0.2], [-0.075, 0.075, -0.16]])
    path = tp.ToolPath('crash', tool, 262.0, 0.1, pts[:, 0], pts[:, 1], pts[:, 2],
                       np.array([0.0, 4.0]), np.array([1, 1], np.uint32),
                       np.array([False, True]))
    with pytest.raises(GeometryError, match='segment 1 .* fixture element L4'):
        geo.build_schedule(ch3, path)
