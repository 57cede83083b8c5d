"""`fixture-cell analyze` and `harmonic`: what they print, write and exit with."""

import json
import subprocess
import sys

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


def run_cli(*args):
    return subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', *args],
                          capture_output=True, text=True, timeout=120)


def test_cli_analyze_prints_converged_static_solution_and_frequencies():
    result = run_cli('analyze', str(CH3))
    assert result.returncode == 0, result.stderr
    assert 'static solution (eq. 3.19): residual' in result.stdout
    assert 'natural frequencies [Hz]:' in result.stdout
    assert 'stability (eq. 3.1' in result.stdout
    for name in ('L1', 'C2'):
        assert f' {name} ' in result.stdout


def test_cli_analyze_json_schema(tmp_path):
    result = run_cli('analyze', str(CH3), '--json', '--plot', str(tmp_path / 'stem.png'))
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    assert out['schema'] == 'fixture-cell/analyze/1'
    assert out['static']['relative_residual'] <= 1e-6
    assert len(out['natural_frequencies_Hz']) == 6
    assert [c['name'] for c in out['margins']['contacts']] == [
        'L1', 'L2', 'L3', 'L4', 'L5', 'L6', 'C1', 'C2']
    assert {'liftoff_m', 'slip_N', 'status'} <= out['margins']['contacts'][0].keys()
    assert (tmp_path / 'stem.png').stat().st_size > 10000


def test_cli_harmonic_plot(tmp_path):
    result = run_cli('harmonic', str(CH3), '--rpm-range', '1000,4000,500', '--plot',
                     str(tmp_path / 'h.png'))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / 'h.png').stat().st_size > 10000


def test_cli_bad_clamp_forces():
    result = run_cli('analyze', str(CH3), '--clamp-forces', '100')
    assert result.returncode == 2
    assert '--clamp-forces: expected 2 values' in result.stderr


def test_cli_analyze_static_variant_criterion_and_steady_state():
    """--static, --criterion hertz and --steady-state reach the model and the JSON; the
    static variant changes the static solution as it says (no tangential force at the
    clamps), and the steady state differs from the response from rest."""
    ch6 = CONFIG_DIR / 'deng2006_ch6_layout1.yaml'
    runs = {}
    for extra in ([], ['--static', 'clamp-loads', '--criterion', 'hertz'],
                  ['--steady-state', '--damping-ratio', '0.05'],
                  ['--from-rest', '--damping-ratio', '0.05']):
        result = run_cli('analyze', str(ch6), '--json', *extra)
        assert result.returncode == 0, result.stderr
        runs[' '.join(extra)] = json.loads(result.stdout)
    default, variant, steady, rest = runs.values()
    assert default['static_variant'] == 'optimum' and default['criterion'] == 'thesis'
    assert default['operation']['start'] == 'rest'
    assert variant['static_variant'] == 'clamp-loads' and variant['criterion'] == 'hertz'
    clamps = [c for c in variant['static']['contacts'] if c['role'] == 'clamp']
    assert all(c['tangential_force_N'] == [0.0, 0.0] for c in clamps)
    assert steady['operation']['start'] == 'steady-state'
    assert rest['operation']['start'] == 'rest'
    assert ([c['slip_N'] for c in steady['margins']['contacts']]
            != [c['slip_N'] for c in rest['margins']['contacts']])
    text = run_cli('analyze', str(ch6), '--static', 'frictionless', '--steady-state',
                   '--damping-ratio', '0.05')
    assert 'in the periodic steady state' in text.stdout
    assert 'thesis form, frictionless static model' in text.stdout
    bad = run_cli('analyze', str(ch6), '--static', 'exact')
    assert bad.returncode == 2 and "invalid choice: 'exact'" in bad.stderr
    held = run_cli('analyze', str(CONFIG_DIR / 'deng2006_ch7.yaml'), '--static',
                   'frictionless', '--static-only')
    assert held.returncode == 1 and 'without friction (static variant frictionless)' in \
        held.stderr
