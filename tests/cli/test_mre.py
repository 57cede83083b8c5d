"""`fixture-cell mre --bag`: Table 5.5 on recorded data."""

import numpy as np
import pytest

from conftest import ROOT

pytestmark = pytest.mark.ros        # replays a bag through the nodes

BAGS = ROOT / 'bags'


def test_mre_table_on_a_recorded_bag(capsys):
    """`fixture-cell mre --bag`: Table 5.5 on recorded data, one replay per level."""
    import json

    from fixture_nodes.cli import main
    assert main(['mre', '--bag', str(BAGS / 'stable-fe'), '--json']) == 0
    err = np.abs(np.array(json.loads(capsys.readouterr().out)['error_percent']))
    assert err.shape == (6, 3)
    assert np.all(err[5] < 10.0) and np.all(err[4] > 30.0)
