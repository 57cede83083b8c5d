"""`fixture-cell analyze` and `harmonic`: what they print, write and exit with."""

import contextlib
import io
import json
import subprocess
import sys
import types

import numpy as np
import pytest

from fixture_nodes.cli import main

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


def run_cli(*args):
    """``fixture-cell ARGS`` in this process (main() is the console script's body): its exit
    code and what it printed. One test below runs the real command in a subprocess."""
    out, err = io.StringIO(), io.StringIO()
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        code = main(list(args))
    return types.SimpleNamespace(returncode=code, stdout=out.getvalue(),
                                 stderr=err.getvalue())


def test_cli_analyze_prints_converged_static_solution_and_frequencies():
    result = subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', 'analyze', str(CH3)],
                            capture_output=True, text=True, timeout=120)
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


@pytest.mark.parametrize('option, value, reason', [
    ('--feed-per-tooth', 'inf', '--feed-per-tooth: not a finite number (inf)'),
    ('--feed-per-tooth', '0.5', '--feed-per-tooth: must be <= 0.01 m, got 0.5'),
    ('--rpm', '0', '--rpm: must be > 0 rev/min, got 0'),
    ('--rpm', '-2500', '--rpm: must be > 0 rev/min, got -2500'),
    ('--mu', 'nan', '--mu: not a finite number (nan)'),
    ('--damping-ratio', '2', '--damping-ratio: must be <= 1, got 2'),
    ('--axial-depth', '-0.001', '--axial-depth: must be > 0 m, got -0.001'),
])
def test_cli_values_are_refused_as_the_loader_refuses_them(capsys, option, value, reason):
    # The config loader's ranges (schema.RANGES); inf used to give NaN margins and the
    # verdict STABLE, nan and -2500 tracebacks, 0 and 2 were silently used or ignored.
    assert main(['analyze', str(CH3), f'{option}={value}']) == 2
    err = capsys.readouterr().err.splitlines()
    assert err[-1] == f'fixture-cell analyze: error: {reason}'
    assert not any('Traceback' in line for line in err)


def test_cli_clamp_forces_above_the_rated_range_are_refused(capsys):
    assert main(['analyze', str(CH3), '--clamp-forces', '20000,20000']) == 2
    err = capsys.readouterr().err.splitlines()
    assert err == ['fixture-cell: error: --clamp-forces: C1 20000 N is outside its '
                   'force_range [1000, 10000] N']


def test_cli_config_with_an_absurd_density_is_an_error(tmp_path, capsys):
    # 1e300 kg/m^3 passed `analyze --static-only` with an inf/NaN residual and exit 0.
    path = tmp_path / 'dense.yaml'
    path.write_text(CH3.read_text().replace('density: 2700.0', 'density: 1.0e300'))
    assert main(['analyze', str(path), '--static-only']) == 1
    err = capsys.readouterr().err.splitlines()
    assert err == [f'fixture-cell: error: {path}: materials.al7075_t6.density: must be <= '
                   '100000 kg/m^3, got 1e+300']


def test_cli_a_nan_margin_is_never_a_verdict(capsys, monkeypatch):
    # Whatever makes a margin NaN (here: the simulation, patched), no STABLE is printed.
    from fixture_nodes.cli import fixture
    real = fixture.simulate_operation

    def nan_margins(*args, **kwargs):
        result = real(*args, **kwargs)
        result.margins.liftoff[0] = np.nan
        return result
    monkeypatch.setattr(fixture, 'simulate_operation', nan_margins)
    assert main(['analyze', str(CH3)]) == 1
    captured = capsys.readouterr()
    assert 'STABLE' not in captured.out
    assert captured.err.splitlines() == [
        'fixture-cell: error: the stability margins of L1 are not finite (NaN/inf): no verdict']
