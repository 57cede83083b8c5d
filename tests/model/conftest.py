"""The bundled thesis configs the model tests share, loaded once per test module."""

import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.mechanics.system import FixtureModel

from conftest import CONFIG_DIR


@pytest.fixture(scope='module')
def ch3():
    """The Chapter 3 fixture (deng2006_ch3.yaml)."""
    return load_config(CONFIG_DIR / 'deng2006_ch3.yaml')


@pytest.fixture(scope='module')
def ch3_model(ch3):
    """The Chapter 3 fixture's model (rigid part, the config's clamp forces)."""
    return FixtureModel(ch3)


@pytest.fixture(scope='module')
def ch7():
    """The Chapter 7 fixture and the milling condition of its operation."""
    config = load_config(CONFIG_DIR / 'deng2006_ch7.yaml')
    return config, MillingCondition.from_operation(config.operation)
