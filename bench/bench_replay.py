"""Benchmark: end-to-end replay and live latency of the node suite.

Run: ``make bench``. Prints only.

1. Throughput: a 12 kHz wrench + accelerometer stream in 10 ms batches (120 samples),
   written to an MCAP bag, replayed as fast as lossless allows (one process,
   fixture_nodes.cell.replay) through the player, dynamics and stability nodes and the
   recorder (the target's chain), then through the whole monitoring suite (+ geometry and
   accelerometer monitor), as a multiple of real time.
2. Latency: batches published at real-time rate (100 Hz) into dynamics_node ->
   stability_node; time from publishing a batch to receiving its ContactMargins (p50, p99).
   The batches are made before the clock starts (making them while publishing held the
   GIL for the first second and queued ~100 batches: the old "one-time stall").
"""

import os
import pathlib
import tempfile
import time

import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_msgs.msg import AccelBatch, ContactMargins, WrenchBatch  # noqa: I001
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.cell.replay import replay
from fixture_nodes.cell.suite import Cell, MONITORING
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.ros import LOSSLESS, seconds_to_stamp, stamp_to_seconds

ROOT = pathlib.Path(__file__).resolve().parents[1]
CH3 = ROOT / 'fixture_nodes' / 'config' / 'deng2006_ch3.yaml'
RATE = 12_000.0
BATCH = 120


def batches(config, seconds: float, t0: float = 100.0):
    cond = MillingCondition.from_operation(config.operation)
    n = int(seconds * RATE) // BATCH * BATCH
    force, _ = milling_forces(cond, np.arange(n) / RATE, slices=8)
    force *= 0.2
    out = []
    for k in range(0, n, BATCH):
        m = WrenchBatch(sample_period=1 / RATE)
        m.header.frame_id = 'dynamometer'
        m.header.stamp = seconds_to_stamp(t0 + k / RATE)
        m.force_x, m.force_y, m.force_z = (force[k:k + BATCH, j].tolist() for j in range(3))
        a = AccelBatch(sample_period=1 / RATE)
        a.header.frame_id = 'accelerometer'
        a.header.stamp = m.header.stamp
        a.accel_x = a.accel_y = a.accel_z = (0.01 * force[k:k + BATCH, 0]).tolist()
        out.append((m, a))
    return out


def throughput(config, seconds: float, nodes=MONITORING) -> None:
    with tempfile.TemporaryDirectory() as tmp:
        bag = pathlib.Path(tmp) / 'stream'
        store = fixture_typestore()
        with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
            cw = w.add_connection('/cell/dynamometer/wrench_batch',
                                  'fixture_msgs/msg/WrenchBatch', typestore=store)
            ca = w.add_connection('/cell/accelerometer/accel_batch',
                                  'fixture_msgs/msg/AccelBatch', typestore=store)
            for m, a in batches(config, seconds):
                t = int(stamp_to_seconds(m.header.stamp) * 1e9)
                w.write(cw, t, serialize_message(m))
                w.write(ca, t + 1, serialize_message(a))
        result = replay(bag, CH3, out_dir=pathlib.Path(tmp) / 'out', nodes=nodes)
    print(f'end-to-end replay through {", ".join(nodes)} and the recorder, {RATE / 1e3:g} kHz '
          f'in {BATCH}-sample batches, {seconds:g} s of data: {result.wall_time:.2f} s wall = '
          f'{result.bag_duration / result.wall_time:.1f} x real time (target >= 20 x); '
          f'{result.samples_in} samples in, {result.samples_out} out')


def latency(config, seconds: float) -> None:
    context = Context()
    rclpy.init(context=context)
    cell = Cell(str(CH3), ('dynamics', 'stability'), context=context)
    probe = rclpy.create_node('latency_probe', context=context)
    sent, lat = {}, []
    probe.create_subscription(
        ContactMargins, '/cell/contacts/margins',
        lambda m: lat.append(time.perf_counter() - sent.get(
            (m.window_start.sec, m.window_start.nanosec), np.nan)), LOSSLESS)
    pub = probe.create_publisher(WrenchBatch, '/cell/dynamometer/wrench_batch', LOSSLESS)
    cell.executor.add_node(probe)
    cell.start()
    try:
        while pub.get_subscription_count() < 1 or \
                cell.node('stability_node').criteria is None:
            time.sleep(0.01)
        period = BATCH / RATE
        stream = [m for m, _ in batches(config, seconds)]   # before the clock starts
        start = time.perf_counter()
        for k, m in enumerate(stream):
            while time.perf_counter() < start + k * period:
                time.sleep(0.0005)
            sent[(m.header.stamp.sec, m.header.stamp.nanosec)] = time.perf_counter()
            pub.publish(m)
        time.sleep(0.5)
    finally:
        cell.stop()
        probe.destroy_node()
        rclpy.try_shutdown(context=context)
    lat = np.array(lat) * 1e3
    steady = lat[200:]                  # after 2 s of the stream
    if os.environ.get('LATENCY_DEBUG'):
        slow = np.flatnonzero(lat > 20)
        print('  slow batches (index: ms):', [(int(i), round(float(lat[i]))) for i in slow][:40])
    print(f'latency batch -> margins at real time ({1 / period:g} Hz, {len(lat)} batches): '
          f'p50 {np.percentile(lat, 50):.2f} ms, p99 {np.percentile(lat, 99):.2f} ms, max '
          f'{lat.max():.2f} ms; after the first 2 s: p50 {np.percentile(steady, 50):.2f} ms, '
          f'p99 {np.percentile(steady, 99):.2f} ms, max {steady.max():.2f} ms '
          f'(target p99 <= 5 ms)')


def main() -> None:
    config = load_config(CH3)
    throughput(config, 5.0, ('dynamics', 'stability'))    # the target's chain
    throughput(config, 5.0)                               # + geometry, accelerometer monitor
    latency(config, 8.0)


if __name__ == '__main__':
    main()
