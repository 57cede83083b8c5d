"""Synthetic bags (fixture_nodes.bag.synth): the bags, their sidecars, and `fixture-cell
synth`."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose
import pytest
from rosbags.interfaces import QosDurability
from rosbags.rosbag2 import Reader
import yaml

from fixture_nodes.bag import synth
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.cli import main
from fixture_nodes.model.mechanics import dynamics

# Short windows that still show what each scenario is about [s].
DURATIONS = {'ch3-first-pass': 0.2, 'ch3-last-pass': 0.2, 'liftoff': 0.7,
             'clamp-slip': 0.6, 'stable': 0.4, 'stable-fe': 0.4, 'stable-contract': 0.4,
             'liftoff-contract': 0.7, 'clamp-drop': 0.6}
TOPICS = {synth.TOPIC_TF_STATIC: 'tf2_msgs/msg/TFMessage',
          synth.TOPIC_PATH: 'fixture_msgs/msg/ToolPath',
          synth.TOPIC_WRENCH: 'fixture_msgs/msg/WrenchBatch',
          synth.TOPIC_ACCEL: 'fixture_msgs/msg/AccelBatch',
          synth.TOPIC_POSITION: 'geometry_msgs/msg/PointStamped',
          synth.TOPIC_CLAMPS: 'fixture_msgs/msg/ClampState'}


@pytest.fixture(scope='module')
def generated(tmp_path_factory):
    """Every scenario written once: name -> (run, bag directory, sidecar dict)."""
    out = tmp_path_factory.mktemp('synth')
    return {name: synth.generate(synth.SCENARIOS[name], out, DURATIONS[name], seed=3)
            for name in synth.SCENARIOS}


def read_bag(bag):
    """topic -> list of (log time [ns], message), and topic -> connection."""
    store = fixture_typestore()
    out, conns = {}, {}
    with Reader(bag) as reader:
        for conn in reader.connections:
            conns[conn.topic] = conn
        for conn, ns, raw in reader.messages():
            out.setdefault(conn.topic, []).append(
                (ns, store.deserialize_cdr(raw, conn.msgtype)))
    return out, conns


def stamp_ns(msg):
    header = msg.transforms[0].header if hasattr(msg, 'transforms') else msg.header
    return header.stamp.sec * 1_000_000_000 + header.stamp.nanosec


@pytest.mark.parametrize('name', sorted(synth.SCENARIOS))
def test_every_scenario_writes_a_bag_with_the_input_topics(generated, name):
    run, bag, data = generated[name]
    duration = DURATIONS[name]
    messages, conns = read_bag(bag)
    assert {t: c.msgtype for t, c in conns.items()} == TOPICS
    counts = {t: len(m) for t, m in messages.items()}
    batches = int(round(duration * synth.SAMPLE_RATE / synth.BATCH))
    assert counts == {synth.TOPIC_TF_STATIC: 1, synth.TOPIC_PATH: 1,
                      synth.TOPIC_WRENCH: batches,
                      synth.TOPIC_ACCEL: batches,
                      synth.TOPIC_POSITION: int(round(duration * synth.POSITION_RATE)),
                      synth.TOPIC_CLAMPS: int(round(duration
                                                    * synth.SCENARIOS[name].clamp_rate))}
    assert {t: e['count'] for t, e in data['topics'].items()} == counts
    assert synth._size(bag) < 5e6
    # Header stamps are the bag time; batches are stamped at their first sample.
    for topic, entries in messages.items():
        for ns, msg in entries:
            assert stamp_ns(msg) == ns, topic
    wrench = messages[synth.TOPIC_WRENCH]
    starts = np.array([ns for ns, _ in wrench]) - synth.START_NS
    assert_allclose(starts, np.arange(batches) * synth.BATCH * 1e5)
    config = run.config
    assert {m.header.frame_id for _, m in wrench} == {config.sensors['dynamometer'].frame_id}
    assert {m.header.frame_id for _, m in messages[synth.TOPIC_ACCEL]} == {
        config.sensors['accelerometer'].frame_id}
    assert {m.header.frame_id for _, m in messages[synth.TOPIC_POSITION]} == {'fixture'}
    # The frames of the cell: fixture -> sensors and one contact frame per element.
    ((_, frames),) = messages[synth.TOPIC_TF_STATIC]
    assert {t.child_frame_id for t in frames.transforms} == {
        *(s.frame_id for s in config.sensors.values()),
        *(f'contact_{e.name}' for e in config.elements)}
    assert all(len(m.force_x) == len(m.torque_z) == synth.BATCH
               and m.sample_period == pytest.approx(1e-4) for _, m in wrench)
    # The tool path is latched and first; clamp states name the config's clamps.
    path_conn = conns[synth.TOPIC_PATH]
    assert [q.durability for q in path_conn.ext.offered_qos_profiles] == [
        QosDurability.TRANSIENT_LOCAL]
    ns, path = messages[synth.TOPIC_PATH][0]
    assert ns == synth.START_NS and path.header.frame_id == 'fixture'
    assert path.pass_index[-1] == synth.SCENARIOS[name].pass_index and path.cutting[-1]
    last = messages[synth.TOPIC_POSITION][-1][1].point
    assert [path.x[-1], path.y[-1], path.z[-1]] == pytest.approx(
        [last.x, last.y, last.z], abs=0.01)
    assert {tuple(m.name) for _, m in messages[synth.TOPIC_CLAMPS]} == {
        tuple(e.name for e in config.clamps)}


def test_sensor_streams_are_the_truth_plus_the_stated_noise(generated):
    run, bag, data = generated['ch3-first-pass']
    messages, _ = read_bag(bag)
    force = np.concatenate([np.column_stack((m.force_x, m.force_y, m.force_z))
                            for _, m in messages[synth.TOPIC_WRENCH]])
    residual = force - run.truth.force            # dynamometer frame = fixture axes here
    assert residual.std() == pytest.approx(data['noise']['force_sigma_N'], rel=0.05)
    assert data['noise']['force_sigma_N'] == pytest.approx(
        0.01 * np.abs(run.truth.force).max())
    acc = np.concatenate([np.column_stack((m.accel_x, m.accel_y, m.accel_z))
                          for _, m in messages[synth.TOPIC_ACCEL]])
    mount = run.config.sensors['accelerometer']
    expected = dynamics.accelerometer_acceleration(
        mount.position, run.mass.center_of_mass, run.truth.velocity,
        run.truth.acceleration) @ mount.rotation
    residual = acc - expected - np.array(data['noise']['accel_bias_m_s2'])
    assert np.abs(residual.mean(axis=0)).max() < 4 * data['noise']['accel_sigma_m_s2'] / np.sqrt(
        len(acc))
    assert residual.std() == pytest.approx(data['noise']['accel_sigma_m_s2'], rel=0.05)
    # Tool positions move along -Y at the feed rate, from the bag start.
    pts = np.array([[m.point.x, m.point.y, m.point.z] for _, m in messages[synth.TOPIC_POSITION]])
    assert_allclose(pts[0], data['operation']['tool_tip_at_start_m'])
    assert_allclose(np.diff(pts[:, 1]), -data['operation']['feed_rate_m_s'] / 250.0, rtol=1e-9)
    clamps = [m.force for _, m in messages[synth.TOPIC_CLAMPS]]
    assert_allclose(clamps, [[7861.0, 5527.0]] * len(clamps))


def test_stable_has_no_event_and_the_others_name_theirs(generated):
    stable = generated['stable'][2]['ground_truth']
    assert stable['stable'] is True and stable['events'] == []
    assert max(c['slip_distance_m'] for c in stable['contacts']) < 20e-6
    assert min(c['min_normal_force_N'] for c in stable['contacts']) > 0
    lift = generated['liftoff'][2]['ground_truth']
    assert lift['stable'] is False
    assert lift['first_liftoff']['contact'] == 'L5'
    step = synth.SCENARIOS['liftoff'].feed_step[0]
    assert step < lift['first_liftoff']['time_s'] < step + 0.05
    assert all(e['time_s'] >= step for e in lift['events'])     # nothing before the step
    slip = generated['clamp-slip'][2]['ground_truth']
    assert slip['first_slip']['contact'] == 'C4'
    ramp = synth.SCENARIOS['clamp-slip'].clamp_ramp
    assert ramp.start < slip['first_slip']['time_s'] < ramp.end
    assert slip['first_liftoff'] is None
    drop = generated['clamp-drop'][2]['ground_truth']
    before = [e for e in drop['events'] if e['time_s'] < 0.5 - 1e-6]
    assert before == [] and drop['first_slip']['contact'] == 'C4'
    # The contract-only copies: the same measured data, a config with the contract's keys.
    for name in ('stable', 'liftoff'):
        base, copy = generated[name][0], generated[f'{name}-contract'][0]
        np.testing.assert_array_equal(base.wrench, copy.wrench)
        np.testing.assert_array_equal(base.accel, copy.accel)


def test_a_scenario_whose_truth_disagrees_with_its_name_is_refused():
    wrong = dataclasses.replace(synth.SCENARIOS['ch3-first-pass'], expect=('stable', None))
    with pytest.raises(synth.SynthError, match='expected no lift-off or slip.*L5 liftoff'):
        synth.run_scenario(wrong, 0.2)


@pytest.mark.parametrize('name', sorted(synth.SCENARIOS))
def test_sidecar_parses_and_names_the_events(generated, name):
    run, bag, _ = generated[name]
    side = bag.parent / f'{bag.name}.yaml'
    data = yaml.safe_load(side.read_text())
    assert data['schema'] == 'fixture-cell/synth/1' and data['scenario'] == name
    assert data['bag'] == bag.name and (bag.parent / data['config']).is_file()
    assert data['duration_s'] == DURATIONS[name] and data['seed'] == 3
    assert set(data['clamp_forces_N']) == {e.name for e in run.config.clamps}
    truth = data['truth_model']
    assert truth['clamp_model'] == synth.SCENARIOS[name].clamp_model
    assert 0.03 <= truth['damping_ratio'] <= 0.05
    assert truth['runout_m'] > 0 and truth['slip_threshold_m'] > 0
    names = {e.name for e in run.config.elements}
    gt = data['ground_truth']
    assert gt['stable'] == (gt['events'] == [])
    assert [c['name'] for c in gt['contacts']] == [e.name for e in run.config.elements]
    assert [(e['contact'], e['kind']) for e in gt['events']] == [
        (e.contact, e.kind) for e in run.truth.events]
    for e in gt['events']:
        assert e['contact'] in names and e['kind'] in ('liftoff', 'slip')
        assert 0 <= e['time_s'] <= data['duration_s']
        assert e['stamp_ns'] == data['start_stamp_ns'] + round(e['time_s'] * 1e9)
        assert e['stamp']['sec'] * 10 ** 9 + e['stamp']['nanosec'] == e['stamp_ns']
    if name.startswith('ch3'):     # the Table 3.4 cut tips the block: L5 lifts off
        assert gt['first_liftoff']['contact'] == 'L5'


def test_cli_lists_refuses_to_overwrite_and_checks_arguments(generated, capsys, tmp_path):
    assert main(['synth', '--list']) == 0
    lines = capsys.readouterr().out.splitlines()
    assert [line.split()[0] for line in lines] == list(synth.SCENARIOS)
    _, bag, _ = generated['stable']
    assert main(['synth', '--scenario', 'stable', '--out', str(bag.parent)]) == 1
    assert 'exists' in capsys.readouterr().err
    assert main(['synth', '--scenario', 'nonesuch']) == 2
    assert main(['synth', '--scenario', 'liftoff', '--duration', '0.3',
                '--out', str(tmp_path)]) == 2
    assert 'too short' in capsys.readouterr().err
    assert main(['synth', '--scenario', 'stable', '--duration', '0.205',
                '--out', str(tmp_path)]) == 2
    assert not any(tmp_path.iterdir())
    assert main(['synth', '--scenario', 'stable', '--duration', '0.2',
                '--out', str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert 'events: none (stable)' in out and synth.TOPIC_WRENCH in out
    assert (tmp_path / 'stable' / 'metadata.yaml').is_file()
    assert (tmp_path / 'stable.yaml').is_file()
