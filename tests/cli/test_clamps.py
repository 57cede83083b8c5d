"""`fixture-cell clamps` on recorded forces."""

import numpy as np
import pytest

from fixture_nodes.bag.io import read_recorded_force as read_recorded
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import MillingCondition

from lightcut import library_plan, write_wrench_bag

pytestmark = pytest.mark.ros        # writes its bag with rclpy and fixture_msgs


def test_cli_plans_a_pass_on_recorded_forces(light_config, tmp_path, capsys):
    import json

    from fixture_nodes.cli import main
    config = load_config(light_config)
    condition = MillingCondition.from_operation(config.operation)
    bag = tmp_path / 'recorded'
    write_wrench_bag(bag, config, condition)
    assert main(['clamps', str(light_config), '--passes', 'first', '--method', 'ray',
                 '--damping-ratio', '0.04', '--recorded-bag', str(bag), '--json']) == 0
    (row,) = json.loads(capsys.readouterr().out)['plans']
    assert row['part'].startswith('recorded forces of')
    recorded = library_plan(config, condition, 1, record=read_recorded(bag, config))
    np.testing.assert_allclose(list(row['forces_N'].values()), recorded.forces, rtol=1e-9)
