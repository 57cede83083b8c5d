"""Replays follow the data's stamps: ROS at full speed, ROS at real time with /clock and the
offline cores give the same outputs on every committed bag; replays run on private graphs;
a replay that cannot give a result says why within seconds."""

import concurrent.futures
import pathlib
import shutil
import subprocess
import sys
import time

from mcap_ros2.reader import read_ros2_messages
import numpy as np
import pytest
from rosbags.rosbag2 import Reader, Writer
import yaml

from fixture_nodes.analysis.replay_check import check
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.sidecar import find_sidecar, load_sidecar
from fixture_nodes.cell.replay import replay, replay_offline, ReplayError

from conftest import ROOT

CH3 = ROOT / 'fixture_nodes' / 'config' / 'deng2006_ch3.yaml'
WRENCH, WRENCH_TYPE = '/cell/dynamometer/wrench_batch', 'fixture_msgs/msg/WrenchBatch'
ACCEL, ACCEL_TYPE = '/cell/accelerometer/accel_batch', 'fixture_msgs/msg/AccelBatch'

BAGS = ROOT / 'bags'
COMMITTED = sorted(p.name for p in BAGS.iterdir() if (p / 'metadata.yaml').is_file())

pytestmark = pytest.mark.ros


def test_every_committed_bag_is_listed():
    assert {'ch3-first-pass', 'ch3-last-pass', 'liftoff', 'clamp-slip', 'stable', 'stable-fe',
            'stable-contract', 'liftoff-contract', 'clamp-drop'} <= set(COMMITTED)


@pytest.fixture(scope='module')
def offline():
    return {name: replay_offline(BAGS / name, keep=True) for name in COMMITTED}


@pytest.mark.parametrize('name', COMMITTED)
def test_ros_at_full_speed_equals_offline_and_passes(offline, name):
    ros = replay(BAGS / name, keep=True)
    assert ros.outputs.differences(offline[name].outputs) == []
    assert ros.outputs.samples == ros.samples_in > 0 and ros.windows > 0
    truth = load_sidecar(find_sidecar(BAGS / name))['ground_truth']
    assert check(ros, truth) == [] and check(offline[name], truth) == []


@pytest.mark.parametrize('name', ['clamp-drop', 'liftoff-contract'])
def test_ros_at_real_time_with_clock_equals_offline(offline, name):
    ros = replay(BAGS / name, keep=True, rate=1.0)
    assert ros.outputs.differences(offline[name].outputs) == []


def test_the_contract_only_copies_give_the_full_configs_results(offline):
    for name in ('stable', 'liftoff'):
        assert offline[f'{name}-contract'].outputs.differences(offline[name].outputs) == []
        config = yaml.safe_load((BAGS / f'{name}-contract.config.yaml').read_text())
        assert set(config) <= {'name', 'gravity', 'materials', 'workpiece', 'friction',
                               'element_types', 'elements', 'sensors', 'model'}
        assert config['model'] == {'damping_ratio': 0.04}


def test_stable_scenarios_predict_the_acceleration_within_5_percent(offline):
    for name in ('stable', 'stable-contract', 'stable-fe'):
        r = offline[name]
        rel = np.abs(r.rms_predicted - r.rms_measured) / r.rms_measured
        assert np.all(rel <= 0.05), (name, rel)


def without_clamp_drop(src: pathlib.Path, dst: pathlib.Path, after_ns: int) -> None:
    """A copy of ``src`` whose clamp state keeps its first value after ``after_ns``."""
    store = fixture_typestore()
    with Reader(src) as reader, Writer(dst, version=9) as writer:
        conns = {c.id: writer.add_connection(c.topic, c.msgtype, typestore=store)
                 for c in reader.connections}
        first = None
        for c, t, raw in reader.messages():
            if c.topic == '/cell/clamps/state':
                msg = store.deserialize_cdr(raw, c.msgtype)
                first = first or list(msg.force)
                if t >= after_ns:
                    msg.force = np.array(first)
                    raw = store.serialize_cdr(msg, c.msgtype)
            writer.write(conns[c.id], t, raw)


def test_the_clamp_drop_applies_from_its_stamp(offline, tmp_path):
    side = load_sidecar(find_sidecar(BAGS / 'clamp-drop'))
    drop = side['start_stamp_ns'] + int(0.5e9)
    held = tmp_path / 'clamp-held'
    without_clamp_drop(BAGS / 'clamp-drop', held, drop)
    base = replay_offline(held, config=BAGS / 'clamp-drop.config.yaml', keep=True).outputs
    got = offline['clamp-drop'].outputs
    before = got.window_end < drop
    assert before.sum() == 50
    # Before the drop the margins equal those of the bag without it, to the last bit ...
    assert np.array_equal(got.liftoff[before], base.liftoff[before])
    assert np.array_equal(got.slip[before], base.slip[before])
    # ... no alarm before it, the first one in the window that starts at it.
    alarms = np.flatnonzero(got.status.any(axis=1))
    assert alarms.size and got.window_start[alarms[0]] == drop
    assert not base.status.any()
    # The same through ROS.
    ros = replay(BAGS / 'clamp-drop', keep=True).outputs
    assert ros.differences(got) == []


def test_two_replays_at_once_each_hear_only_their_own(offline):
    names = ['stable', 'liftoff']
    with concurrent.futures.ThreadPoolExecutor(2) as pool:
        # Separate processes: rclpy contexts of one process would share one domain's lock.
        procs = list(pool.map(lambda n: subprocess.run(
            [sys.executable, '-c', f'from fixture_nodes.cell.replay import replay; '
             f'r = replay({str(BAGS / n)!r}); print(r.samples_out, r.windows)'],
            capture_output=True, text=True, timeout=600), names))
    for name, proc in zip(names, procs, strict=True):
        assert proc.returncode == 0, proc.stderr[-2000:]
        samples, windows = (int(v) for v in proc.stdout.split()[-2:])
        expected = offline[name]
        assert (samples, windows) == (expected.samples_out, expected.windows)


def test_the_output_bag_holds_inputs_and_outputs_in_data_time(tmp_path):
    out = tmp_path / 'outputs'
    r = replay(BAGS / 'stable', out_dir=out)
    side = load_sidecar(find_sidecar(BAGS / 'stable'))
    start, end = side['start_stamp_ns'], side['start_stamp_ns'] + int(1.0e9)
    topics, times = set(), []
    with (out / 'outputs.mcap').open('rb') as f:
        for m in read_ros2_messages(f):
            topics.add(m.channel.topic)
            if m.channel.topic != '/diagnostics':
                times.append(m.log_time_ns)
    assert {'/cell/dynamometer/wrench_batch', '/cell/accelerometer/accel_batch',
            '/cell/workpiece/motion_batch', '/cell/contacts/margins',
            '/cell/fixture/state'} <= topics
    assert start <= min(times) and max(times) <= end, 'one time base: data time'
    assert r.output_bag == out


def test_a_config_without_a_static_solution_fails_within_seconds(tmp_path):
    config = yaml.safe_load((BAGS / 'stable.config.yaml').read_text())
    config['gravity'] = [0.0, 0.0, 9.81]                  # pulls the part off the locators
    for e in config['elements']:
        if e['role'] == 'clamp':
            e['force'] = 1.0
            e['force_range'] = [0.0, 10000.0]
    bad = tmp_path / 'bad.yaml'
    bad.write_text(yaml.safe_dump(config))
    t0 = time.monotonic()
    with pytest.raises(ReplayError, match='dynamics_node: no valid static solution'):
        replay(BAGS / 'stable', config=bad)
    assert time.monotonic() - t0 < 30


def test_a_bag_without_a_wrench_topic_fails_with_one_line(tmp_path):
    src = BAGS / 'stable'
    dst = tmp_path / 'no-wrench'
    store = fixture_typestore()
    with Reader(src) as reader, Writer(dst, version=9) as writer:
        conns = {c.id: writer.add_connection(c.topic, c.msgtype, typestore=store)
                 for c in reader.connections if 'wrench' not in c.topic}
        for c, t, raw in reader.messages():
            if c.id in conns:
                writer.write(conns[c.id], t, raw)
    for run in (replay, replay_offline):
        with pytest.raises(ReplayError, match='no /cell/dynamometer/wrench_batch'):
            run(dst, config=BAGS / 'stable.config.yaml')
    proc = subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', 'validate', str(dst),
                           '--config', str(BAGS / 'stable.config.yaml')],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and 'Traceback' not in proc.stderr
    assert proc.stderr.count('\n') == 1 and 'wrench' in proc.stderr
    shutil.rmtree(dst)


def long_milling_bag(bag: pathlib.Path, seconds: float, rate: float = 12_000.0,
                     batch: int = 120) -> int:
    """``seconds`` of the Chapter 3 cut (a fifth of its forces) at ``rate`` [Hz] in batches
    of ``batch`` samples, wrench and accelerometer (both contract topics only); returns the
    number of batches."""
    from rosbags.rosbag2 import StoragePlugin

    from fixture_nodes.model.config import load_config
    from fixture_nodes.model.machining.milling import milling_forces, MillingCondition

    store = fixture_typestore()
    types = store.types
    cond = MillingCondition.from_operation(load_config(CH3).operation)
    n = int(seconds * rate) // batch * batch
    force = 0.2 * milling_forces(cond, np.arange(n) / rate, slices=4)[0]
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        cw = w.add_connection(WRENCH, WRENCH_TYPE, typestore=store)
        ca = w.add_connection(ACCEL, ACCEL_TYPE, typestore=store)
        for k in range(0, n, batch):
            ns = 100 * 10**9 + int(round(k / rate * 1e9))
            time_ = types['builtin_interfaces/msg/Time'](sec=ns // 10**9, nanosec=ns % 10**9)
            f = np.ascontiguousarray(force[k:k + batch].T)
            wrench = types[WRENCH_TYPE](
                header=types['std_msgs/msg/Header'](stamp=time_, frame_id='dynamometer'),
                sample_period=1 / rate, force_x=f[0], force_y=f[1], force_z=f[2],
                torque_x=np.zeros(0), torque_y=np.zeros(0), torque_z=np.zeros(0))
            a = 0.01 * f[0]
            accel = types[ACCEL_TYPE](
                header=types['std_msgs/msg/Header'](stamp=time_, frame_id='accelerometer'),
                sample_period=1 / rate, accel_x=a, accel_y=a, accel_z=a)
            w.write(cw, ns, store.serialize_cdr(wrench, WRENCH_TYPE).tobytes())
            w.write(ca, ns + 1, store.serialize_cdr(accel, ACCEL_TYPE).tobytes())
    return n // batch


def test_a_long_fast_replay_records_every_output(tmp_path):
    """14 s of data through the whole suite as fast as it goes: every motion batch and
    margins window recorded. The ten windows of each coalesced batch, taken once per
    executor pass by the view and the recorder, once piled up in the recorder's
    subscription (keep-last 1000) until the oldest were dropped: 1,120 of the 1,200 windows
    of a 12 s bag, and the replay ended with 'stopped making progress'."""
    bag = tmp_path / 'long'
    batches = long_milling_bag(bag, 14.0)
    result = replay(bag, CH3, stall=10.0, keep=True)
    assert result.samples_out == result.samples_in == batches * 120
    # 10 ms windows, 120 samples at 12 kHz each: one per batch, each once.
    ends = result.outputs.window_end
    assert len(ends) == batches and len(set(ends.tolist())) == batches
    assert result.outputs.differences(replay_offline(bag, CH3, keep=True).outputs) == []
