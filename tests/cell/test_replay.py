"""The committed synthetic bags replayed through the real nodes over rclpy, checked against
their sidecars' ground truth (fixture_nodes.cell.replay, `fixture-cell validate`)."""

import subprocess
import sys

import numpy as np
import pytest

from fixture_nodes.cell.replay import check, find_sidecar, load_sidecar, replay

from conftest import ROOT

BAGS = ROOT / 'bags'


def truth_of(bag):
    data = load_sidecar(find_sidecar(bag))
    return data['ground_truth']


@pytest.fixture(scope='module')
def results():
    return {}


def result(results, name):
    if name not in results:
        results[name] = replay(BAGS / name)
    return results[name]


@pytest.mark.parametrize('name', ['ch3-first-pass', 'liftoff', 'clamp-slip', 'stable',
                                  'ch3-last-pass', 'stable-fe'])
def test_every_sample_in_gives_a_sample_out(results, name):
    r = result(results, name)
    assert r.samples_in > 5000
    assert r.samples_out == r.samples_in
    assert r.windows == r.samples_in // 100


def test_liftoff_flagged_at_the_right_contact_in_the_right_window(results):
    r = result(results, 'liftoff')
    truth = truth_of(BAGS / 'liftoff')
    contact, t = truth['first_liftoff']['contact'], float(truth['first_liftoff']['time_s'])
    hits = [e for e in r.events if e.kind == 'liftoff' and e.contact == contact]
    assert hits, [(e.kind, e.contact) for e in r.events]
    window = r.bag_duration / r.windows
    assert -0.02 <= hits[0].time - t <= window + 0.02
    # Before the feed step nothing lifts off.
    assert all(e.time > 0.5 for e in r.events if e.kind == 'liftoff')
    assert check(r, truth) == []


def test_clamp_slip_flagged_at_the_named_clamp(results):
    r = result(results, 'clamp-slip')
    truth = truth_of(BAGS / 'clamp-slip')
    assert any(e.kind == 'slip' and e.contact == truth['first_slip']['contact']
               for e in r.events)
    assert check(r, truth) == []


def test_stable_run_never_flagged(results):
    r = result(results, 'stable')
    assert r.events == []
    assert np.all(r.worst_liftoff < 0) and np.all(r.worst_slip < 0)
    # Predicted against measured RMS acceleration at the accelerometer, per axis.
    rel = np.abs(r.rms_predicted - r.rms_measured) / r.rms_measured
    assert rel.max() < 0.10, rel
    assert check(r, truth_of(BAGS / 'stable')) == []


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
    side = load_sidecar(find_sidecar(BAGS / 'clamp-slip'))
    side['ground_truth'] = {'stable': True, 'events': []}
    (tmp_path / 'clamp-slip.yaml').write_text(yaml.safe_dump(side))
    bad = subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', 'validate', str(bag)],
                         capture_output=True, text=True, timeout=300)
    assert bad.returncode == 1 and 'FAIL clamp-slip: stable scenario flagged' in bad.stdout


def test_truncated_bag_plays_up_to_the_damage(tmp_path):
    # Cut the two-chunk Chapter 3 bag at 3/4: the first chunk is whole and is played.
    src = BAGS / 'ch3-first-pass' / 'ch3-first-pass.mcap'
    data = src.read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:len(data) * 3 // 4])
    proc = subprocess.run([sys.executable, '-m', 'fixture_nodes.bag.player', str(cut),
                           '--as-fast-as-possible', '--quiet'], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(cut) in lines[0], proc.stderr
    import re
    match = re.search(r'playing the (\d+) messages before the damage .* after bag time '
                      r'([\d.]+) s', lines[0])
    assert match and int(match.group(1)) > 100 and float(match.group(2)) > 0.5


def test_dynamics_node_runs_with_mre5_on_a_replayed_bag(results, tmp_path):
    """MRE5 through the nodes, on the bag whose truth has an elastic part (its sidecar asks
    for MRE5): the FE compliance of the part at start-up, in series with the contacts
    (3.27), every sample predicted, the fixture state equal to the library's MRE5 model,
    the prediction within 10 % of the measured RMS acceleration; at MRE4 (rigid part) the
    same bag is missed by far more."""
    from fixture_msgs.msg import FixtureState
    from fixture_nodes.cell.replay import _read_messages, resolve_config
    from fixture_nodes.model import compliance
    from fixture_nodes.model.config import load_config
    from fixture_nodes.model.mechanics.system import FixtureModel
    bag = BAGS / 'stable-fe'
    sidecar = find_sidecar(bag)
    truth = load_sidecar(sidecar)
    assert truth['predictor']['mre_level'] == 5
    r = replay(bag, out_dir=tmp_path / 'out')
    assert r.samples_out == r.samples_in > 5000
    assert check(r, truth['ground_truth']) == []
    states = _read_messages(tmp_path / 'out', '/cell/fixture/state', FixtureState)
    cfg = load_config(resolve_config(truth['config'], sidecar.parent))
    k_w = compliance.initial_compliance(cfg).stiffness[0]      # from the disk cache now
    first = states[0]
    rigid = FixtureModel(cfg, clamp_forces=first.clamp_force)
    mre5 = FixtureModel(cfg, clamp_forces=first.clamp_force, workpiece_stiffness=k_w)
    np.testing.assert_allclose(first.stiffness_z, mre5.local_stiffness[:, 2], rtol=1e-6)
    np.testing.assert_allclose(first.natural_frequencies, mre5.natural_frequencies, rtol=1e-6)
    assert np.all(np.asarray(first.natural_frequencies) < rigid.natural_frequencies)
    rigid_run = replay(bag, mre_level=4)
    miss = np.abs(rigid_run.rms_predicted / rigid_run.rms_measured - 1.0)
    assert miss.min() > 0.3


def test_mre_table_on_a_recorded_bag(capsys):
    """`fixture-cell mre --bag`: Table 5.5 on recorded data, one replay per level."""
    import json

    from fixture_nodes.cli import main
    assert main(['mre', '--bag', str(BAGS / 'stable-fe'), '--json']) == 0
    err = np.abs(np.array(json.loads(capsys.readouterr().out)['error_percent']))
    assert err.shape == (6, 3)
    assert np.all(err[5] < 10.0) and np.all(err[4] > 30.0)
