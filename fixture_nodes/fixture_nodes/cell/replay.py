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

import pathlib
import shutil
import tempfile
import time

import rclpy
from rclpy.context import Context
from rosbags.rosbag2 import Reader

from fixture_msgs.msg import AccelBatch, ContactMargins, WorkpieceMotionBatch
from fixture_nodes.analysis.replay_check import _summarise, ReplayResult
from fixture_nodes.bag.player import BagPlayer
from fixture_nodes.bag.recorder import Recorder
from fixture_nodes.bag.sidecar import find_sidecar, load_sidecar, resolve_config
from fixture_nodes.cell.suite import Cell, MONITORING
from fixture_nodes.model.config import load_config
from fixture_nodes.resources import default_params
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
