"""The case function of a study: every factor applied to the config and options."""

import math

import pytest

from fixture_nodes.model import studies as study

from conftest import CONFIG_DIR

STUDIES = CONFIG_DIR / 'studies'
FACTORIAL = STUDIES / 'deng2006_ch6_factorial.yaml'
SENSITIVITY = STUDIES / 'deng2006_ch6_sensitivity.yaml'


def test_case_config_applies_every_factor():
    spec = study.load_spec(FACTORIAL)
    config, options = study.case_config(
        {'layout': 2, 'spindle_speed_rpm': 15000, 'friction': 0.3, 'clamp_force': 4000,
         'feed_per_tooth': 1e-4, 'config:elements.L6.position': [0.0, 0.15, -0.03],
         'damping_ratio': 0.05}, spec.settings())
    assert config.name == 'deng2006-ch6-layout2'
    assert config.operation.spindle_speed == pytest.approx(15000 * math.pi / 30)
    assert config.friction_static == 0.3
    assert [e.force for e in config.clamps] == [4000.0] * 4
    assert config.operation.feed_per_tooth == 1e-4
    assert config.elements[5].position[2] == pytest.approx(-0.03)
    assert options == {'damping_ratio': 0.05}
