"""`fixture-cell validate`: PASS on a committed bag, FAIL against a wrong sidecar."""

import subprocess
import sys

import pytest

from fixture_nodes.cell.replay import find_sidecar, load_sidecar

from conftest import ROOT

pytestmark = pytest.mark.ros        # replays a bag through the nodes

BAGS = ROOT / 'bags'


def test_validate_cli_pass_and_fail(tmp_path):
    ok = subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', 'validate',
                         str(BAGS / 'clamp-slip')], capture_output=True, text=True, timeout=300)
    assert ok.returncode == 0, ok.stdout[-2000:] + ok.stderr[-2000:]
    assert 'PASS clamp-slip' in ok.stdout
    # The same bag against a sidecar claiming a stable run must fail.
    import shutil

    import yaml
    bag = tmp_path / 'clamp-slip'
    shutil.copytree(BAGS / 'clamp-slip', bag)
    shutil.copy(BAGS / 'clamp-slip.config.yaml', tmp_path)
    side = load_sidecar(find_sidecar(BAGS / 'clamp-slip'))
    side['ground_truth'] = {'stable': True, 'events': []}
    (tmp_path / 'clamp-slip.yaml').write_text(yaml.safe_dump(side))
    bad = subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', 'validate', str(bag)],
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 1 and 'FAIL clamp-slip: stable scenario flagged' in bad.stdout
