"""The stream core: alone (samples/s), offline on a bag and through ROS on the same bag.

The claim is the ratios, measured in the same run: the offline replay against the ROS
replay of the same bag (the same outputs, see tests/cell/test_time_true_replay.py), the
core against real time at 12 kHz (target: >= 100x), per core (CPU time), with batches
taken together as offline and one at a time as live, and the nodes' callbacks against the
cores they wrap (what reading, publishing and diagnostics add per batch).
"""

import os
import pathlib
import time

os.environ.setdefault('OPENBLAS_NUM_THREADS', '1')
os.environ.setdefault('OMP_NUM_THREADS', '1')

import numpy as np  # noqa: E402

from fixture_nodes.cell.replay import replay, replay_offline  # noqa: E402
from fixture_nodes.model.config import load_config  # noqa: E402
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition  # noqa: E402
from fixture_nodes.model.stream import DynamicsStream, Samples, StabilityStream  # noqa: E402
from fixture_nodes.model.stream.stability import criteria_builder, FixtureStateData  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]
CH3 = ROOT / 'fixture_nodes' / 'config' / 'deng2006_ch3.yaml'
RATE = 12_000.0


def core(seconds: float = 10.0, batch: int = 120, at_once: int = 32
         ) -> tuple[float, float, float]:
    """Samples/s of the dynamics and stability cores on a 12 kHz stream (no I/O), per core
    (CPU time), with the CPU time [us] per batch of each core. ``at_once`` batches are
    processed together (offline: 32; live: 1, every batch as it arrives)."""
    config = load_config(CH3)
    cond = MillingCondition.from_operation(config.operation)
    n = int(seconds * RATE)
    force, _ = milling_forces(cond, np.arange(n) / RATE)
    dyn = DynamicsStream(config, damping_ratio=0.04)
    stab = StabilityStream(len(config.elements), criteria_builder(config, 'thesis'))
    t_dyn = t_stab = 0.0
    for k in range(0, n, batch):
        dyn.add_wrench(Samples(10 ** 12 + int(k * 1e9 / RATE), 1 / RATE, force[k:k + batch]))
        if dyn.pending < at_once and k + batch < n:
            continue
        t0 = time.process_time()
        motion = []
        for out in dyn.poll():
            if hasattr(out, 'motion'):
                motion.append(out)
            else:
                stab.add_state(out.stamp, FixtureStateData.of_model(out.model))
        t1 = time.process_time()
        if motion:
            stab.add_motion(Samples(motion[0].stamp, motion[0].period,
                                    np.vstack([m.motion for m in motion])),
                            motion[-1].state_stamp)
        stab.poll()
        t_dyn += t1 - t0
        t_stab += time.process_time() - t1
    batches = -(-n // batch)
    return n / (t_dyn + t_stab), t_dyn / batches * 1e6, t_stab / batches * 1e6


def node_callbacks(seconds: float = 10.0) -> dict[str, float]:
    """Median thread CPU [us] per batch of the dynamics, stability and accelerometer
    monitor nodes' stream callbacks, called directly in the order a live cell runs them
    (no executor, no DDS readers: the messages a node publishes are handed to the next one
    as a subscription would get them; that copy is not counted)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.serialization import deserialize_message, serialize_message

    from fixture_msgs.msg import AccelBatch, WrenchBatch
    from fixture_nodes.cell.suite import Cell
    from fixture_nodes.ros import seconds_to_stamp
    config = load_config(CH3)
    cond = MillingCondition.from_operation(config.operation)
    n = int(seconds * RATE) // 120 * 120
    force, _ = milling_forces(cond, np.arange(n) / RATE, slices=8)
    force *= 0.2

    def received(msg):
        return deserialize_message(serialize_message(msg), type(msg))
    stream = []
    for k in range(0, n, 120):
        w, a = WrenchBatch(sample_period=1 / RATE), AccelBatch(sample_period=1 / RATE)
        w.header.frame_id, a.header.frame_id = 'dynamometer', 'accelerometer'
        w.header.stamp = a.header.stamp = seconds_to_stamp(100.0 + k / RATE)
        w.force_x, w.force_y, w.force_z = (force[k:k + 120, j].tolist() for j in range(3))
        a.accel_x = a.accel_y = a.accel_z = (0.01 * force[k:k + 120, 0]).tolist()
        stream.append((received(w), received(a)))
    context = Context()
    rclpy.init(context=context)
    cell = Cell(str(CH3), ('dynamics', 'stability', 'accel_monitor'), context=context)
    try:
        dyn, stab, acc = (cell.node(f'{name}_node') for name in
                          ('dynamics', 'stability', 'accel_monitor'))
        for node in (stab, acc):                # called here, not by DDS
            for sub in list(node.subscriptions):
                node.destroy_subscription(sub)
        queues: dict = {'motion': [], 'accel': [], 'state': []}
        copying = [0]

        def tap(pub, key):
            publish = pub.publish

            def take(msg):
                publish(msg)
                t = time.thread_time_ns()
                queues[key].append(deserialize_message(msg, pub.msg_type)
                                   if isinstance(msg, bytes) else received(msg))
                copying[0] += time.thread_time_ns() - t
            pub.publish = take
        tap(dyn.motion_pub, 'motion'), tap(dyn.accel_pub, 'accel'), tap(dyn.state_pub, 'state')
        calls = {'dynamics wrench_batch': dyn.guarded(dyn.on_batch, 'w'),
                 'stability motion_batch': stab.guarded(stab.on_motion, 'm'),
                 'accel monitor accel_batch': acc.guarded(lambda m: acc.on_batch(
                     m, acc.comparator.add_measured, 'measured'), 'a'),
                 'accel monitor predicted_batch': acc.guarded(lambda m: acc.on_batch(
                     m, acc.comparator.add_predicted, 'predicted'), 'p')}
        cost: dict[str, list[int]] = {key: [] for key in calls}

        def call(key, msg):
            t = time.thread_time_ns() - copying[0]
            calls[key](msg)
            cost[key].append(time.thread_time_ns() - copying[0] - t)
        for w, a in stream:
            call('accel monitor accel_batch', a)
            call('dynamics wrench_batch', w)
            for msg in queues['state']:
                stab.on_state(msg)
            for msg in queues['motion']:
                call('stability motion_batch', msg)
            for msg in queues['accel']:
                call('accel monitor predicted_batch', msg)
            for q in queues.values():
                q.clear()
        assert len(cost['stability motion_batch']) == len(stream), 'a batch went missing'
        return {key: float(np.median(v)) * 1e-3 for key, v in cost.items()}
    finally:
        for node in cell.nodes:
            node.destroy_node()
        rclpy.try_shutdown(context=context)


def main() -> None:
    for at_once, name in ((32, 'taken 32 at a time (offline)'), (1, 'one at a time (live)')):
        rate, t_dyn, t_stab = max(core(at_once=at_once) for _ in range(3))
        print(f'stream cores alone (dynamics + stability), 12 kHz in batches of 120 {name}: '
              f'{rate:.3g} samples/s per core = {rate / RATE:.0f} x real time (target >= '
              f'100 x); CPU per batch of 120: dynamics {t_dyn:.0f} us, stability '
              f'{t_stab:.0f} us')
    per = node_callbacks()
    print('node callbacks alone, median CPU per batch: ' + ', '.join(
        f'{key} {us:.0f} us' for key, us in per.items())
        + f'; dynamics callback / its core (live) {per["dynamics wrench_batch"] / t_dyn:.1f} x,'
        f' stability {per["stability motion_batch"] / t_stab:.1f} x')
    for name in ('stable', 'ch3-first-pass'):
        bag = ROOT / 'bags' / name
        replay_offline(bag)                       # caches warm (schedule, FE)
        t0 = time.perf_counter()
        off = replay_offline(bag)
        t_off = time.perf_counter() - t0
        ros = replay(bag)
        print(f'{name} ({off.bag_duration:.1f} s of data): offline {t_off:.2f} s wall '
              f'({off.bag_duration / t_off:.1f} x real time, incl. reading the bag), ROS '
              f'replay {ros.wall_time:.2f} s ({ros.bag_duration / ros.wall_time:.1f} x); '
              f'offline / ROS speed {ros.wall_time / t_off:.1f} x')


if __name__ == '__main__':
    main()
