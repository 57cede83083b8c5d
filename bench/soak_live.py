"""Soak test: the whole monitoring suite live (rate 1.0) for a long time, as deployed.

Run: ``python bench/soak_live.py --minutes 60 [--executor events|single]``. Prints one line
per minute and a summary; asserts nothing (a lost window, a stall or a growing memory is
printed as such).

The suite runs in its own process (``fixture-cell run``, the default parameters, live) on
a private graph; this process stands in for the dynamometer and accelerometer drivers: it
publishes 12 kHz wrench and accelerometer batches of 10 ms at real time, with stamps that
go on for the whole run (a 10 s force pattern repeated), and a probe takes every margins
window and comparison. Each minute: windows and comparisons received against batches sent
(every window once, in stamp order; a comparison per 0.1 s of data, the accelerometer
monitor's default ``publish_period``), the suite's resident memory (/proc/<pid>/status
VmRSS) and its CPU over the minute (/proc/<pid>/stat).
"""

import argparse
import os
import pathlib
import signal
import subprocess
import sys
import tempfile
import threading
import time

import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor

from fixture_msgs.msg import AccelBatch, AccelComparison, ContactMargins, WrenchBatch  # noqa: I001
from fixture_nodes.model.config import load_config
from fixture_nodes.ros import LOSSLESS, seconds_to_stamp, stamp_to_seconds
from fixture_nodes.ros.graph import private_domain

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from bench_replay import (  # noqa: E402
    ACCEL_TOPIC,
    BATCH,
    batches,
    CH3,
    pid_cpu,
    RATE,
    suite_process,
    WRENCH_TOPIC,
)

PATTERN = 10.0      # [s] of force pattern, repeated with stamps that go on


def rss_mib(pid: int) -> float:
    """Resident memory [MiB] of process ``pid``."""
    for line in pathlib.Path(f'/proc/{pid}/status').read_text().splitlines():
        if line.startswith('VmRSS:'):
            return int(line.split()[1]) / 1024
    return float('nan')


class Probe:
    """Counts the margins windows (in stamp order, each once) and comparisons."""

    def __init__(self, node):
        self.lock = threading.Lock()
        self.windows = self.comparisons = self.out_of_order = self.repeated = 0
        self.last_end = -1.0
        node.create_subscription(ContactMargins, '/cell/contacts/margins', self.on_margins,
                                 LOSSLESS)
        node.create_subscription(AccelComparison, '/cell/accelerometer/comparison',
                                 self.on_comparison, LOSSLESS)

    def on_margins(self, msg: ContactMargins) -> None:
        end = stamp_to_seconds(msg.header.stamp)
        with self.lock:
            self.windows += 1
            if end == self.last_end:
                self.repeated += 1
            elif end < self.last_end:
                self.out_of_order += 1
            self.last_end = max(self.last_end, end)

    def on_comparison(self, msg: AccelComparison) -> None:
        with self.lock:
            self.comparisons += 1


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument('--minutes', type=float, default=60.0)
    parser.add_argument('--executor', default='events', choices=('events', 'single'))
    args = parser.parse_args()
    config = load_config(CH3)
    pattern = batches(config, PATTERN, t0=0.0)
    period = BATCH / RATE
    total = int(args.minutes * 60 / period)
    print(f'load average {os.getloadavg()[0]:.2f}; {args.minutes:g} min live, '
          f'{args.executor} executor, {total} batches per stream', flush=True)
    with private_domain() as domain, tempfile.TemporaryDirectory() as tmp:
        _, log, suite = suite_process(domain, pathlib.Path(tmp), args.executor)
        context = Context()
        rclpy.init(context=context, domain_id=domain)
        node = rclpy.create_node('soak_probe', context=context)
        probe = Probe(node)
        wrench = node.create_publisher(WrenchBatch, WRENCH_TOPIC, LOSSLESS)
        accel = node.create_publisher(AccelBatch, ACCEL_TOPIC, LOSSLESS)
        executor = SingleThreadedExecutor(context=context)
        executor.add_node(node)
        spinner = threading.Thread(target=executor.spin, daemon=True)
        spinner.start()
        try:
            deadline = time.monotonic() + 60.0
            while wrench.get_subscription_count() < 1 or accel.get_subscription_count() < 1:
                if time.monotonic() > deadline or suite.poll() is not None:
                    log.seek(0)
                    raise RuntimeError(f'the suite did not start: {log.read()[-800:]}')
                time.sleep(0.05)
            time.sleep(2.0)             # the nodes' fixture state and first diagnostics
            start = time.monotonic()
            minute, cpu0, rss0 = start, pid_cpu(suite.pid), rss_mib(suite.pid)
            print(f'  suite up: {rss0:.0f} MiB resident', flush=True)
            lag_max = 0.0
            for k in range(total):
                due = start + k * period
                while (now := time.monotonic()) < due:
                    time.sleep(min(0.002, due - now))
                lag_max = max(lag_max, now - due)
                m, a = pattern[k % len(pattern)]
                stamp = seconds_to_stamp(100.0 + k * period)
                m.header.stamp = a.header.stamp = stamp
                wrench.publish(m)
                accel.publish(a)
                if now - minute >= 60.0 or k == total - 1:
                    cpu = pid_cpu(suite.pid)
                    with probe.lock:
                        w, c = probe.windows, probe.comparisons
                    print(f'  {(now - start) / 60:5.1f} min: {k + 1} batches sent, {w} windows '
                          f'({k + 1 - w} behind), {c} comparisons; suite '
                          f'{100 * (cpu - cpu0) / (now - minute):.0f} % of a core, '
                          f'{rss_mib(suite.pid):.0f} MiB; publisher late by up to '
                          f'{1e3 * lag_max:.1f} ms', flush=True)
                    minute, cpu0, lag_max = now, cpu, 0.0
                if suite.poll() is not None:
                    raise RuntimeError(f'the suite exited ({suite.returncode}) after {k} '
                                       'batches')
            time.sleep(2.0)
            with probe.lock:
                print(f'end: {total} batches per stream sent, {probe.windows} margins windows '
                      f'({probe.repeated} repeated, {probe.out_of_order} out of stamp order), '
                      f'{probe.comparisons} comparisons; suite resident {rss0:.0f} -> '
                      f'{rss_mib(suite.pid):.0f} MiB', flush=True)
        finally:
            executor.shutdown()
            node.destroy_node()
            rclpy.try_shutdown(context=context)
            suite.send_signal(signal.SIGINT)
            sent = time.monotonic()
            try:
                suite.wait(timeout=30)
                print(f'suite stopped {time.monotonic() - sent:.1f} s after SIGINT')
            except subprocess.TimeoutExpired:
                print('suite still running 30 s after SIGINT: killed')
                if os.environ.get('SOAK_DUMP'):
                    subprocess.run([os.environ['SOAK_DUMP'], 'dump', '--pid', str(suite.pid)])
                suite.kill()
                suite.wait()
            log.seek(0)
            text = log.read()
            lines = [ln for ln in text.splitlines() if 'WARN' in ln or 'ERROR' in ln]
            alarms = [ln for ln in lines if 'UNSTABLE' in ln]
            other = [ln for ln in lines if 'UNSTABLE' not in ln]
            print(f'suite exit {suite.returncode}; {len(alarms)} UNSTABLE lines (the stream '
                  f'is unstable at times), {len(other)} other WARN/ERROR lines'
                  + (':\n' + '\n'.join(other[:10]) if other else ''))
            if other:
                at = text.find(other[0])
                print(text[at:at + 600])
            log.close()


if __name__ == '__main__':
    main()
