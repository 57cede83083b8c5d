"""The bag commands: ``play`` a rosbag2 bag onto the ROS graph (also the ``bag_player``
executable), ``record`` topics into an MCAP bag, ``synth``: write a synthetic scenario bag
with its ground truth. The player, the recorder and the generator live in
:mod:`fixture_nodes.bag`; these are their command lines."""

from __future__ import annotations

import argparse
import math
import pathlib
import signal
import sys
import threading
import time
from typing import Any

from fixture_nodes.bag.scenarios import SCENARIOS
from fixture_nodes.cli import options
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import NonNegative, Positive

SYNTH_PROG = 'fixture-cell synth'
SYNTH_OUT = pathlib.Path('bags') / 'generated'


def add_play_arguments(parser: argparse.ArgumentParser) -> None:
    """The player's options (``fixture-cell play`` and ``bag_player``)."""
    parser.add_argument('bag', help='rosbag2 bag: directory, .mcap or .db3 file')
    speed = parser.add_mutually_exclusive_group()
    speed.add_argument('--rate', type=float, default=1.0, metavar='FACTOR', action=Positive,
                       help='playback speed factor (default 1: real time)')
    speed.add_argument('--as-fast-as-possible', action='store_true',
                       help='no timing: publish as fast as reliable subscribers acknowledge')
    parser.add_argument('--topics', nargs='+', metavar='TOPIC',
                        help='play only these topics (default: all)')
    parser.add_argument('--start-offset', type=float, default=0.0, metavar='SEC',
                        action=NonNegative, help='skip this much bag time at the start [s]')
    parser.add_argument('--duration', type=float, metavar='SEC', action=Positive,
                        help='play only this much bag time [s]')
    parser.add_argument('--loop', action='store_true', help='play again and again')
    parser.add_argument('--wait-for-subscribers', type=int, default=0, metavar='N',
                        action=NonNegative,
                        help='before playing, wait until every publisher (with /clock) has '
                             'N matched subscriptions (default 0)')
    parser.add_argument('--wait-timeout', type=float, metavar='SEC',
                        help='give up (exit 1) after waiting this long for subscribers')
    parser.add_argument('--clock-rate', type=float, default=100.0, metavar='HZ',
                        action=NonNegative,
                        help='/clock ticks per wall second between messages (default 100)')
    parser.add_argument('--no-clock', action='store_true', help='do not publish /clock')
    parser.add_argument('--quiet', action='store_true', help='no progress line, no summary')
    # The command line for rclpy.init, which reads only its --ros-args sections
    # (bag_player sets it; fixture-cell play takes no ROS arguments).
    parser.set_defaults(ros_argv=None)


def play(args: argparse.Namespace) -> int:
    """Play with parsed options; 0 on success or interruption, 1 on a bad bag."""
    import rclpy
    from rclpy.context import Context

    from fixture_nodes.bag.player import BagError, BagPlayer, PROG, summary
    out, err = sys.stdout, sys.stderr
    context = Context()
    rclpy.init(args=args.ros_argv or [PROG], context=context)
    player = None
    handlers: dict[int, Any] = {}
    try:
        try:
            player = BagPlayer(
                args.bag, topics=args.topics, rate=args.rate, fast=args.as_fast_as_possible,
                wait_for_subscribers=args.wait_for_subscribers, wait_timeout=args.wait_timeout,
                start_offset=args.start_offset, duration=args.duration, loop=args.loop,
                clock=not args.no_clock, clock_rate=args.clock_rate,
                progress=None if args.quiet else err, context=context)
            if not player.topics:
                raise BagError(f'{args.bag}: no playable topics')

            def stop(signum: int, frame: Any) -> None:
                player.stop()

            for signum in (signal.SIGINT, signal.SIGTERM):
                handlers[signum] = signal.signal(signum, stop)
            stats = player.play()
            if player.damage is not None:
                raise BagError(player.damage)
        except BagError as exc:
            err.write(f'{PROG}: error: {exc}\n')
            return 1
        if not args.quiet:
            out.write(summary(stats) + '\n')
            out.flush()
        return 0
    except KeyboardInterrupt:   # before the handlers were installed
        return 0
    finally:
        for signum, handler in handlers.items():
            signal.signal(signum, handler)
        if player is not None:
            player.close()
        rclpy.shutdown(context=context)


def add_record_arguments(parser: argparse.ArgumentParser) -> None:
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument('--topics', nargs='+', metavar='TOPIC', help='topics to record')
    which.add_argument('--all', action='store_true',
                       help='every topic discovered (except /rosout, /parameter_events)')
    parser.add_argument('-o', '--output', metavar='DIR',
                        help='bag directory to create (default rosbag2_<date>-<time>)')
    parser.add_argument('--duration', type=float, metavar='SEC', action=Positive,
                        help='stop after this many seconds (default: at SIGINT/SIGTERM)')
    parser.add_argument('--discovery-period', type=float, default=0.5, metavar='SEC',
                        action=Positive,
                        help='how often new topics are looked for [s] (default 0.5)')
    parser.add_argument('--quiet', action='store_true', help='no summary')


def record(args: argparse.Namespace) -> int:
    """Record with parsed options until SIGINT/SIGTERM or ``--duration``; exit code."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.node import Node

    from fixture_nodes.bag.recorder import default_output, PROG, Recorder, RecorderError
    out, err = sys.stdout, sys.stderr
    output = pathlib.Path(args.output or default_output())
    if output.exists():
        err.write(f'{PROG}: error: {output}: exists already, not overwriting\n')
        return 1
    stop = threading.Event()

    def handler(signum: int, frame: Any) -> None:
        stop.set()

    handlers = {s: signal.signal(s, handler) for s in (signal.SIGINT, signal.SIGTERM)}
    context = Context()
    rclpy.init(args=[PROG], context=context)
    node = Node('recorder', context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(node)
    recorder = Recorder(output, args.topics, all_topics=args.all, node=node,
                        discovery_period=args.discovery_period, log=err)
    try:
        try:
            recorder.start()
        except RecorderError as exc:
            err.write(f'{PROG}: error: {exc}\n')
            return 1
        if not args.quiet:
            what = 'all topics' if args.all else ' '.join(args.topics)
            err.write(f'{PROG}: recording {what} to {output} (Ctrl-C to stop)\n')
            err.flush()
        deadline = None if args.duration is None else time.monotonic() + args.duration
        while not stop.is_set() and (deadline is None or time.monotonic() < deadline):
            executor.spin_once(timeout_sec=0.05)
    finally:
        recorder.stop()
        for signum, previous in handlers.items():
            signal.signal(signum, previous)
        executor.shutdown()
        node.destroy_node()
        rclpy.shutdown(context=context)
    if not args.quiet:
        out.write(recorder.summary() + '\n')
        out.flush()
    return 0


def add_synth_arguments(parser: argparse.ArgumentParser) -> None:
    which = parser.add_mutually_exclusive_group(required=True)
    which.add_argument('--scenario', action='append', choices=sorted(SCENARIOS),
                       metavar='NAME', help='scenario to generate (repeatable; see --list)')
    which.add_argument('--all', action='store_true', help='every scenario')
    which.add_argument('--list', action='store_true', help='print the scenarios and exit')
    which.add_argument('--gcode', metavar='PROG.nc', help='a pass of this NC program on '
                       '--config instead of a scenario (docs/gcode.md)')
    parser.add_argument('--out', type=pathlib.Path, default=SYNTH_OUT,
                        help=f'output directory (default {SYNTH_OUT}/)')
    parser.add_argument('--duration', type=float, metavar='S',
                        help='window [s] (default: per scenario, 1-2 s)')
    parser.add_argument('--seed', type=int, default=0, help='sensor noise seed (default 0)')
    g = parser.add_argument_group('with --gcode')
    g.add_argument('--config', help='fixture configuration YAML (required with --gcode)')
    g.add_argument('--pass', dest='pass_index', type=int, default=1, metavar='N',
                   help="the program's pass to cut in the window (default 1; its first cut "
                        'must enter the part from outside)')
    g.add_argument('--name', help='bag name (default PROG-passN)')
    options.add_program_options(parser)


def synth(args: argparse.Namespace) -> int:
    """Exit 0 on success, 1 when a scenario fails, 2 for unusable values."""
    if args.list:
        width = max(len(n) for n in SCENARIOS)
        for sc in SCENARIOS.values():
            print(f'{sc.name:<{width}}  {sc.duration:4.1f} s  {sc.summary}')
        return 0
    if args.gcode:
        from fixture_nodes.bag.scenarios import program_scenario
        if not args.config:
            print(f'{SYNTH_PROG}: error: --gcode needs --config CONFIG', file=sys.stderr)
            return 2
        offset = (tuple(float(v) for v in options.floats(args.work_offset, 3,
                                                          '--work-offset'))
                  if args.work_offset else None)
        scenario = program_scenario(args.gcode, args.config, args.tools, args.pass_index,
                                    args.name, work_offset=offset,
                                    chord_tolerance=args.chord_tolerance)
        return synthesize([scenario.name], args.out, args.duration, args.seed,
                          {scenario.name: scenario})
    names = list(SCENARIOS) if args.all else list(dict.fromkeys(args.scenario))
    return synthesize(names, args.out, args.duration, args.seed)


def synthesize(names: list[str], out: pathlib.Path, duration: float | None = None,
               seed: int = 0, scenarios: dict | None = None) -> int:
    """Generate the scenario bags ``names`` (of ``scenarios``, default the bundled ones)
    into ``out`` and print what each holds; the exit code of ``fixture-cell synth``."""
    scenarios = SCENARIOS if scenarios is None else scenarios
    from fixture_nodes.bag.synth import generate, SynthError
    if duration is not None and not (math.isfinite(duration) and duration > 0):
        print(f'{SYNTH_PROG}: error: --duration must be > 0 s, got {duration}',
              file=sys.stderr)
        return 2
    for name in names:       # refuse before spending any time
        for p in (out / name, out / f'{name}.yaml'):
            if p.exists():
                print(f'{SYNTH_PROG}: error: {p} exists; remove it or choose another --out',
                      file=sys.stderr)
                return 1
    for name in names:
        try:
            _, bag, data = generate(scenarios[name], out, duration, seed)
        except SynthError as exc:
            print(f'{SYNTH_PROG}: error: {exc}', file=sys.stderr)
            return exc.code
        size = sum(f.stat().st_size for f in bag.rglob('*') if f.is_file())
        print(f'{bag}/: {data["duration_s"]:g} s of {name}, {size / 1e6:.2f} MB; '
              f'ground truth in {bag.parent / (bag.name + ".yaml")}')
        for topic, entry in data['topics'].items():
            print(f'  {topic:<36} {entry["count"]:>6}')
        events = data['ground_truth']['events']
        if not events:
            print('  events: none (stable)')
        for e in events:
            print(f'  event: {e["contact"]:<4} {e["kind"]:<8} at {e["time_s"]:.4f} s')
    return 0


PLAY = Command('play', 'replay a bag (MCAP or sqlite3) as raw CDR, with /clock',
               'Replay a rosbag2 bag (MCAP or sqlite3, directory or single file) onto the ROS '
               'graph.', add_play_arguments, play)

COMMANDS = (
    PLAY,
    Command('record', 'record topics to an MCAP bag',
            'Record ROS topics into an MCAP rosbag2 bag (version 9) as raw CDR.',
            add_record_arguments, record),
    Command('synth', 'write a synthetic scenario bag with its ground truth',
            'Simulate the truth of a scenario (nonlinear contacts, stick-slip friction, '
            'hydraulic clamps) and write a rosbag2 MCAP bag of the cell input topics plus '
            '<bag>.yaml with the ground truth.', add_synth_arguments, synth),
)
