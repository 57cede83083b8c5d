"""The cell commands: the node suite on recorded data (``demo``: a clamp losing pressure,
the alarm and the planner's answer, with a report, plots and an MCAP to open in Foxglove or
RViz; ``validate``: bags against their ground truth) and live (``run``). The suite and the
replay are :mod:`fixture_nodes.cell`; these are their command lines."""

from __future__ import annotations

import argparse
import math
import pathlib
import signal
import sys

from fixture_nodes.cli.command import Command


def _interruptible(command: str, body, args: argparse.Namespace) -> int:
    """``body(args)`` with Ctrl-C as one line and exit code 130 (no traceback)."""
    try:
        with _CtrlC():
            return body(args)
    except KeyboardInterrupt:
        print(f'fixture-cell {command}: interrupted', file=sys.stderr)
        return 130


class _CtrlC:
    """Ctrl-C as KeyboardInterrupt, remembered: a library that swallows it (trimesh's
    optional imports catch BaseException) cannot make a replay go on; :meth:`check`
    raises it again at the next step."""

    hit = False

    def __enter__(self) -> _CtrlC:
        type(self).hit = False
        self.previous = signal.signal(signal.SIGINT, self._on_signal)
        return self

    def _on_signal(self, signum, frame) -> None:
        type(self).hit = True
        raise KeyboardInterrupt

    @classmethod
    def check(cls) -> None:
        if cls.hit:
            raise KeyboardInterrupt

    def __exit__(self, *exc) -> None:
        signal.signal(signal.SIGINT, self.previous)


def _add_replay_options(parser: argparse.ArgumentParser, mre_help: str) -> None:
    parser.add_argument('--mre-level', type=int, choices=range(6), metavar='0..5',
                        help=mre_help)
    parser.add_argument('--verbose', action='store_true', help="show the nodes' log")


def add_demo_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('--scenario', default='clamp-drop',
                        help='synthetic scenario bag (default clamp-drop: a stable cut, C4 '
                        'loses its pressure at 0.5 s)')
    parser.add_argument('--bag', help='replay this bag instead (needs --config or a sidecar)')
    parser.add_argument('--config', help='fixture config for --bag without a sidecar')
    parser.add_argument('--out', default=str(pathlib.Path('out', 'demo')),
                        help='directory for the recorded outputs and the plots (default '
                        'out/demo)')
    _add_replay_options(parser, 'material-removal effects in the predictor (thesis Table '
                                '5.5)')


def scenario_bag(name: str) -> pathlib.Path:
    """The bag of a synthetic scenario: committed (bags/, installed in the share
    directory), else generated on demand as ``fixture-cell synth`` does (into
    bags/generated/ of a checkout, or the user's cache)."""
    from fixture_nodes.cli.bags import synthesize
    from fixture_nodes.resources import bags_dir, generated_bags_dir
    out = generated_bags_dir()
    for candidate in (bags_dir() / name, out / name):
        if candidate.exists():
            return candidate
    print(f'generating the {name!r} scenario bag into {out} (fixture-cell synth)')
    if synthesize([name], out) != 0:
        raise RuntimeError(f'fixture-cell synth --scenario {name} failed')
    return out / name


def demo(args: argparse.Namespace) -> int:
    """The scenario through the monitoring nodes and the clamp planner: report, plots, the
    3D view, and which file to open with what. The output directory is held for the run
    (a second demo on it is refused in one line); Ctrl-C stops cleanly (exit 130)."""
    from fixture_nodes.cell.outputs import OutputLock
    try:
        lock = OutputLock(args.out)
    except (OSError, RuntimeError) as exc:
        print(f'fixture-cell demo: error: {exc}', file=sys.stderr)
        return 2
    try:
        return _interruptible('demo', _demo, args)
    finally:
        lock.release()


def _demo(args: argparse.Namespace) -> int:
    from fixture_nodes.analysis.report import format_report
    from fixture_nodes.cell.replay import replay
    from fixture_nodes.cell.suite import MONITORING
    try:
        bag = pathlib.Path(args.bag) if args.bag else scenario_bag(args.scenario)
        out = pathlib.Path(args.out)
        result = replay(bag, args.config, out_dir=out / 'outputs',
                        log_level='info' if args.verbose else 'fatal',
                        mre_level=args.mre_level, nodes=(*MONITORING, 'clamp_planner'),
                        mesh_period=0.25)
    except (OSError, ValueError, RuntimeError) as exc:
        print(f'fixture-cell demo: error: {exc}', file=sys.stderr)
        return 2
    _CtrlC.check()
    print(format_report(result))
    try:
        return _demo_outputs(args, bag, out, result)
    except OSError as exc:          # disk full, read-only: one line
        print(f'fixture-cell demo: error: {exc}', file=sys.stderr)
        return 2


def _demo_outputs(args: argparse.Namespace, bag: pathlib.Path, out: pathlib.Path,
                  result) -> int:
    from fixture_nodes.analysis.replay_check import check
    from fixture_nodes.bag.sidecar import find_sidecar, load_sidecar
    from fixture_nodes.cell.replay import read_setpoints
    from fixture_nodes.layouts import foxglove_layout_text
    from fixture_nodes.plotting import replay_plots, view_3d
    from fixture_nodes.resources import layout
    for when, sp in read_setpoints(out / 'outputs', result.first_stamp * 1e-9):
        if sp.provisional:
            continue            # the first plan of a pass; its final plan follows
        forces = ', '.join(f'{n} {f:.0f} N' for n, f in zip(sp.clamp_name, sp.force,
                                                               strict=True))
        print(f'  clamp planner at t = {when:.4f} s: setpoints for pass {sp.pass_index}: '
              f'{forces} ({"feasible" if sp.feasible else "NOT feasible"})')
    paths = replay_plots(result, out)
    view = out / 'view.png'
    try:
        title = view_3d(view, out / 'outputs')
        paths.append(view)
    except ValueError as exc:
        title = None
        print(f'  no 3D view: {exc}')
    for path in paths:
        print(f'  wrote {path}')
    sidecar = find_sidecar(bag)
    if sidecar is not None:
        truth = load_sidecar(sidecar)
        gt = truth.get('ground_truth', truth)
        events = gt.get('events') or []
        print(f'  ground truth ({sidecar.name}): ' + ('; '.join(
            f'{e["kind"]} at {e["contact"]} at t = {float(e["time_s"]):.4f} s' for e in events)
            if events else 'stable, no event'))
        problems = check(result, gt)
        print('  agrees with the ground truth' if not problems else
              '  differs from the ground truth: ' + '; '.join(problems))
    mcap = next((out / 'outputs').glob('*.mcap'), out / 'outputs')
    foxglove = out / 'fixture_cell.foxglove.json'      # the layout for this config's contacts
    foxglove.write_text(foxglove_layout_text(result.contacts))
    print(f"""
What to look at:
  {view}: the 3D view{f' ({title})' if title else ''}
  Foxglove: open {mcap} (Open local file), then Layout > Import from file:
            {foxglove}
  RViz:     rviz2 -d {layout('fixture_cell.rviz')}
            while the bag plays (bag_player {out / 'outputs'}, or ros2 bag play)""")
    return 0


def add_validate_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('bags', nargs='+', metavar='BAG')
    parser.add_argument('--config', help='fixture config (default: from the sidecar)')
    parser.add_argument('--tolerance', type=float, default=0.02,
                        help='allowed difference of event times [s] (default 0.02)')
    parser.add_argument('--plots', metavar='DIR', help='write the plots here')
    parser.add_argument('--offline', action='store_true',
                        help='run the stream cores directly, without ROS (the same outputs, '
                        'faster)')
    parser.add_argument('--rate', type=float, metavar='F',
                        help='play at F x real time with /clock (default: as fast as the '
                        'nodes take it); the outputs are the same')
    _add_replay_options(parser, 'material-removal effects in the predictor (thesis Table '
                                '5.5; 5: with the FE workpiece compliance); default: '
                                'cell_params.yaml')


def validate(args: argparse.Namespace) -> int:
    """PASS or FAIL per bag; exit 1 if one failed, 2 if one could not be replayed, 130 on
    Ctrl-C."""
    return _interruptible('validate', _validate, args)


def _validate(args: argparse.Namespace) -> int:
    from fixture_nodes.analysis.replay_check import check
    from fixture_nodes.analysis.report import format_report
    from fixture_nodes.bag.sidecar import find_sidecar, load_sidecar
    from fixture_nodes.cell.replay import replay, replay_offline, ReplayError
    from fixture_nodes.plotting import replay_plots
    prog = 'fixture-cell validate'
    if args.rate is not None and not (math.isfinite(args.rate) and args.rate > 0):
        print(f'{prog}: error: --rate must be a finite number > 0, got {args.rate}',
              file=sys.stderr)
        return 2
    failed = 0
    for bag in args.bags:
        _CtrlC.check()
        bag = pathlib.Path(bag)
        sidecar = find_sidecar(bag)
        if sidecar is None and args.config is None:
            print(f'{prog}: error: {bag}: no sidecar with the ground truth', file=sys.stderr)
            return 2
        try:
            if args.offline:
                result = replay_offline(bag, args.config, mre_level=args.mre_level)
            else:
                result = replay(bag, args.config,
                                log_level='info' if args.verbose else 'fatal',
                                mre_level=args.mre_level, rate=args.rate)
        except (OSError, ValueError, ReplayError) as exc:
            print(f'{prog}: error: {exc}', file=sys.stderr)
            return 2
        _CtrlC.check()
        print(format_report(result))
        truth = load_sidecar(sidecar) if sidecar else {}
        problems = check(result, truth.get('ground_truth', truth), args.tolerance)
        if args.plots:
            replay_plots(result, pathlib.Path(args.plots) / bag.name)
        if problems:
            failed += 1
            print(f'FAIL {bag.name}: ' + '; '.join(problems))
        else:
            print(f'PASS {bag.name}')
    return 1 if failed else 0


def add_run_arguments(parser: argparse.ArgumentParser) -> None:
    from fixture_nodes.cell.suite import NODES
    parser.add_argument('config', metavar='CONFIG', help='fixture configuration YAML')
    parser.add_argument('--nodes', default=','.join(NODES),
                        help=f'comma-separated subset of {",".join(NODES)}')
    parser.add_argument('--separate-processes', action='store_true',
                        help='one process per node, as on a cell with several computers')
    parser.add_argument('--use-sim-time', action='store_true', help='follow /clock (replay)')
    parser.add_argument('--params-file', help='ROS 2 params YAML (default: cell_params.yaml)')
    parser.add_argument('--namespace', metavar='NS',
                        help='run the cell in this namespace (e.g. /cellB): its topics and '
                        'service are cell/... in it, so two cells share one graph')
    parser.add_argument('--executor', choices=('single', 'events'), default='single',
                        help="one process: rclpy's SingleThreadedExecutor (default) or its "
                        'experimental EventsExecutor (less CPU per message, a shorter latency '
                        'tail under load; docs/performance.md)')


def run(args: argparse.Namespace) -> int:
    """The nodes until Ctrl-C: in one process (one executor) or one process per node."""
    from rclpy.executors import ExternalShutdownException

    from fixture_nodes.cell.suite import Cell, NODES
    from fixture_nodes.resources import default_params
    nodes = [n.strip() for n in args.nodes.split(',') if n.strip()]
    unknown = [n for n in nodes if n not in NODES]
    if unknown:
        print(f'fixture-cell run: error: unknown nodes {unknown} (known: {", ".join(NODES)})',
              file=sys.stderr)
        return 2
    if not pathlib.Path(args.config).is_file():
        print(f'fixture-cell run: error: {args.config}: no such file', file=sys.stderr)
        return 1
    params = str(args.params_file or default_params())
    if args.separate_processes:
        from fixture_nodes.cell.supervisor import run_supervised
        return run_supervised({n: [sys.executable, '-m', NODES[n][0], '--ros-args',
                                   '--params-file', params,
                                   '-p', f'fixture_config:={pathlib.Path(args.config).resolve()}',
                                   '-p', f'use_sim_time:={str(args.use_sim_time).lower()}',
                                   *(['-r', f'__ns:={args.namespace}'] if args.namespace
                                     else [])]
                               for n in nodes})
    cell = Cell(args.config, nodes, args.use_sim_time, params, namespace=args.namespace,
                executor=args.executor)
    print(f'running {", ".join(n.get_name() for n in cell.nodes)} in one process '
          f'({cell.executor_kind} executor); Ctrl-C stops')

    def stop(signum: int, frame) -> None:
        raise KeyboardInterrupt
    # SIGINT and SIGTERM stop the nodes cleanly, whatever this process inherited: started
    # as a background job of a non-interactive shell it has SIGINT ignored (Python keeps
    # that, and the SIGINT that should end the run did nothing), and SIGTERM (systemd,
    # docker stop) killed it without destroying the nodes.
    handlers = {s: signal.signal(s, stop) for s in (signal.SIGINT, signal.SIGTERM)}
    try:
        cell.spin()
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        for signum, previous in handlers.items():
            signal.signal(signum, previous)
        cell.stop()
    return 0


COMMANDS = (
    Command('demo', 'replay a clamp losing pressure through the nodes: report, plots, 3D view',
            'What monitoring is for, on recorded data: a stable cut, a clamp losing pressure, '
            "the alarm at the contact that gives way and the planner's new setpoints. "
            'Replays the scenario bag through the node suite, records inputs and outputs '
            '(MCAP with TF and markers), prints the report, writes the plots and the 3D '
            'view, and says which file to open with what.',
            add_demo_arguments, demo),
    Command('validate', 'replay bags and check them against their ground truth',
            'Replay a bag through the node suite and check it against its sidecar ground '
            'truth.', add_validate_arguments, validate),
    Command('run', 'start the node suite',
            'Start the node suite: in one process (one executor) or as separate processes.',
            add_run_arguments, run),
)
