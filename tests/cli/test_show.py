"""`fixture-cell show`: the fixture printed, or one line naming what is wrong."""

import subprocess
import sys

import pytest
import yaml

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


@pytest.fixture
def base():
    return yaml.safe_load(CH3.read_text().replace('e9', 'e+9').replace('e6', 'e+6'))


def run_cli(*args):
    return subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', *args],
                          capture_output=True, text=True, timeout=60)


def test_cli_show_prints_the_fixture():
    result = run_cli('show', str(CH3))
    assert result.returncode == 0, result.stderr
    out = result.stdout
    for name in ('L1', 'L6', 'C1', 'C2'):
        assert f' {name} ' in out
    assert 'mass 72.900 kg' in out
    assert 'rank 6' in out
    assert '7861.0' in out


def test_cli_show_invalid_config_exits_nonzero_with_one_line(tmp_path, base):
    base['elements'][1]['normal'] = [2.0, 0.0, 0.0]
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(base))
    result = run_cli('show', str(path))
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1
    assert 'elements[1] (L2).normal' in lines[0]
    assert result.stdout == ''


def test_cli_missing_file():
    result = run_cli('show', 'no/such/file.yaml')
    assert result.returncode != 0
    assert 'cannot read' in result.stderr
