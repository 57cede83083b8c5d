"""NC programs on the command line: `fixture-cell toolpath --gcode`, `geometry` with a
program, `clamps --gcode`; refused programs write nothing."""

import json

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.cli import main
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.model.machining.gcode import read_program
from fixture_nodes.model.machining.tooltable import load_tool_table

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
CH5 = CONFIG_DIR / 'deng2006_ch5.yaml'
PROGRAMS = CONFIG_DIR / 'programs'
TOOLS = PROGRAMS / 'tools.yaml'
# Two passes of the Ch. 3 step at 0.1 mm/tooth (F1000 at 2500 rpm, 4 flutes).
TWO = """(two passes of the Ch. 3 step)
G21 G90 G94
T1 M6
S2500 M3
G0 X150 Y167.7 Z5
Z-5
G1 Y-167.7 F1000
G0 Z5
G0 X137.3 Y167.7
Z-5
G1 Y-167.7
G0 Z5
M30
"""


@pytest.fixture
def two(tmp_path):
    path = tmp_path / 'two.nc'
    path.write_text(TWO)
    return path


def test_toolpath_from_a_program(tmp_path, capsys):
    out = tmp_path / 'pocket.yaml'
    assert main(['toolpath', '--gcode', str(PROGRAMS / 'deng2006_ch5_pocket.nc'), '--tools',
                 str(TOOLS), '--config', str(CH5), '--out', str(out)]) == 0
    text = capsys.readouterr().out.splitlines()
    assert text[0].startswith(f'wrote {out}: deng2006_ch5_pocket, 1650 waypoints, 250 passes')
    assert text[1] == ('deng2006_ch5_pocket.nc: G54 offset [0, 0, 0.0381] m (config '
                       'operation.work_offset), chord tolerance 0.01 mm')
    written = tp.ToolPath.load(out)
    direct = read_program(PROGRAMS / 'deng2006_ch5_pocket.nc', load_tool_table(TOOLS),
                          load_config(CH5)).toolpath
    assert written.digest() == direct.digest()
    # --work-offset replaces the config's; a coarser chord tolerance gives fewer chords.
    other = tmp_path / 'other.yaml'
    assert main(['toolpath', '--gcode', str(PROGRAMS / 'deng2006_ch5_pocket.nc'), '--tools',
                 str(TOOLS), '--config', str(CH5), '--out', str(other), '--work-offset',
                 '0.001,0,0.0381', '--chord-tolerance', '1e-4']) == 0
    assert 'G54 offset [0.001, 0, 0.0381] m (given)' in capsys.readouterr().out
    coarse = tp.ToolPath.load(other)
    assert len(coarse.x) < len(written.x)
    assert coarse.x[0] == pytest.approx(written.x[0] + 0.001)


def test_a_refused_program_writes_nothing(tmp_path, two, capsys):
    bad = tmp_path / 'bad.nc'
    bad.write_text(TWO.replace('G1 Y-167.7\n', 'G1 Y-167.7 B10\n'))
    out = tmp_path / 'path.yaml'
    assert main(['toolpath', '--gcode', str(bad), '--tools', str(TOOLS), '--config', str(CH3),
                 '--out', str(out)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert err == ['fixture-cell: error: bad.nc, line 11 "G1 Y-167.7 B10": unsupported word '
                   'B10: rotary axis B is not supported (X, Y, Z only)']
    assert not out.exists()
    # A thesis operation or a program, not both, not neither.
    assert main(['toolpath', 'step', '--gcode', str(two), '--config', str(CH3), '--out',
                 str(out)]) == 2
    assert main(['toolpath', '--config', str(CH3), '--out', str(out)]) == 2
    assert not out.exists()
    # A bad tool table is named.
    table = tmp_path / 'tools.yaml'
    table.write_text('tools: {1: {diameter: 0.01}}\n')
    assert main(['toolpath', '--gcode', str(two), '--tools', str(table), '--config', str(CH3),
                 '--out', str(out)]) == 2
    assert 'tools.1.flutes: missing value' in capsys.readouterr().err


def test_geometry_of_a_program_is_the_generators(two, tmp_path, capsys):
    assert main(['geometry', str(CH3), str(two), '--tools', str(TOOLS), '--json',
                 '--cache-dir', str(tmp_path)]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data['operation_id'] == 'two' and data['warnings'] == []
    ch3 = load_config(CH3)
    expected = geo.build_schedule(ch3, tp.step_milling(ch3, 0.0254, 0.005, 0.0127, 0.005))
    rows = expected.pass_rows()
    assert [p['pass_index'] for p in data['passes']] == [1, 2]
    assert_allclose([p['mass_kg'] for p in data['passes']],
                    [expected.mass[rows[1]], expected.mass[rows[2]]], rtol=1e-9)
    assert main(['geometry', str(CH3), str(two), '--tools', str(TOOLS), '--cache-dir',
                 str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert text.startswith('two.nc: G54 offset [0, 0, 0.15] m (config operation.work_offset)')


def test_clamps_along_a_program_are_the_step_paths(two, tmp_path, capsys):
    # The light Ch. 3 cut with the spindle speed at exactly the program's 2500 rpm.
    text = CH3.read_text().replace('feed_per_tooth: 6.0e-4', 'feed_per_tooth: 1.0e-4')
    config = tmp_path / 'light.yaml'
    config.write_text(text.replace('spindle_speed: 261.7994', 'spindle_speed: '
                                   f'{2500 * np.pi / 30!r}'))
    common = ['clamps', str(config), '--passes', '2', '--method', 'ray', '--json']
    assert main(common + ['--step-width', '0.0254', '--step-depth', '0.005']) == 0
    (step,) = json.loads(capsys.readouterr().out)['plans']
    assert main(common + ['--gcode', str(two), '--tools', str(TOOLS)]) == 0
    (program,) = json.loads(capsys.readouterr().out)['plans']
    assert program['pass'] == step['pass'] == 'pass 2'
    assert_allclose(list(program['forces_N'].values()), list(step['forces_N'].values()),
                    rtol=1e-6)
    assert program['part'].startswith('two.nc line 11: 2500 rpm, 1000 mm/min, feed direction '
                                      '[0.0, -1.0, 0.0]; part 72.85 kg')
    # A pass the program does not have.
    assert main(common[:3] + ['7', '--gcode', str(two), '--tools', str(TOOLS)]) == 2
    assert 'pass 7 has no cutting move' in capsys.readouterr().err
