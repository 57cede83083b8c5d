"""fixture-cell run --separate-processes (issue #13): a node process that dies is an
ERROR on /diagnostics and is restarted; SIGTERM or SIGINT stops every child."""

import os
import re
import signal
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
import pytest
import rclpy

from conftest import CONFIG_DIR, wait

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    try:                            # a zombie of an exited child is not alive
        with open(f'/proc/{pid}/stat') as f:
            return f.read().split(')')[-1].split()[0] != 'Z'
    except FileNotFoundError:
        return False


def _wait(predicate, timeout=60.0):
    return wait(predicate, timeout, period=0.05)


def test_a_child_that_exits_is_reported_and_restarted_with_back_off():
    from fixture_nodes.cell.supervisor import Supervisor
    reports = []
    sup = Supervisor({'sleeper': [sys.executable, '-c', 'import time; time.sleep(60)']},
                     report=lambda level, text: reports.append((level, text)),
                     backoff=0.1, max_backoff=0.4).start()
    try:
        for round_ in range(4):
            pid = sup.pids[0]
            os.kill(pid, signal.SIGKILL)
            assert _wait(lambda n=round_ + 1: (sup.check() or True)
                         and sup.children[0].restarts == n, 10)
            assert sup.pids[0] != pid
        errors = [t for level, t in reports if level == 2]
        assert len(errors) == 4 and 'exited with signal SIGKILL' in errors[0], reports
        # The back-off doubles up to its limit.
        assert [re.search(r'in ([\d.]+) s', t).group(1) for t in errors] == \
            ['0.1', '0.2', '0.4', '0.4']
    finally:
        codes = sup.stop()
    assert not _alive(sup.children[0].process.pid) and codes[0] is not None


@pytest.mark.parametrize('sig', [signal.SIGTERM, signal.SIGINT])
def test_run_separate_processes_supervises_and_stops_its_children(ros_context, sig):
    env = dict(os.environ)
    proc = subprocess.Popen(
        [sys.executable, '-m', 'fixture_nodes.cli', 'run', str(CH3), '--separate-processes',
         '--nodes', 'stability,accel_monitor'], stdout=subprocess.PIPE, text=True, env=env,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    node = rclpy.create_node('supervisor_probe', context=ros_context)
    statuses = []
    node.create_subscription(DiagnosticArray, '/diagnostics',
                             lambda m: statuses.extend(m.status), 100)
    executor = rclpy.executors.SingleThreadedExecutor(context=ros_context)
    executor.add_node(node)
    pids, children = [], []
    try:
        line = proc.stdout.readline()
        pids = [int(p) for p in re.findall(r'\d+', line.split('processes', 1)[1])]
        assert len(pids) == 2, line
        assert _wait(lambda: all(_alive(p) for p in pids))
        # The probe hears the supervisor (its 1 Hz status) before the kill, so that it gets
        # the one ERROR published at the exit (missed at load 4 after a fixed 2 s sleep); a
        # kill during the nodes' import is fine.
        assert _wait(lambda: executor.spin_once(timeout_sec=0.1) or
                     any(s.name.startswith('cell_supervisor') for s in statuses))
        os.kill(pids[0], signal.SIGKILL)

        def restarted():
            executor.spin_once(timeout_sec=0.1)
            return any(s.name.startswith('cell_supervisor') and s.level == DiagnosticStatus.ERROR
                       and f'process {pids[0]} exited' in s.message for s in statuses) and \
                any('restarted' in s.message for s in statuses)
        assert _wait(restarted), [s.message for s in statuses]
        with open(f'/proc/{proc.pid}/task/{proc.pid}/children') as f:
            children = [int(p) for p in f.read().split()]
        assert len(children) == 2 and pids[1] in children and pids[0] not in children
        proc.send_signal(sig)
        assert proc.wait(timeout=60) == 0
        assert _wait(lambda: not any(_alive(p) for p in children), 10), children
    finally:
        if proc.poll() is None:
            proc.kill()
        for pid in set(pids + children):     # never leave a node running (old runners did)
            if _alive(pid):
                os.kill(pid, signal.SIGKILL)
        node.destroy_node()
