"""Benchmark: end-to-end replay and live latency of the node suite.

Run: ``make bench``. Prints only.

1. Throughput: a 12 kHz wrench + accelerometer stream in 10 ms batches (120 samples),
   20 s of it written to an MCAP bag, replayed as fast as lossless allows (one process,
   fixture_nodes.cell.replay) through the player, dynamics and stability nodes and the
   recorder (the target's chain), then through the whole monitoring suite (+ geometry,
   accelerometer monitor and view), as a multiple of real time: coalesced with the
   EventsExecutor (the replay's default, measured), uncoalesced with the
   SingleThreadedExecutor (the replay before #17, baseline) and the two mixed.
2. Live (rate 1.0) through the whole monitoring suite: CPU time from /proc over the
   playback, with rclpy's EventsExecutor (measured) and the SingleThreadedExecutor
   (baseline, the cell's default executor); first as deployed (the suite in its own
   process, ``fixture-cell run``; the recorder and the player, the stand-in for the sensor
   drivers, in others: the target's number is the suite's process), then all in one process
   with the player and recorder (fixture_nodes.cell.replay), and a third, profiled
   run: callbacks per second and CPU per callback of every subscription and timer, CPU per
   thread (/proc/self/task), and the floor: CPU per message of rclpy alone (empty
   callbacks, the same message rate, both executors).
3. Latency: batches published at real-time rate (100 Hz) into dynamics_node ->
   stability_node; time from publishing a batch to receiving its ContactMargins (p50, p99).
   The batches are made before the clock starts (making them while publishing held the
   GIL for the first second and queued ~100 batches: the old "one-time stall").
"""

import collections
import dataclasses
import functools
import os
import pathlib
import tempfile
import threading
import time

import numpy as np
import rclpy
from rclpy.context import Context
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_msgs.msg import AccelBatch, ContactMargins, WrenchBatch  # noqa: I001
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.player import DEFAULT_COALESCE
from fixture_nodes.cell.replay import replay
from fixture_nodes.cell.suite import Cell, MONITORING
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.ros import LeanNode, LOSSLESS, seconds_to_stamp, stamp_to_seconds

ROOT = pathlib.Path(__file__).resolve().parents[1]
CH3 = ROOT / 'fixture_nodes' / 'config' / 'deng2006_ch3.yaml'
RATE = 12_000.0
BATCH = 120
FAST_SECONDS = 20.0     # [s] of data in the fast replays (5 s in the live runs)
# Live runs of the deployed layout per executor (the median is reported): the same code
# measured 17.6-23.0 % in six runs within minutes, so three left the median at the mercy of one.
LIVE_RUNS = 5
WRENCH_TOPIC = '/cell/dynamometer/wrench_batch'
ACCEL_TOPIC = '/cell/accelerometer/accel_batch'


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


def stat_cpu(stat: str, children: bool = False) -> float:
    """CPU time [s] from the text of a /proc stat file: utime + stime (+ cutime + cstime
    of the waited-for children)."""
    fields = stat.rsplit(')', 1)[1].split()
    return sum(int(v) for v in fields[11:15 if children else 13]) / os.sysconf('SC_CLK_TCK')


def cpu_seconds() -> float:
    """CPU time [s] of this process and its waited-for children (/proc/self/stat)."""
    return stat_cpu(pathlib.Path('/proc/self/stat').read_text(), children=True)


def to_cdr(store, msg, msgtype: str) -> bytes:
    """CDR of an rclpy batch message through rosbags (rclpy's serialize_message pads
    WrenchBatch with bytes that rosbags' reader refuses)."""
    cls = store.types[msgtype]
    header = store.types['std_msgs/msg/Header'](
        stamp=store.types['builtin_interfaces/msg/Time'](sec=msg.header.stamp.sec,
                                                         nanosec=msg.header.stamp.nanosec),
        frame_id=msg.header.frame_id)
    fields = {k: np.asarray(getattr(msg, k), dtype=np.float64)
              for k in msg.get_fields_and_field_types() if k not in ('header',
                                                                     'sample_period')}
    return store.serialize_cdr(cls(header=header, sample_period=msg.sample_period, **fields),
                               msgtype).tobytes()


def write_bag(config, seconds: float, bag: pathlib.Path) -> None:
    store = fixture_typestore()
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as w:
        cw = w.add_connection('/cell/dynamometer/wrench_batch',
                              'fixture_msgs/msg/WrenchBatch', typestore=store)
        ca = w.add_connection('/cell/accelerometer/accel_batch',
                              'fixture_msgs/msg/AccelBatch', typestore=store)
        for m, a in batches(config, seconds):
            t = int(stamp_to_seconds(m.header.stamp) * 1e9)
            w.write(cw, t, to_cdr(store, m, 'fixture_msgs/msg/WrenchBatch'))
            w.write(ca, t + 1, to_cdr(store, a, 'fixture_msgs/msg/AccelBatch'))


@dataclasses.dataclass
class Run:
    """One measured replay: multiple of real time, CPU [s] per second of data."""

    speed: float
    cpu: float
    label: str


class PlayStart:
    """A progress stream for the player that notes the CPU time [s] at its first line (the
    start of playback: the start-up of the nodes is not counted) and, with ``until_end``,
    the CPU and wall time [s] at each line (the last is the end of playback: the replay's
    work after it, reading the recorded outputs back and summarising them, is not live)."""

    def __init__(self, until_end: bool = False, threads: bool = False):
        self.cpu: float | None = None
        self.until_end, self.per_thread = until_end, threads
        self.start = self.end = self.end_cpu = 0.0
        self.threads: tuple[dict, dict] = ({}, {})     # at the first and the last line

    def write(self, text: str) -> None:
        if self.cpu is None:
            self.cpu, self.start = cpu_seconds(), time.monotonic()
            self.threads = (thread_cpu() if self.per_thread else {}, {})
        elif self.until_end:
            self.end_cpu, self.end = cpu_seconds(), time.monotonic()
            if self.per_thread:
                self.threads = (self.threads[0], thread_cpu())

    def flush(self) -> None:
        pass


def throughput(bag: pathlib.Path, nodes, coalesce: float, executor: str,
               rate: float | None = None) -> Run:
    w0, mark = time.perf_counter(), PlayStart()
    result = replay(bag, CH3, nodes=nodes, coalesce=coalesce, executor=executor, rate=rate,
                    progress=mark)
    cpu = cpu_seconds() - mark.cpu
    assert result.samples_out == result.samples_in > 0, 'a replay that lost samples'
    label = (f'{"coalesced " + format(coalesce, "g") + " s" if coalesce else "uncoalesced"}, '
             f'{executor} executor')
    print(f'  {label}: {result.wall_time:.2f} s wall for {result.bag_duration:g} s of data '
          f'= {result.bag_duration / result.wall_time:.1f} x real time; process CPU from the '
          f'first message on {cpu:.2f} s ({cpu / result.bag_duration:.2f} s per s of data; '
          f'{time.perf_counter() - w0:.1f} s wall with start-up)')
    return Run(result.bag_duration / result.wall_time, cpu / result.bag_duration, label)


def row(what: str, target: str, new: float, base: float, unit: str = 'x real time',
        higher: bool = True) -> None:
    ratio = new / base if higher else base / new
    print(f'TARGET {what}: {target} | measured {new:.2f} {unit} | baseline {base:.2f} {unit} '
          f'(same run) | ratio {ratio:.2f} x')


def best(runs) -> Run:
    return max(runs, key=lambda r: r.speed)


def median_run(runs: list[dict[str, float]]) -> dict[str, float]:
    """The run of :func:`live_processes` whose suite share is the median of ``runs``."""
    return sorted(runs, key=lambda r: r['suite'])[len(runs) // 2]


def live_cpu(bag: pathlib.Path, executor: str) -> float:
    """Share of one core [%] the whole monitoring suite + player + recorder use replaying
    ``bag`` at real time: CPU time of the process from /proc over the wall time, both from
    the first message played to the last (see :class:`PlayStart`)."""
    mark = PlayStart(until_end=True)
    replay(bag, CH3, nodes=MONITORING, rate=1.0, executor=executor, progress=mark)
    cpu, wall = mark.end_cpu - mark.cpu, mark.end - mark.start
    print(f'  live (rate 1.0) through the whole monitoring suite, {executor} executor: '
          f'{cpu:.2f} s CPU over {wall:.2f} s of playback = {100 * cpu / wall:.0f} % of one '
          f"core ({cpu_seconds() - mark.cpu:.2f} s with the replay's work after it)")
    return 100 * cpu / wall


def pid_cpu(pid: int) -> float:
    """CPU time [s] of process ``pid`` (/proc/<pid>/stat)."""
    return stat_cpu(pathlib.Path(f'/proc/{pid}/stat').read_text())


class PidMarks(PlayStart):
    """:class:`PlayStart` that also notes the CPU time [s] of other processes at the first
    and at each later line of the player's progress."""

    def __init__(self, pids: dict[str, int]):
        super().__init__(until_end=True)
        self.pids, self.first, self.last = pids, {}, {}

    def write(self, text: str) -> None:
        first = self.cpu is None
        super().write(text)
        marks = {name: pid_cpu(pid) for name, pid in self.pids.items()}
        if first:
            self.first = marks
        else:
            self.last = marks


def suite_process(domain: int, tmp: pathlib.Path, executor: str):
    """The monitoring suite as deployed, live: ``fixture-cell run`` of the ch3 config with
    the default parameters in its own process on ``domain`` (this host only), its output
    to ``tmp``/suite.log. Returns (environment, open log file, process)."""
    import subprocess
    import sys
    env = dict(os.environ, ROS_DOMAIN_ID=str(domain),
               ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    log = open(tmp / 'suite.log', 'w+')     # noqa: SIM115 - the caller closes it
    suite = subprocess.Popen([sys.executable, '-m', 'fixture_nodes.cli', 'run', str(CH3),
                              '--nodes', ','.join(MONITORING), '--executor', executor],
                             env=env, stdout=log, stderr=log, preexec_fn=default_sigint)
    return env, log, suite


def default_sigint() -> None:
    """In a child before it runs: SIGINT at its default, as a terminal starts a program.
    A bench started as a background job of a non-interactive shell has SIGINT ignored, and
    its children inherit that: ``fixture-cell run`` then ignored the SIGINT that ends it
    (still spinning 10 s later; SigIgn in /proc) and each live run waited 20 s before it was
    killed."""
    import signal
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _play_live(bag: pathlib.Path, context, marks, ready, suite, log, what: str,
               settle: float = 0.0):
    """Wait (60 s at most) until ``ready()`` says the processes are on the graph, ``settle``
    [s] more, then play ``bag``'s streams at real time from this process; returns the
    player's stats."""
    from fixture_nodes.bag.player import BagPlayer
    deadline = time.monotonic() + 60.0
    while not ready():
        if time.monotonic() > deadline or suite.poll() is not None:
            log.seek(0)
            raise RuntimeError(f'{what} did not start: {log.read()[-800:]}')
        time.sleep(0.05)
    time.sleep(settle)
    player = BagPlayer(bag, topics=[WRENCH_TOPIC, ACCEL_TOPIC], rate=1.0, clock=False,
                       progress=marks, context=context)
    try:
        return player.play()
    finally:
        player.close()


def _stop(processes: dict) -> None:
    """SIGINT to each of ``processes`` ({name: Popen}), and a line for one that had to be
    killed 20 s later."""
    import signal
    import subprocess
    for proc in processes.values():
        proc.send_signal(signal.SIGINT)
    for name, proc in processes.items():
        try:
            proc.wait(timeout=20)
        except subprocess.TimeoutExpired:
            print(f'  the {name} process did not stop within 20 s of SIGINT: killed')
            proc.kill()


def live_processes(bag: pathlib.Path, executor: str, seconds: float) -> dict[str, float]:
    """The deployed layout, live (rate 1.0): the monitoring suite in its own process
    (``fixture-cell run``, one executor, the default parameters, live: no exact mode), a
    recorder of every output in another (``fixture-cell record``, as ``ros2 bag record``
    would be) and the player in this one (the stand-in for the dynamometer and
    accelerometer drivers), on a private graph. Returns the share of one core [%] of each
    process over the playback (from /proc, first message to last). A run whose recorder
    got fewer margins windows than the bag has batches is an error, not a measurement."""
    import subprocess
    import sys

    from rosbags.rosbag2 import Reader

    from fixture_nodes.cell.replay import OUTPUTS
    from fixture_nodes.ros.graph import private_domain
    cli = [sys.executable, '-m', 'fixture_nodes.cli']
    with private_domain() as domain, tempfile.TemporaryDirectory() as tmp:
        env, log, suite = suite_process(domain, pathlib.Path(tmp), executor)
        out = pathlib.Path(tmp) / 'out'
        recorder = subprocess.Popen([*cli, 'record', '--topics', *OUTPUTS, '-o', str(out),
                                     '--quiet'], env=env, stdout=log, stderr=log,
                                    preexec_fn=default_sigint)
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        node = LeanNode('live_probe', context=context, start_parameter_services=False)
        marks = PidMarks({'suite': suite.pid, 'recorder': recorder.pid})
        try:
            # The suite is up when it takes the streams; the recorder when it takes the
            # outputs that only it subscribes.
            stats = _play_live(bag, context, marks, lambda: (
                node.count_subscribers(WRENCH_TOPIC) >= 1
                and node.count_subscribers(ACCEL_TOPIC) >= 1
                and node.count_subscribers('/cell/markers') >= 1
                and node.count_subscribers('/cell/accelerometer/comparison') >= 1),
                suite, log, 'the suite and the recorder')
            time.sleep(0.5)                 # the last windows reach the recorder
        finally:
            node.destroy_node()
            rclpy.try_shutdown(context=context)
            _stop({'recorder': recorder, 'suite': suite})
            log.close()
        with Reader(out) as reader:
            windows = sum(c.msgcount for c in reader.connections
                          if c.topic == '/cell/contacts/margins')
    batches = int(seconds * RATE) // BATCH
    if windows < batches:
        raise RuntimeError(f'live run: {windows} margins windows recorded for {batches} '
                           'batches')
    # Per second of data played at real time: the marks span the playback and the player's
    # wait for the last acknowledgements after it (up to seconds when a reader does not
    # acknowledge), in which the suite finishes the last batches and then idles.
    wall = stats.bag_time
    share = {name: 100 * (marks.last[name] - marks.first[name]) / wall
             for name in marks.pids}
    share['player'] = 100 * (marks.end_cpu - marks.cpu) / wall
    print(f'  live (rate 1.0), the deployed layout, {executor} executor: per second of data '
          f'({wall:.2f} s played, {marks.end - marks.start:.2f} s to the last '
          f'acknowledgement) the suite process {share["suite"]:.0f} % of one core, the '
          f'recorder {share["recorder"]:.0f} %, the player {share["player"]:.0f} % ({windows} '
          'margins windows recorded)')
    return share


def live_suite_alone(bag: pathlib.Path, executor: str, seconds: float) -> float:
    """:func:`live_processes` without the recorder: the suite process's share of one core
    [%] when only a probe in the player's process takes its margins windows (what the
    recorder's subscriptions of every output cost the suite is the difference). A run that
    got fewer windows than the bag has batches is an error, not a measurement."""
    from rclpy.executors import SingleThreadedExecutor

    from fixture_nodes.ros.graph import private_domain
    with private_domain() as domain, tempfile.TemporaryDirectory() as tmp:
        _, log, suite = suite_process(domain, pathlib.Path(tmp), executor)
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        node = LeanNode('live_probe', context=context, start_parameter_services=False)
        windows = []
        node.create_subscription(ContactMargins, '/cell/contacts/margins',
                                 lambda m: windows.append(1), LOSSLESS, view=True)
        spinner = SingleThreadedExecutor(context=context)
        spinner.add_node(node)
        thread = threading.Thread(target=spinner.spin, daemon=True)
        thread.start()
        marks = PidMarks({'suite': suite.pid})
        try:
            stats = _play_live(bag, context, marks, lambda: (
                node.count_subscribers(WRENCH_TOPIC) >= 1
                and node.count_subscribers(ACCEL_TOPIC) >= 1
                and node.count_publishers('/cell/contacts/margins') >= 1),
                suite, log, 'the suite', settle=1.0)    # the probe matched to it
            time.sleep(0.5)
        finally:
            spinner.shutdown()
            thread.join(timeout=5)
            node.destroy_node()
            rclpy.try_shutdown(context=context)
            _stop({'suite': suite})
            log.close()
    batches = int(seconds * RATE) // BATCH
    if len(windows) < batches:
        raise RuntimeError(f'live run: {len(windows)} margins windows for {batches} batches')
    share = 100 * (marks.last['suite'] - marks.first['suite']) / stats.bag_time
    print(f'  live (rate 1.0), the suite alone (no recorder; a probe takes the margins), '
          f'{executor} executor: the suite process {share:.0f} % of one core')
    return share


def thread_cpu() -> dict[int, tuple[str, float]]:
    """{thread id: (name, CPU time [s])} of this process (/proc/self/task/*/stat)."""
    out = {}
    for task in pathlib.Path('/proc/self/task').iterdir():
        try:
            stat = (task / 'stat').read_text()
        except OSError:
            continue
        out[int(task.name)] = (stat[stat.index('(') + 1:stat.rindex(')')], stat_cpu(stat))
    return out


def live_profile(bag: pathlib.Path, executor: str = 'events') -> int:
    """A live replay with every subscription and timer callback of the suite counted and
    timed (thread CPU time inside it), and the CPU of each thread; prints the table and
    returns the callbacks per second."""
    counts, cost = collections.Counter(), collections.Counter()
    plain = LeanNode.guarded

    def guarded(node, callback, what, read=None):
        inner, key = plain(node, callback, what, read), f'{node.get_name()}: {what}'

        @functools.wraps(callback)
        def call(*args):
            counts[key] += 1
            t = time.thread_time()
            try:
                return inner(*args)
            finally:
                cost[key] += time.thread_time() - t
        return call

    LeanNode.guarded = guarded
    try:
        mark = PlayStart(until_end=True, threads=True)
        replay(bag, CH3, nodes=MONITORING, rate=1.0, executor=executor, progress=mark)
    finally:
        LeanNode.guarded = plain
    wall = mark.end - mark.start
    before, after = mark.threads
    print(f'  profiled live run ({executor} executor, {wall:.2f} s): callbacks per second, '
          f'CPU per callback, share of one core:')
    for key, n in counts.most_common():
        if n / wall >= 0.5:
            print(f'    {n / wall:7.1f} /s  {1e3 * cost[key] / n:6.3f} ms  '
                  f'{100 * cost[key] / wall:5.1f} %  {key}')
    total = sum(counts.values())
    print(f'    {total / wall:7.0f} /s in all, {100 * sum(cost.values()) / wall:.1f} % of one '
          f'core inside the callbacks')
    rows = sorted(((c - before.get(tid, (name, 0.0))[1], tid, name)
                   for tid, (name, c) in after.items()), reverse=True)
    print(f'  CPU per thread over the playback ({mark.end_cpu - mark.cpu:.2f} s in all): '
          + ', '.join(f'{name} {tid} {c:.2f} s' for c, tid, name in rows[:5] if c >= 0.01)
          + f' (this thread, the player: {threading.get_native_id()})')
    return int(total / wall)


def floor(rate: float, executor: str, seconds: float = 3.0, raw: bool = False) -> float:
    """CPU [ms] per message of rclpy alone: ``rate`` [1/s] WrenchBatch messages of 120
    samples published from this thread to 12 subscriptions with empty callbacks, on one
    executor in another thread (what is left above this in the suite is the nodes' work);
    ``raw``: the subscriptions take the bytes, as the stream nodes' inputs do
    (``view=True``), instead of rclpy's message objects."""
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.experimental import EventsExecutor
    subs = 12
    context = Context()
    rclpy.init(context=context)
    node = rclpy.create_node('floor', context=context)
    got = [0]

    def take(msg):
        got[0] += 1
    for _ in range(subs):
        node.create_subscription(WrenchBatch, '/floor', take, LOSSLESS, raw=raw)
    pub = node.create_publisher(WrenchBatch, '/floor', LOSSLESS)
    ex = (SingleThreadedExecutor if executor == 'single' else EventsExecutor)(context=context)
    ex.add_node(node)
    stop = threading.Event()

    def spin():
        while not stop.is_set():
            ex.spin_once(timeout_sec=0.05)
    thread = threading.Thread(target=spin, daemon=True)
    thread.start()
    try:
        while pub.get_subscription_count() < subs:
            time.sleep(0.01)
        msg = WrenchBatch(sample_period=1 / RATE)
        msg.force_x = msg.force_y = msg.force_z = [0.1] * BATCH
        n = int(seconds * rate / subs)
        start, c0 = time.perf_counter(), cpu_seconds()
        for k in range(n):
            pause = start + k * subs / rate - time.perf_counter()
            if pause > 0:
                time.sleep(pause)
            pub.publish(msg)
        while got[0] < n * subs and time.perf_counter() < start + seconds + 5:
            time.sleep(0.01)
        cpu = cpu_seconds() - c0
    finally:
        stop.set()
        thread.join()
        ex.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    per = 1e3 * cpu / max(got[0], 1)
    print(f'  rclpy floor, {executor} executor, {"bytes" if raw else "messages"} taken: '
          f'{got[0]} callbacks at {rate:.0f} /s (empty, '
          f'{subs} subscriptions of one publisher): {per:.3f} ms CPU per callback, '
          f'{100 * cpu / (time.perf_counter() - start):.1f} % of one core')
    return per


def latency(config, seconds: float, executor: str = 'single') -> tuple[float, float]:
    context = Context()
    rclpy.init(context=context)
    cell = Cell(str(CH3), ('dynamics', 'stability'), context=context, executor=executor)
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
                cell.node('stability_node').core is None:
            time.sleep(0.01)
        period = BATCH / RATE
        stream = [m for m, _ in batches(config, seconds)]   # before the clock starts
        start, c0 = time.perf_counter(), cpu_seconds()
        for k, m in enumerate(stream):
            while time.perf_counter() < start + k * period:
                time.sleep(0.0005)
            sent[(m.header.stamp.sec, m.header.stamp.nanosec)] = time.perf_counter()
            pub.publish(m)
        time.sleep(0.5)
        cpu = 100 * (cpu_seconds() - c0) / (time.perf_counter() - start)
    finally:
        cell.stop()
        probe.destroy_node()
        rclpy.try_shutdown(context=context)
    lat = np.array(lat) * 1e3
    steady = lat[200:]                  # after 2 s of the stream
    if os.environ.get('LATENCY_DEBUG'):
        slow = np.flatnonzero(lat > 20)
        print('  slow batches (index: ms):', [(int(i), round(float(lat[i]))) for i in slow][:40])
    print(f'  {executor} executor: latency batch -> margins at real time ({1 / period:g} Hz, '
          f'{len(lat)} batches): '
          f'p50 {np.percentile(lat, 50):.2f} ms, p99 {np.percentile(lat, 99):.2f} ms, max '
          f'{lat.max():.2f} ms; after the first 2 s: p50 {np.percentile(steady, 50):.2f} ms, '
          f'p99 {np.percentile(steady, 99):.2f} ms, max {steady.max():.2f} ms; process CPU '
          f'{cpu:.0f} % of one core (dynamics + stability + the publishing probe)')
    return float(np.percentile(lat, 99)), cpu


def main() -> None:
    print(f'load average {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} on '
          f'{os.cpu_count()} cores')
    config = load_config(CH3)
    chain = ('dynamics', 'stability')
    with tempfile.TemporaryDirectory() as tmp:
        bag = pathlib.Path(tmp) / 'stream'
        write_bag(config, 5.0, bag)
        long_bag = pathlib.Path(tmp) / 'long'
        write_bag(config, FAST_SECONDS, long_bag)
        print(f'end-to-end replay of {RATE / 1e3:g} kHz in {BATCH}-sample batches '
              f'({FAST_SECONDS:g} s of data), as fast as lossless, one process, player + '
              f'{" + ".join(chain)} + recorder (the target\'s chain):')
        base = [throughput(long_bag, chain, 0.0, 'single') for _ in range(2)]
        single = throughput(long_bag, chain, DEFAULT_COALESCE, 'single')
        only_e = throughput(long_bag, chain, 0.0, 'events')
        new = [throughput(long_bag, chain, DEFAULT_COALESCE, 'events') for _ in range(2)]
        print('the same through the whole monitoring suite (+ geometry, accelerometer '
              'monitor, view):')
        sbase = [throughput(long_bag, MONITORING, 0.0, 'single') for _ in range(2)]
        ssingle = throughput(long_bag, MONITORING, DEFAULT_COALESCE, 'single')
        snew = [throughput(long_bag, MONITORING, DEFAULT_COALESCE, 'events')
                for _ in range(2)]
        print('live, at real time:')
        # The suite process's share swings by a third between runs on a shared machine:
        # LIVE_RUNS runs of each, alternated, and the median run of each is the number.
        deployed = {'single': [], 'events': []}
        for _ in range(LIVE_RUNS):
            for kind in deployed:
                deployed[kind].append(live_processes(bag, kind, 5.0))
        deployed_base, deployed_new = (median_run(deployed[k]) for k in ('single', 'events'))
        alone = sorted(live_suite_alone(bag, 'events', 5.0) for _ in range(LIVE_RUNS))
        cpu_base = live_cpu(bag, 'single')
        cpu_new = live_cpu(bag, 'events')
        rate = live_profile(bag, 'events')
    floor_new, floor_base = floor(rate, 'events'), floor(rate, 'single')
    floor_raw = floor(rate, 'events', raw=True)
    p99_base, _ = latency(config, 8.0, 'single')
    p99_new, _ = latency(config, 8.0, 'events')
    print()
    print('measured = coalesced 0.1 s, events executor (the replay default); baseline = '
          'uncoalesced, single executor (the replay before #17)')
    row('reduced chain, fast replay', '>= 20 x', best(new).speed, best(base).speed)
    print(f'  (coalesced, single executor {single.speed:.2f} x; uncoalesced, events '
          f'executor {only_e.speed:.2f} x; CPU per s of data {best(new).cpu:.2f} s against '
          f'{best(base).cpu:.2f} s)')
    row('whole monitoring suite, fast replay', '>= 10 x on 2 cores', best(snew).speed,
        best(sbase).speed)
    print(f'  (coalesced, single executor {ssingle.speed:.2f} x; CPU per s of data '
          f'{best(snew).cpu:.2f} s against {best(sbase).cpu:.2f} s)')
    print('live: measured = events executor, baseline = single executor (no coalescing at '
          'a real-time rate)')
    row('live latency batch -> margins p99', '<= 5 ms', p99_new, p99_base, 'ms', higher=False)
    row('live whole monitoring suite CPU (its own process)', '<= 20 % of one core',
        deployed_new['suite'], deployed_base['suite'], '%', higher=False)
    print(f'  (the suite alone, no recorder process: {alone[len(alone) // 2]:.1f} %, the '
          f'median of ' + ' / '.join(f'{a:.1f}' for a in alone) + ' %)')
    print(f'  (the median of {LIVE_RUNS} runs each, alternated: events '
          + ' / '.join(f"{r['suite']:.1f}" for r in deployed['events']) + ' %, single '
          + ' / '.join(f"{r['suite']:.1f}" for r in deployed['single']) + ' %)')
    print(f'  (with the recorder and the player, each in its own process: '
          f'{sum(deployed_new.values()):.0f} % against {sum(deployed_base.values()):.0f} %; '
          f'all in one process with the player and recorder: {cpu_new:.0f} % against '
          f'{cpu_base:.0f} %)')
    print(f"  (rclpy alone at the suite's {rate} callbacks/s: {rate * floor_new / 10:.0f} % "
          f'with the EventsExecutor, {rate * floor_base / 10:.0f} % with the '
          f"SingleThreadedExecutor, {rate * floor_raw / 10:.0f} % with the EventsExecutor "
          f"taking bytes, as the stream nodes' inputs are taken; the rest is the nodes' own "
          f'work)')
    print('(the ratio is the claim: absolute rates follow the load of the shared cores)')


if __name__ == '__main__':
    main()
