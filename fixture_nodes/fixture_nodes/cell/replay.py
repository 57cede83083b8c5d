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

import dataclasses
import pathlib
import shutil
import tempfile
import time

import numpy as np
import rclpy
from rclpy.context import Context
from rclpy.signals import SignalHandlerOptions
from rosbags.rosbag2 import Reader

from fixture_nodes.analysis.replay_check import (
    outputs_from,
    ReplayOutputs,
    ReplayResult,
    summarise,
)
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.player import BagPlayer, DEFAULT_COALESCE
from fixture_nodes.bag.recorder import Recorder
from fixture_nodes.bag.sidecar import bag_config, find_sidecar, load_sidecar
from fixture_nodes.cell.offline import offline_outputs, run_offline
from fixture_nodes.cell.suite import Cell, MONITORING
from fixture_nodes.model import compliance
from fixture_nodes.model.config import load_config
from fixture_nodes.model.stream.inputs import stamp_ns
from fixture_nodes.resources import default_params
from fixture_nodes.ros import ERROR, LeanNode
from fixture_nodes.ros.graph import private_domain

OUTPUTS = ['/cell/workpiece/motion_batch', '/cell/accelerometer/predicted_batch',
           '/cell/contacts/margins', '/cell/fixture/state', '/cell/workpiece/mass_properties',
           '/cell/accelerometer/comparison', '/diagnostics', '/tf', '/tf_static',
           '/cell/markers', '/cell/workpiece/mesh', '/cell/clamps/setpoints',
           '/cell/clamps/cutting_coefficients']
WRENCH = '/cell/dynamometer/wrench_batch'
ACCEL = '/cell/accelerometer/accel_batch'
MOTION = '/cell/workpiece/motion_batch'
MARGINS = '/cell/contacts/margins'
# How far a fast player runs ahead of the nodes before it waits: at most INPUT_LEAD wrench
# batches published and not taken by the dynamics node (2 s of data coalesced), at most
# OUTPUT_LEAD motion batches or margins windows published and not taken or recorded.
# Every message in between waits in a subscriber's history until its executor takes it; a
# stream that fans out (ten margins windows per coalesced batch, each taken once per
# executor pass by the view and the recorder) would otherwise pile up the whole bag there.
# Counts, not times: a bag's log times need not be its data's stamps.
INPUT_LEAD = 20
OUTPUT_LEAD = 200


class ReplayError(RuntimeError):
    """A replay that cannot give a result; the message says why in one line."""


@dataclasses.dataclass(frozen=True)
class BagInputs:
    """What a bag holds for a replay: wrench samples and batches, data duration [s], first
    sample [ns], topics, and the measured acceleration per sample stamp [us]."""

    samples: int
    batches: int
    duration: float
    first: int | None
    topics: frozenset[str]
    measured: dict


def bag_inputs(bag: pathlib.Path) -> BagInputs:
    """Read the wrench and accelerometer topics of ``bag``; a bag that cannot be read
    whole is a ReplayError in one line naming the file, what was wrong and how far it is
    readable (a damaged bag is not replayed: its verdict would be about a part)."""
    from fixture_nodes.bag.player import BagError, DamagedMcap, open_bag
    store = fixture_typestore()
    samples = batches = 0
    first = last = None
    measured = {}
    try:
        reader = open_bag(bag)
    except BagError as exc:
        raise ReplayError(f'{str(exc).rstrip(".")}; no message readable: not replayed') \
            from None
    if isinstance(reader, DamagedMcap):
        span = ((reader.end_time or 0) - (reader.start_time or 0)) * 1e-9
        raise ReplayError(f'{reader.damage.split("; playing")[0]}; readable: the '
                          f'{reader.count} messages before the damage, up to bag time '
                          f'{span:.3f} s; not replayed')
    count, start, at, topic = 0, None, None, None
    try:
        topics = frozenset(c.topic for c in reader.connections)
        conns = [c for c in reader.connections if c.topic in (WRENCH, ACCEL)]
        # Every message is read (and these decoded): damage anywhere is found here.
        for conn, t_ns, raw in reader.messages():
            at, topic = t_ns, conn.topic
            start = t_ns if start is None else min(start, t_ns)
            if conn in conns:
                msg = store.deserialize_cdr(raw, conn.msgtype)
                t0 = stamp_ns(msg.header.stamp)
                if conn.topic == WRENCH:
                    n = len(msg.force_x)
                    samples += n
                    batches += 1
                    first = t0 if first is None else min(first, t0)
                    end = t0 + int(round(n * msg.sample_period * 1e9))
                    last = end if last is None else max(last, end)
                else:
                    a = np.column_stack((msg.accel_x, msg.accel_y, msg.accel_z))
                    for j, row in enumerate(a):
                        measured[int(round((t0 + j * msg.sample_period * 1e9) * 1e-3))] = row
            count += 1
    except Exception as exc:     # noqa: BLE001 - rosbags raises many kinds; one line
        where = '' if at is None else (f' (message {count + 1}, {topic} at bag time '
                                       f'{(at - start) * 1e-9:.3f} s)')
        reason = ' '.join(str(exc).split()).rstrip('.') or type(exc).__name__
        raise ReplayError(f'{bag}: cannot read the bag{where}: {type(exc).__name__}: '
                          f'{reason}; readable: the {count} messages before it; not '
                          f'replayed') from None
    finally:
        reader.close()
    duration = 0.0 if first is None else (last - first) * 1e-9
    return BagInputs(samples, batches, duration, first, topics, measured)


def replay_inputs(bag: str | pathlib.Path, config=None, mre_level: int | None = None):
    """(bag path, config path, mre level, FE refinement [m] or None) of a replay: the
    config and the predictor settings from the bag's sidecar unless given."""
    bag = pathlib.Path(bag)
    sidecar = find_sidecar(bag)
    if config is None:
        if sidecar is None:
            raise ReplayError(f'{bag}: no sidecar; give the fixture config')
        config = bag_config(bag)
    predictor = (load_sidecar(sidecar).get('predictor') or {}) if sidecar else {}
    if mre_level is None:
        # A bag whose truth has an elastic part says so: replay it at MRE5, with the FE
        # discretisation of the truth.
        mre_level = predictor.get('mre_level')
    refine = predictor.get('fe_refine_size') if mre_level == 5 else None
    return bag, pathlib.Path(config), mre_level, refine


def expected_streams(topics, geometry: bool) -> tuple[str, ...]:
    """The state streams an exact replay of a bag with ``topics`` waits for."""
    out = []
    if '/cell/tool/position' in topics:
        out.append('tool_position')
        if geometry and '/cell/tool/path' in topics:
            out.append('mass_properties')
    if '/cell/clamps/state' in topics:
        out.append('clamp_state')
    return tuple(out)


def replay(bag: str | pathlib.Path, config: str | pathlib.Path | None = None,
           out_dir: str | pathlib.Path | None = None, criterion: str | None = None,
           timeout: float = 600.0, stall: float = 20.0, progress=None,
           log_level: str = 'fatal', nodes=MONITORING, mre_level: int | None = None,
           rate: float | None = None, record_inputs: bool = True,
           keep: bool = False, mesh_period: float = 0.0, coalesce: float | None = None,
           executor: str = 'events') -> ReplayResult:
    """Replay ``bag`` through the node suite on a private ROS graph (its own domain id,
    discovery on this host only); see the module docstring.

    ``rate`` None plays as fast as the nodes take it (lossless), a number plays at that
    real-time factor with /clock. The nodes run exact (every batch waits for the state
    streams the bag has), so the outputs do not depend on the speed. The outputs are
    recorded to ``out_dir`` (MCAP, log time = data time; with ``record_inputs`` the bag's
    own topics too, so measured and predicted line up in one file). Raises ReplayError
    with the reason in one line when the nodes cannot start or stop giving outputs for
    ``stall`` [s]. ``keep`` returns the ReplayOutputs in ``result.outputs``.
    ``mesh_period`` [s]: the workpiece mesh every so often (0: none). ``coalesce`` [s]:
    the player merges consecutive stream batches up to that much data (None: 0.1 s when
    playing as fast as possible, 0: never; the outputs are the same samples, see
    :class:`~fixture_nodes.bag.player.Coalescer`); ``executor`` 'events' (rclpy's
    EventsExecutor: 1.4-1.9 x the SingleThreadedExecutor's speed through the whole suite;
    a cell with a guard condition, MRE5, takes the SingleThreadedExecutor) or 'single'
    (:func:`~fixture_nodes.cell.suite.make_executor`)."""
    bag, config, mre_level, refine = replay_inputs(bag, config, mre_level)
    cfg = load_config(config)
    info = bag_inputs(bag)
    if WRENCH not in info.topics:
        raise ReplayError(f'{bag}: no {WRENCH} topic: nothing to predict from')
    if info.batches == 0:
        raise ReplayError(f'{bag}: {WRENCH} has no messages')
    expected = expected_streams(info.topics, 'geometry' in nodes)
    overrides = {
        # Exact: every batch waits for the state streams of the bag. By default no
        # workpiece mesh (its booleans over a long path take seconds, in a worker thread).
        'dynamics': {'exact': True, 'expected_inputs': list(expected) or ['']},
        'stability': {'exact': True},
        'geometry': {'mesh_period': float(mesh_period)}}
    if criterion:
        overrides['stability']['criterion'] = criterion
    if mre_level is not None:
        overrides['dynamics']['mre_level'] = int(mre_level)
    if refine:
        overrides['dynamics']['fe_refine_size'] = float(refine)
    scratch = None
    if out_dir is None:
        scratch = tempfile.TemporaryDirectory(prefix='fixture-replay-')
        output_bag = pathlib.Path(scratch.name) / 'outputs'
    else:
        output_bag = pathlib.Path(out_dir)
        if output_bag.exists():
            shutil.rmtree(output_bag)
        output_bag.parent.mkdir(parents=True, exist_ok=True)
    try:
        with private_domain() as domain:
            wall = _run(bag, config, info, nodes, overrides, output_bag, domain, log_level,
                        rate, record_inputs, timeout, stall, progress,
                        coalesce=(DEFAULT_COALESCE if rate is None else 0.0)
                        if coalesce is None else coalesce, executor=executor)
        outputs = read_outputs(output_bag)
        outputs.notices.extend(wall[1])
        result = summarise(bag, cfg, outputs, info.measured, info.samples, info.duration,
                           info.first, wall[0], None if scratch else output_bag,
                           rejected_samples=wall[2])
        if keep:
            result.outputs = outputs
        return result
    finally:
        if scratch is not None:
            scratch.cleanup()


def _run(bag, config, info, nodes, overrides, output_bag, domain, log_level, rate,
         record_inputs, timeout, stall, progress, coalesce=0.0, executor='single'):
    """The replay on a private context; returns (wall time [s], rejections, rejected
    samples)."""
    context = Context()
    # No rclpy signal handlers: Ctrl-C is the caller's KeyboardInterrupt (a clean stop),
    # never a shutdown of some other context that leaves the replay running.
    rclpy.init(args=['--ros-args', '--params-file', str(default_params()), '--log-level',
                     log_level], context=context, domain_id=domain,
               signal_handler_options=SignalHandlerOptions.NO)
    cell = recorder = recorder_node = None
    try:
        cell = Cell(str(config), nodes, context=context, overrides=overrides,
                    executor=executor)
        dyn = cell.node('dynamics_node')
        stab = cell.node('stability_node')
        for node in (dyn, stab):
            if node.core is None:       # fail loudly: the node's own reason, one line
                raise ReplayError(f'{node.get_name()}: {node.diagnostics.message}')
        recorder_node = LeanNode('replay_recorder', context=context,
                                 start_parameter_services=False)
        recorder = Recorder(output_bag, OUTPUTS, node=recorder_node, discovery_period=0.1,
                            log_time='header', keep_all=True)
        cell.executor.add_node(recorder_node)
        recorder.start()
        cell.start()
        deadline = time.monotonic() + 30.0
        # Every output topic that a node of the cell publishes, subscribed by the recorder.
        published = {MOTION, MARGINS} | (
            {p.topic_name for node in cell.nodes for p in node.publishers} & set(OUTPUTS))
        while not (dyn.motion_pub.get_subscription_count() >= 1
                   and stab.pub.get_subscription_count() >= 1
                   and published <= recorder.counts.keys()):
            if time.monotonic() > deadline:
                raise ReplayError('the nodes and the recorder did not connect within 30 s')
            time.sleep(0.02)
        # Nothing new will appear (the nodes make their publishers when they are made): no
        # more graph queries every 0.1 s.
        recorder.stop_discovery()
        # The latched tool path first, so that the schedule exists before the positions.
        geo_node = next((n for n in cell.nodes if n.get_name() == 'geometry_node'), None)
        if '/cell/tool/path' in info.topics and geo_node is not None:
            # Every node that takes the path matched first: the latched path goes with its
            # publisher, and a subscription that matched after it would wait for nothing.
            takers = sum(sub.topic_name == '/cell/tool/path' for node in cell.nodes
                         for sub in node.subscriptions)
            player = BagPlayer(bag, topics=['/cell/tool/path'], fast=True, clock=False,
                               context=context, wait_for_subscribers=takers,
                               wait_timeout=30.0)
            try:
                player.play()
            finally:
                player.close()
            deadline = time.monotonic() + timeout
            while geo_node.tracker is None:
                _check_executor(cell)
                if geo_node.diagnostics.level == ERROR:
                    raise ReplayError(f'geometry_node: {geo_node.diagnostics.message}')
                if time.monotonic() > deadline:
                    raise ReplayError(f'geometry_node: no removal schedule within {timeout:g} s')
                time.sleep(0.05)
        # Only the topics that a node of the cell takes (the player waits for a subscriber).
        taken = {sub.topic_name for node in cell.nodes for sub in node.subscriptions}
        rest = sorted(t for t in info.topics - {'/cell/tool/path'} if t in taken)
        held: dict = {'since': 0.0, 'state': None}

        def hold(published: dict[str, int]) -> bool:
            """Fast playback waits while more than INPUT_LEAD wrench batches are published
            and not yet taken by the dynamics node, or more than OUTPUT_LEAD motion batches
            or margins windows are published and not yet taken or recorded downstream (and
            meanwhile the two nodes' input patience does not run out); a wait without
            progress for ``stall`` s is an error."""
            state = (dyn.received.get(WRENCH, 0), stab.received_motion,
                     recorder.counts.get(MOTION, 0), recorder.counts.get(MARGINS, 0))
            if (published.get(WRENCH, 0) - state[0] <= INPUT_LEAD
                    and dyn.published_motion - min(state[1], state[2]) <= OUTPUT_LEAD
                    and stab.published_windows - state[3] <= OUTPUT_LEAD):
                held['state'] = None
                return False
            _check_executor(cell)
            dyn.inputs_held()
            stab.inputs_held()
            now = time.monotonic()
            if state != held['state']:
                held['since'], held['state'] = now, state
            elif now - held['since'] > stall:
                raise _no_progress(dyn, stab, state[0], published.get(WRENCH, 0), state[2],
                                   state[3])
            return True

        player = BagPlayer(bag, topics=rest, fast=rate is None, rate=rate or 1.0,
                           wait_for_subscribers=1, wait_timeout=30.0, clock=rate is not None,
                           progress=progress, context=context, coalesce=coalesce, hold=hold)
        try:
            player.wait_for_matches()
            t0 = time.monotonic()           # replay time: from the first message published
            stats = player.play()
        finally:
            player.close()
        sent = stats.published.get(WRENCH, 0)
        _end_inputs(cell, dyn, stab, geo_node, stats.published, stall)
        # Until every batch has been taken and every output recorded; a pause of more than
        # `stall` seconds without progress is an error, not a wait for the timeout.
        deadline = time.monotonic() + timeout
        last, last_change = None, time.monotonic()
        while True:
            # Read before the counters: a callback that ran between would show in them.
            quiet = dyn.in_callback == 0 and stab.in_callback == 0
            state = (dyn.received.get(WRENCH, 0), dyn.published_motion,
                     recorder.counts.get(MOTION, 0),
                     stab.published_windows, recorder.counts.get(MARGINS, 0))
            done = (state[0] >= sent and dyn.core.pending == 0 and state[1] == state[2]
                    and stab.received_motion >= state[1] and stab.core.idle
                    and state[3] == state[4] and quiet)
            if done:
                break
            now = time.monotonic()
            if state != last or dyn.busy:       # an FE level being computed is progress
                last, last_change = state, now
            if recorder.error:
                raise ReplayError(recorder.error)
            _check_executor(cell)
            if now - last_change > stall or now > deadline:
                raise _no_progress(dyn, stab, state[0], sent, state[2], state[4])
            time.sleep(0.002)
        wall = time.monotonic() - t0
        _settle(cell, recorder)
        time.sleep(0.1)                      # diagnostics and the last comparisons
        if record_inputs:
            copy_inputs(bag, recorder)
        rejections = list(dyn.rejections)
        return wall, rejections, dyn.rejected_samples
    finally:
        # The executor first: the recorder's subscriptions are destroyed in this thread,
        # never under a spinning executor.
        if cell is not None:
            cell.stop()
        if recorder is not None:
            recorder.stop()
        if recorder_node is not None:
            recorder_node.destroy_node()
        rclpy.try_shutdown(context=context)


def _check_executor(cell: Cell) -> None:
    """A ReplayError when the cell's executor thread has ended with an error: its nodes
    take nothing more, and a wait on them would last until its timeout."""
    if cell.error is not None:
        raise ReplayError(f'the executor of the nodes stopped: {type(cell.error).__name__}: '
                          f'{cell.error}')


def _no_progress(dyn, stab, taken: int, sent: int, motion: int,
                 windows: int) -> ReplayError:
    """The replay stopped making progress: the counters (wrench batches taken of those
    sent, motion batches and margin windows recorded) and both nodes' last diagnostics."""
    return ReplayError(
        f'the replay stopped making progress ({taken} of {sent} wrench batches taken, '
        f'{motion} motion batches and {windows} of {stab.published_windows} margin windows '
        f'recorded); dynamics_node: {dyn.diagnostics.message}; stability_node: '
        f'{stab.diagnostics.message}')


def _wait(condition, seconds: float) -> bool:
    """Until ``condition()`` holds (True) or ``seconds`` pass (False)."""
    deadline = time.monotonic() + seconds
    while not condition():
        if time.monotonic() > deadline:
            return False
        time.sleep(0.002)
    return True


def _end_inputs(cell: Cell, dyn, stab, geo, published: dict[str, int], stall: float) -> None:
    """The bag has been played: once the dynamics node has taken every message the player
    published to it (and every mass property the geometry node made of the positions),
    tell it that the inputs have ended, then, once the stability node has taken all the
    motion, tell that one: their last batches and window go out at once, not after
    ``input_patience`` of wall time (the same outputs: what the patience would let go).
    Both run in the executor's thread. Nodes that do not get there within ``stall`` s are
    left to their patience (and the replay's own stall check)."""
    mass = dyn.topics['workpiece/mass_properties']

    def dynamics_has_all() -> bool:
        if geo is not None and geo.positions_taken < published.get(
                dyn.topics['tool/position'], 0):
            return False
        made = geo.rows_published if geo is not None else 0
        return not dyn.busy and all(
            dyn.received.get(topic, 0) >= published.get(topic, 0) + (made if topic == mass
                                                                     else 0)
            for topic in dyn.topics.values())

    if not _wait(dynamics_has_all, stall):
        return
    cell.executor.create_task(dyn.inputs_ended)
    if _wait(lambda: dyn.core.pending == 0 and dyn.in_callback == 0
             and stab.received_motion >= dyn.published_motion, stall):
        cell.executor.create_task(stab.inputs_ended)


def _settle(cell: Cell, recorder: Recorder, timeout: float = 60.0) -> None:
    """Until the view's last marker arrays and the planner's setpoints are recorded (at
    most ``timeout`` [s]: they are for looking at, the replay's result does not wait)."""
    names = {n.get_name(): n for n in cell.nodes}
    view, planner = names.get('view_node'), names.get('clamp_planner_node')
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        pending = False
        if view is not None and getattr(view, 'config', None) is not None:
            pending |= bool(view.waiting) or view.held or \
                recorder.counts.get('/cell/markers', 0) < view.published['markers']
        if planner is not None and getattr(planner, 'config', None) is not None:
            pending |= planner.planning or not planner._tasks.empty() or recorder.counts.get(
                '/cell/clamps/setpoints', 0) < planner.published_setpoints
        if not pending:
            return
        time.sleep(0.01)


def read_setpoints(output_bag: pathlib.Path, first: float = 0.0) -> list:
    """The clamp planner's /cell/clamps/setpoints of a replay's output bag: (data time [s]
    since ``first`` [s], ClampSetpoints) in order."""
    store = fixture_typestore()
    found = []
    with Reader(output_bag) as reader:
        conns = [c for c in reader.connections if c.topic == '/cell/clamps/setpoints']
        for conn, _, raw in reader.messages(connections=conns):
            msg = store.deserialize_cdr(raw, conn.msgtype)
            found.append((stamp_ns(msg.header.stamp) * 1e-9 - first, msg))
    return found


def copy_inputs(bag: pathlib.Path, recorder: Recorder) -> None:
    """Write the bag's own messages into the replay's output bag, at log time = their
    header stamp (data time), beside the outputs."""
    store = fixture_typestore()
    with Reader(bag) as reader:
        for conn, t_ns, raw in reader.messages():
            log = t_ns
            first = store.fielddefs.get(conn.msgtype, ((), [('', (None, ''))]))[1][0][1]
            if getattr(first[0], 'name', '') == 'NAME' and first[1] == 'std_msgs/msg/Header':
                order = 'little' if raw[1] == 1 else 'big'
                log = (int.from_bytes(raw[4:8], order, signed=True) * 1_000_000_000
                       + int.from_bytes(raw[8:12], order)) or t_ns
            recorder.write_raw(conn.topic, conn.msgtype, bytes(raw), log,
                               getattr(conn.ext, 'offered_qos_profiles', []))


def read_outputs(bag: pathlib.Path) -> ReplayOutputs:
    """The suite's outputs recorded in ``bag``, in data-time order."""
    store = fixture_typestore()
    motion, predicted, windows, states = [], {}, [], []
    with Reader(bag) as reader:
        conns = [c for c in reader.connections if c.topic in (
            '/cell/workpiece/motion_batch', '/cell/accelerometer/predicted_batch',
            '/cell/contacts/margins', '/cell/fixture/state')]
        for conn, _, raw in reader.messages(connections=conns):
            msg = store.deserialize_cdr(raw, conn.msgtype)
            stamp = stamp_ns(msg.header.stamp)
            if conn.topic == '/cell/workpiece/motion_batch':
                motion.append((stamp, float(msg.sample_period), np.column_stack(
                    (msg.dx, msg.dy, msg.dz, msg.rx, msg.ry, msg.rz))))
            elif conn.topic == '/cell/accelerometer/predicted_batch':
                predicted[stamp] = np.column_stack((msg.accel_x, msg.accel_y, msg.accel_z))
            elif conn.topic == '/cell/contacts/margins':
                windows.append((stamp_ns(msg.window_start), stamp, np.asarray(msg.liftoff),
                                np.asarray(msg.slip), np.asarray(msg.status)))
            else:
                states.append((stamp, np.asarray(msg.natural_frequencies)))
    return outputs_from(motion, predicted, windows, states)


def replay_offline(bag: str | pathlib.Path, config=None, criterion: str | None = None,
                   mre_level: int | None = None, keep: bool = False) -> ReplayResult:
    """The same as :func:`replay`, through the stream cores directly (no ROS): at least
    100x real time; the outputs equal the ROS replay's."""
    bag, config, mre_level, refine = replay_inputs(bag, config, mre_level)
    cfg = load_config(config)
    info = bag_inputs(bag)
    if WRENCH not in info.topics or info.batches == 0:
        raise ReplayError(f'{bag}: no {WRENCH} messages: nothing to predict from')
    out = run_offline(bag, cfg, criterion=criterion,
                      mre_level=4 if mre_level is None else int(mre_level),
                      fe_options=compliance.FEOptions(patch_radius=0.005,
                                                      refine_size=refine or None))
    outputs = offline_outputs(out)
    result = summarise(bag, cfg, outputs, info.measured, info.samples, info.duration,
                       info.first, out.wall_time, None, rejected_samples=out.rejected_samples)
    if keep:
        result.outputs = outputs
    return result
