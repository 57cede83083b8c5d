"""The committed synthetic bags replayed through the real nodes over rclpy, checked against
their sidecars' ground truth (fixture_nodes.cell.replay, `fixture-cell validate`)."""

import numpy as np
import pytest

from fixture_nodes.analysis.replay_check import check
from fixture_nodes.cell.replay import find_sidecar, load_sidecar, replay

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


def test_dynamics_node_runs_with_mre5_on_a_replayed_bag(results, tmp_path):
    """MRE5 through the nodes, on the bag whose truth has an elastic part (its sidecar asks
    for MRE5): the FE compliance of the part at start-up, in series with the contacts
    (3.27), every sample predicted, the fixture state equal to the library's MRE5 model,
    the prediction within 10 % of the measured RMS acceleration; at MRE4 (rigid part) the
    same bag is missed by far more."""
    from rosbags.rosbag2 import Reader

    from fixture_nodes.bag.io import fixture_typestore
    from fixture_nodes.bag.sidecar import bag_config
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
    store = fixture_typestore()
    with Reader(tmp_path / 'out') as reader:
        conns = [c for c in reader.connections if c.topic == '/cell/fixture/state']
        states = [store.deserialize_cdr(raw, c.msgtype)
                  for c, _, raw in reader.messages(connections=conns)]
    cfg = load_config(bag_config(bag))
    # The truth's FE discretisation, as the sidecar asks (from the disk cache now).
    options = compliance.FEOptions(refine_size=truth['predictor']['fe_refine_size'])
    k_w = compliance.initial_compliance(cfg, options).stiffness[0]
    first = states[0]
    rigid = FixtureModel(cfg, clamp_forces=first.clamp_force)
    mre5 = FixtureModel(cfg, clamp_forces=first.clamp_force, workpiece_stiffness=k_w)
    # The node solved the statics of its own inputs (mass from the geometry node, clamps from
    # the message), Newton-polished to rounding like the library's (the rigid part is
    # checked apart below).
    np.testing.assert_allclose(first.stiffness_z, mre5.local_stiffness[:, 2], rtol=1e-9)
    np.testing.assert_allclose(first.natural_frequencies, mre5.natural_frequencies, rtol=1e-9)
    assert np.all(np.asarray(first.natural_frequencies) < rigid.natural_frequencies)
    rigid_run = replay(bag, mre_level=4)
    miss = np.abs(rigid_run.rms_predicted / rigid_run.rms_measured - 1.0)
    assert miss.min() > 0.3
