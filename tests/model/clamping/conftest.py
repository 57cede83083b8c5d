"""The clamp problem of the clamping tests: the Ch. 3 fixture with a light cut."""

import numpy as np
import pytest

from fixture_nodes.model.clamping import ClampProblem, PassLoad
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.mechanics.system import MassState

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


@pytest.fixture(scope='module')
def problem():
    # Chapter 3 fixture, a lighter cut (0.1 mm/tooth) that some forces within the range hold.
    config = load_config(CH3)
    cond = MillingCondition.from_operation(config.operation, feed_per_tooth=1e-4)
    load = PassLoad.from_condition(1, MassState.initial(config), cond,
                                   config.operation.machining_point)
    return ClampProblem(config, load, np.full(2, 1000.0), np.full(2, 10000.0),
                        damping_ratio=0.04)
