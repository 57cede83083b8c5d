"""Bag replay validation: a bag through the real node suite, a report, and a verdict.

``fixture-cell demo`` and ``fixture-cell validate BAG`` use :func:`replay`: the nodes
(geometry, dynamics, stability, accelerometer monitor) run on one private ROS context, the
bag player publishes the bag as fast as the nodes consume it without loss, the recorder
writes every output topic to MCAP, and the outputs are summarised: worst lift-off and slip
per contact, every instability event (contact, kind, first time), predicted against
measured RMS acceleration, samples in against samples out. With a sidecar
(``<bag>.yaml``, written by ``fixture-cell synth``) the result is checked against its
ground truth."""

from __future__ import annotations

import argparse
import pathlib
import shutil
import sys
import tempfile
import time

import rclpy
from rclpy.context import Context
from rosbags.rosbag2 import Reader

from fixture_msgs.msg import AccelBatch, ContactMargins, WorkpieceMotionBatch
from fixture_nodes.analysis.replay_check import _summarise, check, ReplayResult
from fixture_nodes.analysis.report import format_report
from fixture_nodes.bag.player import BagPlayer
from fixture_nodes.bag.recorder import Recorder
from fixture_nodes.bag.sidecar import find_sidecar, load_sidecar, resolve_config
from fixture_nodes.cell.suite import Cell, MONITORING
from fixture_nodes.model.config import load_config
from fixture_nodes.plotting import margins_stem, pyplot, save
from fixture_nodes.resources import default_params, ROOT
from fixture_nodes.ros import ERROR, LeanNode, stamp_to_seconds

OUTPUTS = ['/cell/workpiece/motion_batch', '/cell/accelerometer/predicted_batch',
           '/cell/contacts/margins', '/cell/fixture/state', '/cell/workpiece/mass_properties',
           '/cell/accelerometer/comparison', '/diagnostics']


def _bag_info(bag: pathlib.Path) -> tuple[int, int, float, float | None]:
    """(wrench samples, wrench batches, duration [s], first stamp [s]) of the bag."""
    from fixture_msgs.msg import WrenchBatch
    batches = _read_messages(bag, '/cell/dynamometer/wrench_batch', WrenchBatch)
    if not batches:
        return 0, 0, 0.0, None
    t_first = stamp_to_seconds(batches[0].header.stamp)
    last = batches[-1]
    t_last = stamp_to_seconds(last.header.stamp) + len(last.force_x) * last.sample_period
    return sum(len(b.force_x) for b in batches), len(batches), t_last - t_first, t_first


def replay(bag: str | pathlib.Path, config: str | pathlib.Path | None = None,
           out_dir: str | pathlib.Path | None = None, criterion: str | None = None,
           timeout: float = 300.0, progress=None, log_level: str = 'fatal',
           nodes=MONITORING, mre_level: int | None = None) -> ReplayResult:
    """Replay ``bag`` through the node suite; see the module docstring. The nodes log at
    ``log_level`` (default: only fatal; their diagnostics are recorded and reported).
    ``mre_level`` overrides the dynamics node's (thesis Table 5.5; 5: FE compliance);
    default: the sidecar's ``predictor.mre_level``, else cell_params.yaml."""
    bag = pathlib.Path(bag)
    sidecar = find_sidecar(bag)
    if config is None:
        if sidecar is None:
            raise ValueError(f'{bag}: no sidecar; give the fixture config')
        config = resolve_config(load_sidecar(sidecar)['config'], sidecar.parent)
    if mre_level is None and sidecar is not None:
        # A bag whose truth has an elastic part says so: replay it at MRE5.
        mre_level = (load_sidecar(sidecar).get('predictor') or {}).get('mre_level')
    cfg = load_config(config)
    samples_in, n_batches, duration, t_first = _bag_info(bag)
    context = Context()
    rclpy.init(args=['--ros-args', '--params-file', str(default_params()), '--log-level',
                     log_level], context=context)
    # A replay is exact: batches stamped after a clamp or mass change use its solution. No
    # workpiece mesh: nobody looks at it, and its first boolean over a long path (ch3-last-
    # pass: ~7,800 increments) held the one executor thread for ~20 s.
    overrides = {'dynamics': {'hold_for_solve': True}, 'geometry': {'mesh_period': 0.0}}
    if criterion:
        overrides['stability'] = {'criterion': criterion}
    if mre_level is not None:
        overrides['dynamics']['mre_level'] = int(mre_level)
    cell = Cell(str(config), nodes, context=context, overrides=overrides)
    scratch = None
    if out_dir is None:
        scratch = tempfile.TemporaryDirectory(prefix='fixture-replay-')
        output_bag = pathlib.Path(scratch.name) / 'outputs'
    else:
        output_bag = pathlib.Path(out_dir)
        if output_bag.exists():
            shutil.rmtree(output_bag)
        output_bag.parent.mkdir(parents=True, exist_ok=True)
    # The recorder's node joins the cell's executor: one thread serves everything.
    recorder_node = LeanNode('replay_recorder', context=context,
                             start_parameter_services=False)
    recorder = Recorder(output_bag, OUTPUTS, node=recorder_node, discovery_period=0.1)
    cell.executor.add_node(recorder_node)
    recorder.start()
    cell.start()
    wall = float('nan')
    try:
        dyn = cell.node('dynamics_node')
        stab = cell.node('stability_node')
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and not (
                dyn.model is not None and dyn.motion_pub.get_subscription_count() >= 2
                and stab.pub.get_subscription_count() >= 1
                and {'/cell/workpiece/motion_batch', '/cell/contacts/margins'}
                <= recorder.counts.keys()):
            time.sleep(0.02)
        # The latched tool path first, so that the schedule exists before the positions.
        player = BagPlayer(bag, topics=['/cell/tool/path'], fast=True, clock=False,
                           context=context)
        try:
            has_path = bool(player.topics)
            if has_path:
                player.play()
        finally:
            player.close()
        geo_node = next((n for n in cell.nodes if n.get_name() == 'geometry_node'), None)
        deadline = time.monotonic() + timeout
        while has_path and geo_node is not None and time.monotonic() < deadline and \
                geo_node.tracker is None and geo_node.diagnostics.level != ERROR:
            time.sleep(0.05)
        with Reader(bag) as reader:
            rest = sorted({c.topic for c in reader.connections} - {'/cell/tool/path'})
        # Only the topics that a node of the cell takes (the player waits for a subscriber).
        taken = {sub.topic_name for node in cell.nodes for sub in node.subscriptions}
        rest = [t for t in rest if t in taken]
        player = BagPlayer(bag, topics=rest, fast=True, wait_for_subscribers=1,
                           wait_timeout=30.0, clock=False, progress=progress, context=context)
        try:
            player.wait_for_matches()
            t0 = time.monotonic()           # replay time: from the first message published
            player.play()
        finally:
            player.close()
        windows = n_batches // max(1, stab.window_batches)
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline and (
                recorder.counts.get('/cell/workpiece/motion_batch', 0) < n_batches
                or recorder.counts.get('/cell/contacts/margins', 0) < windows):
            time.sleep(0.002)
        wall = time.monotonic() - t0
        time.sleep(0.1)                      # diagnostics and the last comparisons
    finally:
        recorder.stop()
        cell.stop()
        recorder_node.destroy_node()
        rclpy.try_shutdown(context=context)
    outputs = _read_outputs(output_bag)
    measured = _read_messages(bag, '/cell/accelerometer/accel_batch', AccelBatch)
    result = _summarise(bag, cfg, outputs['margins'], outputs['motion_samples'], samples_in,
                        outputs['predicted'], measured, t_first,
                        None if scratch else output_bag, wall, duration)
    if scratch is not None:
        scratch.cleanup()
    return result


def _read_messages(bag: pathlib.Path, topic: str, cls) -> list:
    from rclpy.serialization import deserialize_message
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        return [deserialize_message(bytes(raw), cls)
                for _, _, raw in reader.messages(connections=conns)]


def _read_outputs(bag: pathlib.Path) -> dict:
    margins = _read_messages(bag, '/cell/contacts/margins', ContactMargins)
    margins.sort(key=lambda m: stamp_to_seconds(m.header.stamp))
    motion = _read_messages(bag, '/cell/workpiece/motion_batch', WorkpieceMotionBatch)
    return {'margins': margins, 'motion_samples': sum(len(m.dx) for m in motion),
            'predicted': _read_messages(bag, '/cell/accelerometer/predicted_batch',
                                        AccelBatch)}


def write_plots(result: ReplayResult, directory: pathlib.Path) -> list[pathlib.Path]:
    """Margins stem plot (thesis Fig. 3.14) and time series as PNG."""
    plt = pyplot()
    directory.mkdir(parents=True, exist_ok=True)
    stem = directory / 'margins.png'
    margins_stem(stem, result.contacts, result.worst_liftoff, result.worst_slip,
                 f'{result.config_name}: replay of {result.bag.name} (> 0 unstable)', 'worst')
    series = directory / 'time_series.png'
    s = result.series
    rows = 3 if 'accel_time' in s else 2
    fig, axes = plt.subplots(rows, 1, figsize=(9, 2.8 * rows))
    axes[0].sharex(axes[1])
    for i, name in enumerate(result.contacts):
        if len(s['time']):
            axes[0].plot(s['time'], s['liftoff'][:, i] * 1e6, label=name, lw=0.8)
            axes[1].plot(s['time'], s['slip'][:, i], label=name, lw=0.8)
    axes[0].axhline(0, color='k', lw=0.8)
    axes[1].axhline(0, color='k', lw=0.8)
    axes[0].set_ylabel('lift-off [µm]')
    axes[1].set_ylabel('slip [N]')
    axes[0].legend(ncol=5, fontsize=7)
    axes[1].set_xlabel('time since the first sample [s]')
    if rows == 3:
        # The last 25 ms only: at full length the two signals are a solid band.
        t = s['accel_time']
        last = t >= t[-1] - 0.025
        for j, axis in enumerate('xyz'):
            axes[2].plot(t[last] * 1e3, s['accel_predicted'][last, j], lw=1.0,
                         label=f'predicted {axis}', color=f'C{j}')
            axes[2].plot(t[last] * 1e3, s['accel_measured'][last, j], lw=0.8, ls='--',
                         label=f'measured {axis}', color=f'C{j}', alpha=0.8)
        axes[2].set_ylabel('accel [m/s²]')
        axes[2].set_xlabel('time since the first sample [ms] (last 25 ms)')
        axes[2].legend(fontsize=7, ncol=3)
    save(fig, series)
    return [stem, series]


def validate_main(argv: list[str] | None = None, prog: str = 'fixture-cell validate') -> int:
    parser = argparse.ArgumentParser(prog=prog, description='Replay a bag through the node '
                                     'suite and check it against its sidecar ground truth.')
    parser.add_argument('bags', nargs='+', metavar='BAG')
    parser.add_argument('--config', help='fixture config (default: from the sidecar)')
    parser.add_argument('--tolerance', type=float, default=0.02,
                        help='allowed difference of event times [s] (default 0.02)')
    parser.add_argument('--plots', metavar='DIR', help='write the plots here')
    parser.add_argument('--mre-level', type=int, choices=range(6), metavar='0..5',
                        help='material-removal effects in the predictor (thesis Table 5.5; '
                        '5: with the FE workpiece compliance); default: cell_params.yaml')
    parser.add_argument('--verbose', action='store_true', help="show the nodes' log")
    args = parser.parse_args(argv)
    failed = 0
    for bag in args.bags:
        bag = pathlib.Path(bag)
        sidecar = find_sidecar(bag)
        if sidecar is None and args.config is None:
            print(f'{prog}: error: {bag}: no sidecar with the ground truth', file=sys.stderr)
            return 2
        try:
            result = replay(bag, args.config, log_level='info' if args.verbose else 'fatal',
                            mre_level=args.mre_level)
        except (OSError, ValueError) as exc:
            print(f'{prog}: error: {exc}', file=sys.stderr)
            return 2
        print(format_report(result))
        truth = load_sidecar(sidecar) if sidecar else {}
        problems = check(result, truth.get('ground_truth', truth), args.tolerance)
        if args.plots:
            write_plots(result, pathlib.Path(args.plots) / bag.name)
        if problems:
            failed += 1
            print(f'FAIL {bag.name}: ' + '; '.join(problems))
        else:
            print(f'PASS {bag.name}')
    return 1 if failed else 0


def scenario_bag(name: str) -> pathlib.Path:
    """The bag of a synthetic scenario: committed in bags/, else generated on demand into
    bags/generated/ with ``fixture-cell synth``."""
    for candidate in (ROOT / 'bags' / name, ROOT / 'bags' / 'generated' / name):
        if candidate.exists():
            return candidate
    from fixture_nodes.bag.synth import synth_main
    out = ROOT / 'bags' / 'generated'
    print(f'generating the {name!r} scenario bag into {out} (fixture-cell synth)')
    if synth_main(['--scenario', name, '--out', str(out)]) != 0:
        raise RuntimeError(f'fixture-cell synth --scenario {name} failed')
    return out / name


def demo_main(argv: list[str] | None = None, prog: str = 'fixture-cell demo') -> int:
    parser = argparse.ArgumentParser(
        prog=prog, description='The main job on recorded data: replay the Chapter 3 bag '
        'through the node suite, record the outputs, print the report, write the plots.')
    parser.add_argument('--scenario', default='ch3-first-pass',
                        help='synthetic scenario bag (default ch3-first-pass)')
    parser.add_argument('--bag', help='replay this bag instead (needs --config or a sidecar)')
    parser.add_argument('--config', help='fixture config for --bag without a sidecar')
    parser.add_argument('--out', default=str(ROOT / 'out' / 'demo'),
                        help='directory for the recorded outputs and the plots')
    parser.add_argument('--mre-level', type=int, choices=range(6), metavar='0..5',
                        help='material-removal effects in the predictor (thesis Table 5.5)')
    parser.add_argument('--verbose', action='store_true', help="show the nodes' log")
    args = parser.parse_args(argv)
    bag = pathlib.Path(args.bag) if args.bag else scenario_bag(args.scenario)
    out = pathlib.Path(args.out)
    result = replay(bag, args.config, out_dir=out / 'outputs',
                    log_level='info' if args.verbose else 'fatal', mre_level=args.mre_level)
    print(format_report(result))
    for path in write_plots(result, out):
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
    return 0
