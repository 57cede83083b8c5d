"""`fixture-cell study`: the table, the JSON and the plots; a missing spec."""

import json

from fixture_nodes.cli import main
from fixture_nodes.model import studies as study

from conftest import CONFIG_DIR

STUDIES = CONFIG_DIR / 'studies'
FACTORIAL = STUDIES / 'deng2006_ch6_factorial.yaml'
SENSITIVITY = STUDIES / 'deng2006_ch6_sensitivity.yaml'


def test_cli_study_table_json_and_plots(tmp_path, capsys):
    import yaml
    data = yaml.safe_load(SENSITIVITY.read_text())
    data['layouts'] = {k: str(STUDIES / v) for k, v in data['layouts'].items()}
    data['operation'].update({'passes': 'first-last', 'positions': [0.5]})
    spec = tmp_path / 'spec.yaml'
    spec.write_text(yaml.safe_dump(data))
    plots = tmp_path / 'plots'
    assert main(['study', str(spec), '--plot-dir', str(plots)]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line[3:8].strip().isdigit()]
    assert len(rows) == 5
    assert '0.315' in rows[0] and '0.385' in rows[4]
    assert all(line.startswith(' * ') == ('L' in line.split()[-1] or 'C' in line.split()[-1])
               for line in rows)
    for name in ('liftoff.png', 'slip.png', 'sensitivity.png'):
        assert (plots / name).stat().st_size > 1000
    assert main(['study', str(CONFIG_DIR / 'deng2006_ch6_layout2.yaml'), str(spec),
                 '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['schema'] == study.SCHEMA and len(doc['cases']) == 5
    c = doc['cases'][2]
    assert c['case']['friction'] == 0.35 and len(c['contacts']) == 10
    assert c['stable'] == (c['worst_liftoff_m'] <= 0 and c['worst_slip_N'] <= 0)
    assert main(['study', str(tmp_path / 'missing.yaml')]) == 1
    assert 'cannot read study spec' in capsys.readouterr().err


def test_cli_truth_study_summary_and_overrides(tmp_path, capsys):
    """A truth study from the CLI: --samples, --criterion (the only form compared),
    --summary (JSON + CSV that give the same summary again); --static on a factorial."""
    small = STUDIES / 'criterion_vs_truth_small.yaml'
    prefix = tmp_path / 'out'
    assert main(['study', str(small), '--samples', '5', '--criterion', 'thesis',
                 '--summary', str(prefix)]) == 0
    out = capsys.readouterr().out
    assert 'criteria (3.1) against the nonlinear truth model' in out
    assert 'optimum      thesis' in out and 'force' not in out.split('confusion')[1]
    doc = json.loads((tmp_path / 'out.json').read_text())
    assert doc['samples'] == 5 and doc['truth']['criteria'] == ['thesis']
    again = study.summarize(study.read_summary_csv(tmp_path / 'out.csv'))
    assert [v.to_json()['confusion'] for v in again] == [
        v['confusion'] for v in doc['summary']['all']]
    assert main(['study', str(small), '--samples', '2', '--plot-dir', str(tmp_path)]) == 2
    assert 'a truth study has no plots' in capsys.readouterr().err
    assert main(['study', str(FACTORIAL), '--summary', str(prefix)]) == 2
    assert main(['study', str(FACTORIAL), '--samples', '3']) == 1
    assert 'samples: only for design: random' in capsys.readouterr().err


def test_cli_study_static_override(tmp_path, capsys):
    import yaml
    data = yaml.safe_load(SENSITIVITY.read_text())
    data['layouts'] = {k: str(STUDIES / v) for k, v in data['layouts'].items()}
    data['operation'].update({'passes': 'first-last', 'positions': [0.5]})
    data['sweep'] = {'friction': {'relative': [0.0]}}
    spec = tmp_path / 'spec.yaml'
    spec.write_text(yaml.safe_dump(data))
    assert main(['study', str(spec), '--static', 'frictionless', '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['factors'][-1] == 'static' and doc['cases'][0]['case']['static'] == 'frictionless'
