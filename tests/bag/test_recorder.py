"""The recorder: records what was published (read back by rosbags and mcap), refuses an
existing output, closes the bag on SIGINT."""

import os
import signal
import subprocess
import sys
import time

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rosbags.interfaces import (
    QosDurability,
)
from rosbags.rosbag2 import Reader

from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.recorder import Recorder
from fixture_nodes.cli import main

from conftest import spin_until
from msgsamples import message_class, plain, sample

RELIABLE = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
LATCHED_SUB = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL)



def test_recorder_writes_what_was_published(ros_node, tmp_path):
    node, executor = ros_node
    out = tmp_path / 'rec'
    names = {'/rec/wrench_batch': 'fixture_msgs/msg/WrenchBatch',
             '/rec/accel_batch': 'fixture_msgs/msg/AccelBatch',
             '/rec/tool_path': 'fixture_msgs/msg/ToolPath',
             '/rec/position': 'geometry_msgs/msg/PointStamped',
             '/rec/clamps': 'fixture_msgs/msg/ClampState'}
    pubs = {t: node.create_publisher(message_class(m), t,
                                     LATCHED_SUB if t == '/rec/tool_path' else RELIABLE)
            for t, m in names.items()}
    sent: dict[str, list] = {t: [] for t in names}
    # Published before the recorder exists: only transient-local durability brings it in.
    latched = sample(names['/rec/tool_path'], seed=7)
    pubs['/rec/tool_path'].publish(latched)
    sent['/rec/tool_path'].append(plain(latched))
    before = time.time_ns()
    recorder = Recorder(out, list(names), context=node.context, discovery_period=0.1)
    recorder.start()
    try:
        assert spin_until(executor, lambda: all(p.get_subscription_count() >= 1
                                                for p in pubs.values()), 20.0)
        for k in range(5):
            for i, (topic, msgtype) in enumerate(names.items()):
                if topic == '/rec/tool_path' and k:
                    continue
                msg = sample(msgtype, seed=100 * i + k + 1)
                if topic != '/rec/tool_path':
                    pubs[topic].publish(msg)
                    sent[topic].append(plain(msg))
        expected = {t: len(v) for t, v in sent.items()}
        assert spin_until(executor, lambda: recorder.counts == expected, 20.0), recorder.counts
    finally:
        counts = recorder.stop()
    after = time.time_ns()
    assert counts == expected
    assert recorder.stop() == counts   # idempotent
    assert '/rec/position' in recorder.summary()
    assert (out / 'metadata.yaml').is_file()

    store = fixture_typestore()
    got: dict[str, list] = {t: [] for t in names}
    with Reader(out) as reader:
        for conn in reader.connections:
            assert conn.msgtype == names[conn.topic]
            durability = conn.ext.offered_qos_profiles[0].durability
            assert (durability == QosDurability.TRANSIENT_LOCAL) == (conn.topic ==
                                                                     '/rec/tool_path')
        for conn, stamp, raw in reader.messages():
            assert before - 10**9 <= stamp <= after   # receive time as log time
            got[conn.topic].append(plain(store.deserialize_cdr(raw, conn.msgtype)))
    assert got == sent

    decoded: dict[str, list] = {t: [] for t in names}
    with recorder.bag_file.open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, channel, _, msg in reader.iter_decoded_messages():
            assert schema.name == names[channel.topic]
            decoded[channel.topic].append(plain(msg))
    assert decoded == sent


def test_recorder_refuses_an_existing_output(tmp_path, capsys):
    out = tmp_path / 'exists'
    out.mkdir()
    assert main(['record', '-o', str(out), '--topics', '/x', '--quiet']) == 1
    err = capsys.readouterr().err
    assert str(out) in err and 'exists' in err and len(err.strip().splitlines()) == 1
    assert main(['record', '-o', str(tmp_path / 'new')]) == 2   # --topics or --all required


def test_recorder_closes_the_bag_on_sigint(ros_node, tmp_path):
    node, executor = ros_node
    out = tmp_path / 'sig'
    pub = node.create_publisher(message_class('geometry_msgs/msg/PointStamped'), '/sig/p',
                                RELIABLE)
    proc = subprocess.Popen(
        [sys.executable, '-m', 'fixture_nodes.cli', 'record', '-o', str(out), '--topics', '/sig/p',
         '--discovery-period', '0.1'],
        env=dict(os.environ), text=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    try:
        assert spin_until(executor, lambda: pub.get_subscription_count() >= 1, 30.0)
        msgs = [sample('geometry_msgs/msg/PointStamped', seed=k) for k in range(5)]
        for msg in msgs:
            pub.publish(msg)
        assert pub.wait_for_all_acked(rclpy.duration.Duration(seconds=10))
        time.sleep(0.5)   # let the recorder's executor run the callbacks
        proc.send_signal(signal.SIGINT)
        stdout, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 0, err
    assert 'Traceback' not in err
    assert '/sig/p' in stdout and 'recorded 5 messages' in stdout
    store = fixture_typestore()
    with Reader(out) as reader:
        got = [plain(store.deserialize_cdr(raw, c.msgtype)) for c, _, raw in reader.messages()]
    assert got == [plain(m) for m in msgs]


def test_recorder_on_an_events_executor(tmp_path):
    """log_time 'header' on rclpy's EventsExecutor (which fails on a callback that takes
    message info): every message recorded, at its header stamp."""
    from geometry_msgs.msg import PointStamped
    from rclpy.context import Context
    from rclpy.experimental import EventsExecutor
    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node('rec_events', context=context)
    executor = EventsExecutor(context=context)
    executor.add_node(node)
    out = tmp_path / 'rec'
    recorder = Recorder(out, ['/rec/position'], node=node, discovery_period=0.1,
                        log_time='header')
    try:
        pub = node.create_publisher(PointStamped, '/rec/position', RELIABLE)
        recorder.start()
        assert spin_until(executor, lambda: pub.get_subscription_count() >= 1, 20.0)
        for k in range(20):
            msg = PointStamped()
            msg.header.stamp.sec, msg.header.stamp.nanosec = 100 + k, 5
            pub.publish(msg)
        assert spin_until(executor, lambda: recorder.counts.get('/rec/position') == 20,
                          20.0), recorder.counts
    finally:
        recorder.stop()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    with Reader(out) as reader:
        stamps = [t for _, t, _ in reader.messages()]
    assert stamps == [(100 + k) * 10**9 + 5 for k in range(20)]
