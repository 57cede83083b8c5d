"""The bag player: replay to subscribers, bad bags, playback rate, unknown types, QoS and a
clean stop on SIGINT."""

import os
import pathlib
import signal
import subprocess
import sys
import threading
import time

import pytest
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from rosbags.interfaces import (
    Qos,
    QosDurability,
    QosHistory,
    QosLiveliness,
    QosReliability,
    QosTime,
)
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.player import BagPlayer, player_qos

from conftest import ROOT, spin_until
from msgsamples import message_class, plain, sample

T0 = 1_700_000_000_000_000_000   # [ns] bag start time
TOPICS = {
    '/cell/dynamometer/wrench_batch': 'fixture_msgs/msg/WrenchBatch',
    '/cell/accelerometer/accel_batch': 'fixture_msgs/msg/AccelBatch',
    '/cell/tool/path': 'fixture_msgs/msg/ToolPath',
    '/cell/tool/position': 'geometry_msgs/msg/PointStamped',
    '/cell/clamps/state': 'fixture_msgs/msg/ClampState',
}
INFINITE = QosTime(9223372036, 854775807)
LATCHED = Qos(QosHistory.KEEP_LAST, 1, QosReliability.RELIABLE, QosDurability.TRANSIENT_LOCAL,
              INFINITE, INFINITE, QosLiveliness.AUTOMATIC, INFINITE, False)
RELIABLE = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
LATCHED_SUB = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)
BAGS = ROOT / 'bags'


def write_bag(path: pathlib.Path, topics: dict[str, str], n: int, span: float,
              storage: StoragePlugin = StoragePlugin.MCAP) -> dict[str, list]:
    """n messages per topic, interleaved over ``span`` [s] of bag time; the sent messages
    (plain) per topic, in order."""
    store = fixture_typestore()
    sent: dict[str, list] = {t: [] for t in topics}
    step = span / max(n * len(topics) - 1, 1)
    with Writer(path, version=9, storage_plugin=storage) as writer:
        conns = {t: writer.add_connection(t, m, typestore=store,
                                          offered_qos_profiles=[LATCHED] if t == '/cell/tool/path'
                                          else ())
                 for t, m in topics.items()}
        k = 0
        for j in range(n):
            for i, (topic, msgtype) in enumerate(topics.items()):
                msg = sample(msgtype, seed=1000 * i + 10 * j)
                writer.write(conns[topic], T0 + int(round(k * step * 1e9)),
                             serialize_message(msg))
                sent[topic].append(plain(msg))
                k += 1
    return sent


def player_cmd(*args: str) -> list[str]:
    return [sys.executable, '-m', 'fixture_nodes.cli.bag_player', *args]



def test_fast_playback_delivers_every_message_in_order_with_clock(ros_node, tmp_path):
    node, executor = ros_node
    bag = tmp_path / 'cell'
    sent = write_bag(bag, TOPICS, n=40, span=2.0)
    received: dict[str, list] = {t: [] for t in TOPICS}
    clock: list[int] = []
    for topic, msgtype in TOPICS.items():
        node.create_subscription(message_class(msgtype), topic,
                                 lambda m, topic=topic: received[topic].append(plain(m)),
                                 LATCHED_SUB if topic == '/cell/tool/path' else RELIABLE)
    node.create_subscription(message_class('rosgraph_msgs/msg/Clock'), '/clock',
                             lambda m: clock.append(m.clock.sec * 10**9 + m.clock.nanosec),
                             RELIABLE)
    proc = subprocess.Popen(
        player_cmd(str(bag), '--as-fast-as-possible', '--wait-for-subscribers', '1',
                   '--wait-timeout', '60', '--quiet'),
        env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        total = sum(len(v) for v in sent.values())
        spin_until(executor, lambda: sum(len(v) for v in received.values()) >= total
                   or proc.poll() is not None, 60.0)
        out, err = proc.communicate(timeout=60)
        spin_until(executor, lambda: sum(len(v) for v in received.values()) >= total
                   and clock and clock[-1] >= T0 + 1_999_999_000, 10.0)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert 'Traceback' not in err
    for topic in TOPICS:
        assert len(received[topic]) == len(sent[topic]), topic
        assert received[topic] == sent[topic], topic   # intact and in order
    assert clock, '/clock was not published'
    assert clock == sorted(clock)
    assert T0 <= clock[0] and clock[-1] <= T0 + 2_000_000_000
    assert clock[-1] >= T0 + 1_999_999_000   # ends at the last message's bag time


def test_latched_topic_keeps_its_durability(ros_node, tmp_path):
    node, executor = ros_node
    bag = tmp_path / 'latched'
    sent = write_bag(bag, {'/cell/tool/path': TOPICS['/cell/tool/path'],
                           '/cell/tool/position': TOPICS['/cell/tool/position']}, n=3, span=0.1)
    player = BagPlayer(bag, fast=True, context=node.context)
    try:
        pubs = {i.node_name: i for i in node.get_publishers_info_by_topic('/cell/tool/path')}
        deadline = time.monotonic() + 10.0
        while 'bag_player' not in pubs and time.monotonic() < deadline:
            time.sleep(0.05)
            pubs = {i.node_name: i for i in node.get_publishers_info_by_topic('/cell/tool/path')}
        assert pubs['bag_player'].qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL
        volatile = player_qos('/cell/tool/position', [])
        assert volatile.durability == DurabilityPolicy.VOLATILE and volatile.depth == 100
        stats = player.play()
        assert stats.total == 6
        # A subscriber that joins after the playback still gets the last tool path.
        got = []
        node.create_subscription(message_class(TOPICS['/cell/tool/path']), '/cell/tool/path',
                                 lambda m: got.append(plain(m)), LATCHED_SUB)
        assert spin_until(executor, lambda: got, 20.0), 'latched tool path not received'
        spin_until(executor, lambda: len(got) > 1, 0.5)
        assert got == [sent['/cell/tool/path'][-1]]   # the recorded depth: 1
    finally:
        player.close()


def test_qos_from_yaml_offers():
    def yaml(durability: int) -> str:   # rosbag2 metadata v8 style: YAML text, int enums
        return ('- history: 1\n  depth: 5\n  reliability: 2\n'
                f'  durability: {durability}\n  deadline: {{sec: 0, nsec: 0}}\n'
                '  lifespan: {sec: 0, nsec: 0}\n  liveliness: 1\n'
                '  liveliness_lease_duration: {sec: 0, nsec: 0}\n'
                '  avoid_ros_namespace_conventions: false\n')
    qos = player_qos('/x', yaml(1))
    assert qos.reliability == ReliabilityPolicy.BEST_EFFORT
    assert qos.durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert qos.depth == 5
    qos = player_qos('/x', yaml(2))
    assert qos.reliability == ReliabilityPolicy.BEST_EFFORT
    assert qos.durability == DurabilityPolicy.VOLATILE and qos.depth == 100
    fast = player_qos('/x', yaml(2), fast=True)
    assert fast.reliability == ReliabilityPolicy.RELIABLE and fast.depth >= 1000
    assert player_qos('/x', yaml(1), fast=True).depth == 5
    assert player_qos('/cell/tool/path', []).durability == DurabilityPolicy.TRANSIENT_LOCAL
    assert player_qos('/x', 'not: [valid').durability == DurabilityPolicy.VOLATILE


@pytest.mark.parametrize('target', ['dir', 'file', 'missing'])
def test_truncated_or_missing_bag_is_one_line_error(tmp_path, target):
    bag = tmp_path / 'cut'
    write_bag(bag, {'/cell/tool/position': TOPICS['/cell/tool/position']}, n=200, span=1.0)
    mcap = next(bag.glob('*.mcap'))
    data = mcap.read_bytes()
    mcap.write_bytes(data[:len(data) // 2])
    path = {'dir': bag, 'file': mcap, 'missing': tmp_path / 'nope.mcap'}[target]
    proc = subprocess.run(player_cmd(str(path), '--as-fast-as-possible'), env=dict(os.environ),
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1, proc.stderr
    assert 'Traceback' not in proc.stderr
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1, proc.stderr
    assert lines[0].startswith('bag_player: error: ') and str(path) in lines[0]


@pytest.mark.parametrize('argv', [
    ['--ros-args', '-p', 'x:=1', '--', '{bag}'],
    ['{bag}', '--ros-args', '-p', 'use_sim_time:=true', '-r', '__node:=player2'],
    ['--as-fast-as-possible', '--ros-args', '-r', '__ns:=/cell', '--', '{bag}', '--quiet'],
])
def test_bag_player_takes_ros_arguments(tmp_path, argv):
    """`bag_player` as `ros2 run` and launch call it: ROS arguments go to rclpy, not to
    argparse (which would exit 2); a missing bag is then the usual one-line error."""
    bag = tmp_path / 'nope.mcap'
    proc = subprocess.run(player_cmd(*[a.format(bag=bag) for a in argv]),
                          env=dict(os.environ), capture_output=True, text=True, timeout=60)
    assert proc.returncode == 1, proc.stderr
    assert proc.stderr.strip() == f'bag_player: error: {bag}: no such file or directory'


def test_bag_player_hands_ros_arguments_to_rclpy(ros_node, tmp_path):
    """A topic remapping given after --ros-args is applied to the player's publisher."""
    node, executor = ros_node
    bag = tmp_path / 'remap'
    sent = write_bag(bag, {'/cell/tool/position': TOPICS['/cell/tool/position']}, n=20, span=0.5)
    received: list = []
    node.create_subscription(message_class(TOPICS['/cell/tool/position']), '/remapped/position',
                             lambda m: received.append(plain(m)), RELIABLE)
    proc = subprocess.Popen(
        player_cmd(str(bag), '--as-fast-as-possible', '--no-clock', '--quiet',
                   '--wait-for-subscribers', '1', '--wait-timeout', '30', '--ros-args', '-r',
                   '/cell/tool/position:=/remapped/position'),
        env=dict(os.environ), stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        spin_until(executor, lambda: len(received) >= 20 or proc.poll() is not None, 60.0)
        out, err = proc.communicate(timeout=60)
        spin_until(executor, lambda: len(received) >= 20, 10.0)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert received == sent['/cell/tool/position']
    bad = subprocess.run(player_cmd(str(bag), '--ros-args', '-p'), env=dict(os.environ),
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and bad.stderr.startswith('bag_player: error: ROS arguments: ')
    assert len(bad.stderr.strip().splitlines()) == 1


def test_unknown_type_is_skipped_and_the_rest_plays(ros_node, tmp_path):
    node, executor = ros_node
    bag = tmp_path / 'unknown'
    store = fixture_typestore()
    msgs = [sample('geometry_msgs/msg/PointStamped', seed=k) for k in range(5)]
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        odd = writer.add_connection('/odd', 'no_such_msgs/msg/Thing', msgdef='int32 a\n',
                                    rihs01='RIHS01_' + '0' * 64)
        good = writer.add_connection('/good', 'geometry_msgs/msg/PointStamped', typestore=store)
        for k, msg in enumerate(msgs):
            writer.write(odd, T0 + k, b'\x00\x01\x00\x00\x07\x00\x00\x00')
            writer.write(good, T0 + k, serialize_message(msg))
    got = []
    node.create_subscription(message_class('geometry_msgs/msg/PointStamped'), '/good',
                             lambda m: got.append(plain(m)), RELIABLE)
    player = BagPlayer(bag, fast=True, wait_for_subscribers=1, wait_timeout=30.0,
                       clock=False, context=node.context)
    try:
        assert player.topics == ['/good']
        assert any('/odd' in w and 'no_such_msgs/msg/Thing' in w for w in player.warnings)
        stats = player.play()
        assert spin_until(executor, lambda: len(got) == len(msgs), 20.0)
    finally:
        player.close()
    assert stats.published == {'/good': 5}
    assert got == [plain(m) for m in msgs]


def test_rate_factor_scales_playback_time(ros_context, tmp_path):
    bag = tmp_path / 'second'
    write_bag(bag, {'/cell/tool/position': TOPICS['/cell/tool/position']}, n=21, span=1.0)
    player = BagPlayer(bag, rate=4.0, context=ros_context)
    try:
        t = time.monotonic()
        stats = player.play()
        wall = time.monotonic() - t
    finally:
        player.close()
    assert stats.total == 21 and stats.bag_time == pytest.approx(1.0)
    assert 0.15 < wall < 1.0, wall


def _read_until(stream, needle: str, timeout: float) -> str:
    """Read a subprocess stream on a thread until ``needle`` shows up (or timeout)."""
    seen: list[str] = []
    found = threading.Event()

    def reader():
        while True:
            chunk = stream.read(1)
            if not chunk:
                found.set()
                return
            seen.append(chunk)
            if needle in ''.join(seen[-200:]):
                found.set()

    threading.Thread(target=reader, daemon=True).start()
    found.wait(timeout)
    return ''.join(seen)


def test_player_stops_cleanly_on_sigint(tmp_path):
    bag = tmp_path / 'long'
    write_bag(bag, {'/cell/tool/position': TOPICS['/cell/tool/position']}, n=200, span=20.0)
    proc = subprocess.Popen(player_cmd(str(bag)), env=dict(os.environ), text=True,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        progress = _read_until(proc.stderr, 'bag time', 30.0)
        assert 'bag time' in progress, progress
        time.sleep(0.3)
        proc.send_signal(signal.SIGINT)
        out, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert 'Traceback' not in err
    assert 'interrupted' in out and 'played' in out


def test_sqlite3_bag_plays(ros_context, tmp_path):
    bag = tmp_path / 'sq'
    write_bag(bag, {'/cell/clamps/state': TOPICS['/cell/clamps/state']}, n=4, span=0.01,
              storage=StoragePlugin.SQLITE3)
    player = BagPlayer(bag, fast=True, context=ros_context)
    try:
        assert player.play().published == {'/cell/clamps/state': 4}
    finally:
        player.close()


def test_truncated_bag_plays_up_to_the_damage(tmp_path):
    # Cut the two-chunk Chapter 3 bag at 3/4: the first chunk is whole and is played.
    src = BAGS / 'ch3-first-pass' / 'ch3-first-pass.mcap'
    data = src.read_bytes()
    cut = tmp_path / 'cut.mcap'
    cut.write_bytes(data[:len(data) * 3 // 4])
    proc = subprocess.run([sys.executable, '-m', 'fixture_nodes.cli.bag_player', str(cut),
                           '--as-fast-as-possible', '--quiet'], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 1
    lines = proc.stderr.strip().splitlines()
    assert len(lines) == 1 and str(cut) in lines[0], proc.stderr
    import re
    match = re.search(r'playing the (\d+) messages before the damage .* after bag time '
                      r'([\d.]+) s', lines[0])
    assert match and int(match.group(1)) > 100 and float(match.group(2)) > 0.5
