"""The slot schedule of the Ch. 6 study: levels, passes and removed volume (Section 6.3.1)."""

import numpy as np
import pytest

from fixture_nodes.model import studies as study

from conftest import CONFIG_DIR

STUDIES = CONFIG_DIR / 'studies'
FACTORIAL = STUDIES / 'deng2006_ch6_factorial.yaml'
SENSITIVITY = STUDIES / 'deng2006_ch6_sensitivity.yaml'


def test_slot_removes_the_thesis_volume_in_levels_and_passes():
    """Section 6.3.1: the slot is 26.58 % of the part; passes from the +X wall along -X,
    the first of a level full immersion, then the radial depth, the last at the wall."""
    spec = study.load_spec(FACTORIAL)
    config, _ = study.case_config(spec.cases[0], spec.settings())
    loads = study.pass_loadings(config, spec.operation)
    assert len(loads) == 120 and [p.pass_index for p in loads] == list(range(1, 121))
    radial = [p.condition.radial_depth for p in loads[:15]]
    assert radial[0] == pytest.approx(0.0254)
    assert radial[1:14] == pytest.approx([0.0127] * 13)
    assert radial[14] == pytest.approx(0.19935 - 0.0254 - 13 * 0.0127)
    # Mass falls pass by pass, ending near 26.58 % removed (before the last pass's chip).
    mass = np.array([p.mass_state.mass for p in loads])
    assert np.all(np.diff(mass) < 0)
    full = config.workpiece.mass
    last_chip = 0.3 * 0.005 * radial[14] * 2700.0
    assert 1 - (mass[-1] - last_chip) / full == pytest.approx(0.2658, abs=2e-4)
    # Machining points lie in the material the pass removes: inside the slot, at mid level.
    p = loads[1]
    assert np.all(np.abs(p.machining_points[:, 0]) < 0.19935 / 2)
    assert np.allclose(p.machining_points[:, 2], 0.04 - 0.005 / 2)
    assert p.machining_points[0, 1] * p.condition.feed_direction[1] < 0   # entry end
