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
