"""Minimal reproduction: the three failures of rclpy's experimental EventsExecutor (Jazzy,
rclpy 7.1.5) that the cell works around.

Run: ``python bench/events_executor_hang.py`` (private domain, this host only). Prints one
line per case; each case runs in a child process with a 10 s limit.

1. ``guard``: a node with a guard condition (dynamics_node's FE completion at MRE5): the
   first ``spin_once`` raises ``RuntimeError: Guard conditions not supported``. This was
   the "crash" of the suite: every node of the suite was on one executor.
2. ``shutdown``: ``spin()`` in a thread while the main thread publishes (what a replay
   does: the player publishes, the cell spins): the publishing loop hangs before its
   end, and ``shutdown()`` from another thread does not end ``spin()`` either.
   ``spin_timeout``: ``spin(timeout_sec=0.05)`` in a loop that checks a stop flag takes no
   message at all (0 of 3000).
3. ``info``: a subscription whose callback takes the message info (``callback(msg, info)``):
   ``spin_once`` raises ``SystemError: null argument to internal routine`` when the message
   comes (the recorder therefore takes none with log time 'header').
4. ``async``: a service whose callback is a coroutine (clamp_planner_node's): the response
   is the coroutine itself, ``send_response`` raises TypeError in ``spin_once`` and the
   client never gets an answer.
5. ``spin_once``: the workaround used by :func:`fixture_nodes.cell.suite.spin_events`:
   ``spin_once(timeout)`` in a loop that checks a stop flag, ``shutdown()`` after the
   spinning thread has ended. Works; also prints the time to take N messages against
   the SingleThreadedExecutor (the reason to use it).
"""

import os
import subprocess
import sys

CHILD = r"""
import sys, threading, time
import rclpy
from rclpy.context import Context
from rclpy.executors import SingleThreadedExecutor
from rclpy.experimental import EventsExecutor
from std_msgs.msg import String
case = sys.argv[1]
ctx = Context()
rclpy.init(context=ctx, domain_id=int(sys.argv[2]))
node = rclpy.create_node('repro', context=ctx)
got = []
N = 3000
node.create_subscription(String, 't', lambda m: got.append(1), N)
pub = node.create_publisher(String, 't', N)
if case == 'guard':
    node.create_guard_condition(lambda: None)
if case == 'info':
    node.create_subscription(String, 't', lambda m, info: got.append(1), N)
if case == 'async':
    from fixture_msgs.srv import RecommendClamps as Service

    async def answer(request, response):
        response.success = True
        return response
    node.create_service(Service, 'recommend', answer)
    client = node.create_client(Service, 'recommend')
ex = SingleThreadedExecutor(context=ctx) if case == 'single' else EventsExecutor(context=ctx)
ex.add_node(node)
stop = threading.Event()
if case == 'guard':
    try:
        ex.spin_once(timeout_sec=0.1)
        print('guard: no error')
    except RuntimeError as exc:
        print(f'guard: spin_once raised RuntimeError: {exc}')
    sys.exit(0)
if case == 'info':
    while pub.get_subscription_count() < 2:
        time.sleep(0.01)
    pub.publish(String(data='x'))
    try:
        for _ in range(20):
            ex.spin_once(timeout_sec=0.05)
        print(f'info: no error ({len(got)} messages)')
    except SystemError as exc:
        print(f'info: spin_once raised SystemError: {exc}')
    sys.exit(0)
if case == 'async':
    client.wait_for_service(timeout_sec=5.0)
    future = client.call_async(Service.Request())
    try:
        for _ in range(40):
            ex.spin_once(timeout_sec=0.05)
            if future.done():
                break
        print(f'async: answered: {future.done()}')
    except TypeError as exc:
        print('async: spin_once raised TypeError (the coroutine as the response)')
    sys.exit(0)
def loop():
    if case == 'shutdown':
        ex.spin()
    elif case == 'spin_timeout':
        while not stop.is_set():
            ex.spin(timeout_sec=0.05)
    else:
        while not stop.is_set():
            ex.spin_once(timeout_sec=0.05)
th = threading.Thread(target=loop, daemon=True)
th.start()
time.sleep(0.5)
print(f'{case}: spinning', flush=True)
while pub.get_subscription_count() < 1:
    time.sleep(0.01)
print(f'{case}: matched', flush=True)
t0 = time.perf_counter()
for _ in range(N):
    pub.publish(String(data='x'))
print(f'{case}: published', flush=True)
while len(got) < N and time.perf_counter() - t0 < 5:
    time.sleep(0.001)
took = time.perf_counter() - t0
if case == 'shutdown':
    print('shutdown: calling shutdown() from the main thread ...', flush=True)
    ex.shutdown()
    th.join()
else:
    stop.set()
    th.join()
    ex.shutdown()
print(f'{case}: {len(got)} of {N} messages in {took * 1e3:.0f} ms, stopped cleanly')
node.destroy_node()
rclpy.try_shutdown(context=ctx)
"""


def main() -> None:
    env = dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE='LOCALHOST')
    domain = 150 + os.getpid() % 50
    for case in ('guard', 'info', 'async', 'shutdown', 'spin_once', 'spin_timeout', 'single'):
        try:
            proc = subprocess.run([sys.executable, '-c', CHILD, case, str(domain)], env=env,
                                  capture_output=True, text=True, timeout=10)
            lines = [ln for ln in proc.stdout.splitlines() if ln.strip()]
            print(lines[-1] if lines else f'{case}: exit {proc.returncode}: '
                  f'{proc.stderr.strip().splitlines()[-1:]}')
        except subprocess.TimeoutExpired as exc:
            out = (exc.stdout or b'').decode().strip().splitlines()
            print(f'{case}: HUNG (killed after 10 s); last output: {out[-1:] or "none"}')


if __name__ == '__main__':
    main()
