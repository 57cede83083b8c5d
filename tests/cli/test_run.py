"""`fixture-cell run` in one process: the nodes come up on the graph and publish their
diagnostics with either executor, and Ctrl-C (SIGINT) or SIGTERM stops them with exit code
0, also when the run was started with SIGINT ignored (a background job of a script)."""

import signal
import subprocess
import sys

from diagnostic_msgs.msg import DiagnosticArray
import pytest
import rclpy

from conftest import CONFIG_DIR, wait

pytestmark = pytest.mark.ros


@pytest.mark.parametrize('executor, inherited, stop', [
    ('single', signal.SIG_DFL, signal.SIGINT), ('events', signal.SIG_DFL, signal.SIGINT),
    # A background job of a non-interactive shell starts with SIGINT ignored; the run
    # ignored the SIGINT that ends it (still spinning 10 s later) until it set its own.
    ('events', signal.SIG_IGN, signal.SIGINT),
    ('single', signal.SIG_DFL, signal.SIGTERM),     # systemd, docker stop
], ids=['single', 'events', 'events-sigint-ignored', 'single-sigterm'])
def test_run_in_one_process_with_either_executor(ros_context, executor, inherited, stop,
                                                 tmp_path):
    # stderr to a file: a pipe nobody reads blocks the process once its log fills it
    # (64 KiB), and a blocked process does not stop on SIGINT.
    errors = open(tmp_path / 'stderr', 'w+')      # noqa: SIM115 - closed below
    proc = subprocess.Popen(
        [sys.executable, '-m', 'fixture_nodes.cli', 'run', str(CONFIG_DIR / 'deng2006_ch3.yaml'),
         '--nodes', 'stability,accel_monitor', '--executor', executor],
        stdout=subprocess.PIPE, stderr=errors, text=True,
        # SIGINT as the case says whatever the test worker has (started from a terminal:
        # its default; as a background job: ignored).
        preexec_fn=lambda: signal.signal(signal.SIGINT, inherited))
    node = rclpy.create_node('run_probe', context=ros_context)
    seen = set()
    node.create_subscription(DiagnosticArray, '/diagnostics',
                             lambda m: seen.update(s.name for s in m.status), 100)
    spinner = rclpy.executors.SingleThreadedExecutor(context=ros_context)
    spinner.add_node(node)
    try:
        line = proc.stdout.readline()
        assert f'({executor} executor)' in line, line
        assert wait(lambda: spinner.spin_once(timeout_sec=0.05) or
                    {'stability_node', 'accel_monitor_node'} <= {n.split(':')[0] for n in seen},
                    30), seen
        proc.send_signal(stop)
        try:
            code = proc.wait(timeout=60)      # 20 s was too short twice at load 6
        except subprocess.TimeoutExpired:
            errors.seek(0)
            pytest.fail(f'no exit 60 s after {stop.name}; its stderr ends: '
                        f'{errors.read()[-2000:]}')
        errors.seek(0)
        text = errors.read()
        assert code == 0, text[-2000:]
        assert 'Traceback' not in text
    finally:
        if proc.poll() is None:
            proc.kill()
        errors.close()
        node.destroy_node()
