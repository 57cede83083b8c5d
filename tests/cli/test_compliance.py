"""`fixture-cell compliance`, `toolpath` and `mre`: what they print and exit with."""

from conftest import CONFIG_DIR


def test_compliance_and_mre_cli(tmp_path, capsys, monkeypatch):
    import json

    from fixture_nodes.cli import main
    monkeypatch.setenv('FIXTURE_CELL_CACHE', str(tmp_path / 'cache'))
    ch5 = str(CONFIG_DIR / 'deng2006_ch5.yaml')
    # Large patches and elements (the command cannot set the patch refinement): 3 s.
    assert main(['compliance', ch5, '--json', '--patch-radius', '0.02', '--mesh-size',
                 '0.03']) == 0
    out = json.loads(capsys.readouterr().out)
    (level,) = out['levels']
    assert level['removed_fraction'] == 0.0 and set(level['k_w_N_per_m']) >= {'L1', 'C2'}
    assert all(fe < rigid for fe, rigid in zip(level['natural_frequencies_fe_Hz'],
                                               level['natural_frequencies_rigid_Hz'],
                                               strict=True))
    path = tmp_path / 'pocket.yaml'
    assert main(['toolpath', 'pocket', '--config', ch5, '--out', str(path), '--size',
                 '0.0889,0.1143', '--depth', '0.00508', '--level-depth', '0.00254']) == 0
    capsys.readouterr()
    assert main(['mre', ch5, str(path), '--passes', '999']) == 1
    assert 'pass 999 removes no material' in capsys.readouterr().err
    assert main(['compliance', ch5, '--patch-radius', '-1']) == 2
