"""A synthetic bag of a pass of an NC program (`fixture-cell synth --gcode`): the same bag as
the thesis scenario of that pass, and it replays and validates (ROS and offline)."""

import dataclasses
import subprocess
import sys

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.bag import synth
from fixture_nodes.bag.scenarios import program_scenario
from fixture_nodes.cli import main
from fixture_nodes.model.config import load_config
from fixture_nodes.ros import toolpath_from_msg

from .test_synth import read_bag
from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
PROGRAMS = CONFIG_DIR / 'programs'
STEP = PROGRAMS / 'deng2006_ch3_step.nc'
TOOLS = PROGRAMS / 'tools.yaml'
DURATION = 0.2


@pytest.fixture(scope='module')
def program_bag(tmp_path_factory):
    """Pass 1 of the Ch. 3 step program, with the sensor noise of ch3-first-pass."""
    out = tmp_path_factory.mktemp('program')
    scenario = dataclasses.replace(program_scenario(str(STEP), str(CH3), str(TOOLS), 1),
                                   noise_key='ch3-first-pass')
    return synth.generate(scenario, out, DURATION, seed=3)


def test_program_pass_is_the_thesis_scenario(program_bag, tmp_path):
    run, bag, data = program_bag
    ref_run, ref_bag, ref = synth.generate(synth.SCENARIOS['ch3-first-pass'], tmp_path,
                                           DURATION, seed=3)
    # The program's S2500 and F6000 are Table 3.4's; the config's operation rounds the
    # spindle speed to 261.7994 rad/s, hence not bit for bit: the same until the first
    # slip, the same events after it (the stick-slip truth amplifies the 1e-7 difference).
    events, ref_events = data['ground_truth']['events'], ref['ground_truth']['events']
    first = int(ref_events[0]['time_s'] * synth.SAMPLE_RATE)
    assert first > 500
    assert_allclose(run.wrench[:first], ref_run.wrench[:first], rtol=1e-5,
                    atol=1e-6 * np.abs(ref_run.wrench).max())
    assert_allclose(run.accel[:first], ref_run.accel[:first], rtol=1e-4,
                    atol=1e-4 * np.abs(ref_run.accel).max())
    assert_allclose(run.positions, ref_run.positions, atol=1e-9)
    assert [(e['contact'], e['kind']) for e in events] == [
        (e['contact'], e['kind']) for e in ref_events]
    assert_allclose([e['time_s'] for e in events], [e['time_s'] for e in ref_events],
                    atol=1e-3)
    assert data['operation']['path'] == 'program'
    assert data['operation']['program_line'] == 17
    assert data['operation']['spindle_speed_rpm'] == pytest.approx(2500.0)
    messages, _ = read_bag(bag)
    ((_, msg),) = messages[synth.TOPIC_PATH]
    ((_, ref_msg),) = read_bag(ref_bag)[0][synth.TOPIC_PATH]
    path, ref_path = toolpath_from_msg(msg), toolpath_from_msg(ref_msg)
    assert_allclose(path.points, ref_path.points, atol=1e-12)
    assert np.array_equal(path.cutting, ref_path.cutting)
    # The config beside the bag has the program's operation and loads.
    config = load_config(bag.parent / data['config'])
    assert config.operation.spindle_speed == pytest.approx(2500 * np.pi / 30, rel=1e-12)
    assert config.operation.tool == run.toolpath.tool


@pytest.mark.parametrize('offline', [True, False], ids=['offline', 'ros'])
def test_program_bag_replays_and_validates(program_bag, offline):
    _, bag, _ = program_bag
    cmd = [sys.executable, '-m', 'fixture_nodes.cli', 'validate', str(bag)]
    result = subprocess.run(cmd + (['--offline'] if offline else []), capture_output=True,
                            text=True, timeout=300)
    assert result.returncode == 0, result.stdout[-2000:] + result.stderr[-2000:]
    assert f'PASS {bag.name}' in result.stdout


def test_synth_cli_with_a_program(tmp_path, capsys):
    assert main(['synth', '--gcode', str(STEP), '--tools', str(TOOLS), '--config', str(CH3),
                 '--pass', '2', '--duration', '0.1', '--name', 'step2', '--out',
                 str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert out.startswith(f'{tmp_path / "step2"}/: 0.1 s of step2')
    side = (tmp_path / 'step2.yaml').read_text()
    assert 'pass_index: 2' in side and (tmp_path / 'step2.config.yaml').is_file()
    # Refusals: no config; a pass that starts cutting inside the part; a refused program.
    assert main(['synth', '--gcode', str(STEP), '--tools', str(TOOLS), '--out',
                 str(tmp_path)]) == 2
    assert '--gcode needs --config' in capsys.readouterr().err
    pocket = ['synth', '--gcode', str(PROGRAMS / 'deng2006_ch5_pocket.nc'), '--tools',
              str(TOOLS), '--config', str(CONFIG_DIR / 'deng2006_ch5.yaml'), '--out',
              str(tmp_path)]
    assert main(pocket) == 2
    assert 'pass 1 starts cutting along the tool axis (line 20)' in capsys.readouterr().err
    assert main(pocket + ['--pass', '2']) == 2
    assert 'pass 2 starts cutting inside the part (line 24)' in capsys.readouterr().err
    assert main(['synth', '--gcode', str(STEP), '--config', str(CH3), '--out',
                 str(tmp_path)]) == 2
    assert 'line 11 "T1 M6": T1: no tool table given' in capsys.readouterr().err
    assert not (tmp_path / 'deng2006_ch3_step-pass1').exists()
