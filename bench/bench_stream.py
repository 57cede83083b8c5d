"""The stream core: alone (samples/s), offline on a bag and through ROS on the same bag.

The claim is the ratios, measured in the same run: the offline replay against the ROS
replay of the same bag (the same outputs, see tests/cell/test_time_true_replay.py), and the
core against real time at 12 kHz (target: >= 100x), per core (CPU time), with batches
taken together as offline and one at a time as live.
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


def main() -> None:
    for at_once, name in ((32, 'taken 32 at a time (offline)'), (1, 'one at a time (live)')):
        rate, t_dyn, t_stab = max(core(at_once=at_once) for _ in range(3))
        print(f'stream cores alone (dynamics + stability), 12 kHz in batches of 120 {name}: '
              f'{rate:.3g} samples/s per core = {rate / RATE:.0f} x real time (target >= '
              f'100 x); CPU per batch of 120: dynamics {t_dyn:.0f} us, stability '
              f'{t_stab:.0f} us')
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
