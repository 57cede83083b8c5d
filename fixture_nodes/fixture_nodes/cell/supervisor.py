"""The cell's nodes as separate processes, supervised (``fixture-cell run
--separate-processes``): a node process that exits is an ERROR on ``/diagnostics`` naming
it and its exit status, and is restarted after a back-off that doubles with every exit in
a row (``backoff`` .. ``max_backoff`` [s]; a process that ran ``stable`` [s] counts as
healthy again). :meth:`Supervisor.stop` (SIGINT, SIGTERM in the command) stops every
child: SIGINT, then SIGTERM, then SIGKILL after ``grace`` [s] each; the children also get
SIGTERM from the kernel if the supervisor itself dies (Linux parent-death signal).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import ctypes
import dataclasses
import signal
import subprocess
import sys
import threading
import time

PR_SET_PDEATHSIG = 1


def _die_with_parent() -> None:    # pragma: no cover - runs in the child before exec
    """The child gets SIGTERM when the supervisor dies, whatever killed it."""
    try:
        ctypes.CDLL(None, use_errno=True).prctl(PR_SET_PDEATHSIG, int(signal.SIGTERM))
    except (OSError, AttributeError):
        pass


@dataclasses.dataclass
class Child:
    """One supervised process: its name, command line and restart bookkeeping."""

    name: str
    argv: list[str]
    process: subprocess.Popen | None = None
    started: float = 0.0
    exits: int = 0              # exits in a row (reset after a stable run)
    restarts: int = 0
    due: float | None = None    # [monotonic s] restart time after an exit


class Supervisor:
    """Start, watch and restart child processes; ``report(level, text)`` says what
    happened (OK 0, WARN 1, ERROR 2), e.g. on /diagnostics."""

    def __init__(self, commands: dict[str, Sequence[str]], *,
                 report: Callable[[int, str], None] | None = None, backoff: float = 1.0,
                 max_backoff: float = 30.0, stable: float = 60.0, grace: float = 10.0):
        self.children = [Child(name, list(argv)) for name, argv in commands.items()]
        self.report = report or (lambda level, text: print(text, file=sys.stderr))
        self.backoff, self.max_backoff = float(backoff), float(max_backoff)
        self.stable, self.grace = float(stable), float(grace)
        self._stop = threading.Event()

    @property
    def pids(self) -> list[int]:
        return [c.process.pid for c in self.children if c.process is not None]

    def _spawn(self, child: Child) -> None:
        child.process = subprocess.Popen(child.argv, preexec_fn=_die_with_parent)
        child.started = time.monotonic()
        child.due = None

    def start(self) -> Supervisor:
        for child in self.children:
            self._spawn(child)
        return self

    def check(self) -> None:
        """One round: report exited children, restart those whose back-off is over."""
        now = time.monotonic()
        for child in self.children:
            p = child.process
            if child.due is not None:
                if now >= child.due and not self._stop.is_set():
                    child.restarts += 1
                    self._spawn(child)
                    self.report(1, f'{child.name}: restarted (restart {child.restarts}, '
                                   f'pid {child.process.pid})')
                continue
            if p is None or p.poll() is None:
                continue
            if now - child.started >= self.stable:
                child.exits = 0
            child.exits += 1
            delay = min(self.backoff * 2 ** (child.exits - 1), self.max_backoff)
            child.due = now + delay
            self.report(2, f'{child.name}: process {p.pid} exited with {_status(p.returncode)}'
                           f'; restarting in {delay:g} s')

    def spin(self, period: float = 0.2) -> None:
        """Check every ``period`` [s] until :meth:`stop` (from a signal handler or another
        thread)."""
        while not self._stop.wait(period):
            self.check()

    def request_stop(self) -> None:
        """Safe from a signal handler: :meth:`spin` returns, then call :meth:`stop`."""
        self._stop.set()

    def stop(self) -> list[int | None]:
        """Stop every child (SIGINT, then SIGTERM, then SIGKILL, ``grace`` [s] each);
        their exit codes."""
        self._stop.set()
        running = [c.process for c in self.children
                   if c.process is not None and c.process.poll() is None]
        for sig in (signal.SIGINT, signal.SIGTERM, signal.SIGKILL):
            for p in running:
                if p.poll() is None:
                    p.send_signal(sig)
            deadline = time.monotonic() + self.grace
            for p in running:
                try:
                    p.wait(timeout=max(0.0, deadline - time.monotonic()))
                except subprocess.TimeoutExpired:
                    pass
            running = [p for p in running if p.poll() is None]
            if not running:
                break
        return [c.process.returncode if c.process else None for c in self.children]


def _status(code: int | None) -> str:
    if code is not None and code < 0:
        try:
            return f'signal {signal.Signals(-code).name}'
        except ValueError:
            return f'signal {-code}'
    return f'exit code {code}'


def run_supervised(commands: dict[str, Sequence[str]], args: list[str] | None = None,
                   out=sys.stdout, **options) -> int:
    """``commands`` supervised until SIGINT or SIGTERM, with a node ``cell_supervisor``
    whose status on /diagnostics says what happened; 0 when stopped by a signal."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor

    from fixture_nodes.ros.diagnostics import Diagnostics, ERROR, OK, WARN
    context = Context()
    rclpy.init(args=args, context=context)
    node = rclpy.create_node('cell_supervisor', context=context,
                             start_parameter_services=False)
    diagnostics = Diagnostics(node, 'node processes')
    levels = {0: OK, 1: WARN, 2: ERROR}

    def report(level: int, text: str) -> None:
        diagnostics.set(levels[level], text, restarts=sum(c.restarts for c in sup.children))

    sup = Supervisor(commands, report=report, **options)
    previous = {s: signal.signal(s, lambda signum, frame: sup.request_stop())
                for s in (signal.SIGINT, signal.SIGTERM)}
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    try:
        sup.start()
        diagnostics.set(OK, f'started {", ".join(c.name for c in sup.children)}', log=False)
        print(f'started {", ".join(c.name for c in sup.children)} as processes {sup.pids}; '
              f'Ctrl-C stops', file=out, flush=True)
        while not sup._stop.is_set():
            executor.spin_once(timeout_sec=0.2)
            sup.check()
    finally:
        codes = sup.stop()
        for s, handler in previous.items():
            signal.signal(s, handler)
        executor.shutdown()
        node.destroy_node()
        rclpy.try_shutdown(context=context)
    print(f'stopped {len(codes)} node processes', file=out, flush=True)
    return 0
