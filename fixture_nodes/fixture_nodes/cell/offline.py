"""Offline replay: a bag through the stream cores directly, without ROS.

The same computation the nodes do (:mod:`fixture_nodes.model.stream`), on the bag's
messages read with rosbags in their recorded order: the geometry stream turns tool
positions into mass properties, the dynamics stream turns the wrench and the states into
motion, predicted acceleration and fixture states, the stability stream turns those into
margin windows. Since every output follows the data's stamps, the result equals the ROS
replay's at any speed (``fixture-cell validate --offline``; tested on every committed bag).
"""

from __future__ import annotations

import dataclasses
import math
import pathlib
import time

from rosbags.rosbag2 import Reader

from fixture_nodes.analysis.replay_check import outputs_from
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.model import compliance
from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.machining.geometry import cached_schedule
from fixture_nodes.model.mechanics.system import MassState
from fixture_nodes.model.stream import inputs
from fixture_nodes.model.stream.dynamics import DynamicsStream, MotionOutput, StateOutput
from fixture_nodes.model.stream.geometry import GeometryStream, mass_input
from fixture_nodes.model.stream.stability import (
    criteria_builder,
    FixtureStateData,
    MarginWindow,
    StabilityStream,
)

TOPICS = {
    'wrench_batch': '/cell/dynamometer/wrench_batch',
    'wrench': '/cell/dynamometer/wrench',
    'accel': '/cell/accelerometer/accel_batch',
    'position': '/cell/tool/position',
    'clamps': '/cell/clamps/state',
    'path': '/cell/tool/path',
}


@dataclasses.dataclass
class StreamOutputs:
    """What the suite computed from a bag, in data time (ROS replay or offline)."""

    motion: list[MotionOutput]
    states: list[StateOutput] | list
    windows: list[MarginWindow]
    notices: list
    wall_time: float = 0.0
    rejected_samples: int = 0


def run_offline(bag: str | pathlib.Path, config: FixtureConfig, *,
                criterion: str | None = None, window: float = 0.01,
                damping_ratio: float | None = None, mre_level: int = 4,
                max_distance: float = 0.005, heartbeat: float = 0.05,
                increment: float | None = None, facet_tolerance: float = 5e-5,
                cache_dir=None, fe_options=None, fe_every_passes: int = 0,
                fe_fraction_step: float = 0.1) -> StreamOutputs:
    """Replay ``bag`` through the stream cores (see the module docstring). The keyword
    defaults are the nodes' parameter defaults; MRE5 computes the FE compliance of the
    uncut part and of the part along the tool path, as the dynamics node does."""
    if fe_options is None:
        fe_options = compliance.FEOptions(patch_radius=0.005)
    t0 = time.perf_counter()
    store = fixture_typestore()
    expected = []
    reader = Reader(pathlib.Path(bag))
    reader.open()       # once: parsing the metadata costs more than a second's data
    topics = {c.topic for c in reader.connections}
    if TOPICS['position'] in topics:
        expected.append('tool_position')
    if TOPICS['clamps'] in topics:
        expected.append('clamp_state')
    if TOPICS['path'] in topics and TOPICS['position'] in topics:
        expected.append('mass_properties')
    fe = None                   # MRE5: the FE compliance, as the dynamics node computes it
    initial = MassState.initial(config)
    if mre_level == 5:
        fe = {'levels': compliance.initial_compliance(config, fe_options)}

    def stiffness(state):
        if fe is None:
            return math.inf
        return fe['levels'].at_fraction(1.0 - state.mass / initial.mass)

    dyn = DynamicsStream(config, damping_ratio=damping_ratio, mre_level=mre_level, exact=True,
                         expected=tuple(expected), workpiece_stiffness=stiffness)
    stab = StabilityStream(len(config.elements),
                           criteria_builder(config, criterion or config.model.criterion),
                           window=window, exact=True)
    geo: GeometryStream | None = None
    pending_positions: list = []
    out = StreamOutputs([], [], [], [])
    clamp_names = [e.name for e in config.clamps]

    def feed(outputs):
        for o in outputs:
            if isinstance(o, StateOutput):
                out.states.append(o)
                stab.add_state(o.stamp, FixtureStateData.of_model(o.model))
            else:
                out.motion.append(o)
                stab.add_motion(inputs.Samples(o.stamp, o.period, o.motion), o.state_stamp)
        out.windows.extend(stab.poll())

    def position(stamp, tip):
        rows, _ = geo.add_position(stamp, tip)
        for r in rows:
            dyn.add_mass(r.stamp, mass_input(geo.schedule, r.row, r.engagement))
        dyn.add_position(stamp, tip)

    count: dict[str, int] = {}
    try:
        for conn, _, raw in reader.messages():
            topic = conn.topic
            if topic not in TOPICS.values() or topic == TOPICS['accel']:
                continue
            msg = store.deserialize_cdr(raw, conn.msgtype)
            count[topic] = count.get(topic, 0) + 1
            try:
                if topic == TOPICS['wrench_batch']:
                    dyn.add_wrench(inputs.wrench_batch(msg, config))
                elif topic == TOPICS['wrench']:
                    stamp, values = inputs.single_wrench(msg, config)
                    dyn.add_single(stamp, values, None)
                elif topic == TOPICS['position']:
                    stamp, tip = inputs.tool_position(msg)
                    if geo is None and 'mass_properties' in expected:
                        pending_positions.append((stamp, tip))   # the path comes first
                        continue
                    if geo is not None:
                        position(stamp, tip)
                    else:
                        dyn.add_position(stamp, tip)
                elif topic == TOPICS['clamps']:
                    dyn.add_clamps(*inputs.clamp_state(msg, clamp_names))
                elif topic == TOPICS['path']:
                    path = inputs.tool_path(msg)
                    if fe is not None:
                        fe['levels'] = compliance.compliance_for_path(
                            config, path, fe_every_passes or None, fe_fraction_step or None,
                            fe_options)
                        dyn.compliance_changed()
                    schedule, _ = cached_schedule(config, path, increment, facet_tolerance,
                                                  cache_dir)
                    geo = GeometryStream(schedule, path.tool.diameter, max_distance,
                                         heartbeat)
                    for stamp, tip in pending_positions:
                        position(stamp, tip)
                    pending_positions.clear()
            except inputs.InputError as exc:
                # The line of the ROS replay (dynamics_node), the count being the bag's.
                header = getattr(msg, 'header', None)
                stamped = '' if header is None else \
                    f' (stamped {header.stamp.sec}.{header.stamp.nanosec:09d} s)'
                out.notices.append(f'{topic} message {count[topic]}{stamped} rejected: {exc}')
                if topic == TOPICS['wrench_batch']:
                    out.rejected_samples += len(msg.force_x)
                continue
            if dyn.pending >= 40:       # larger runs: fewer, longer numpy calls
                feed(dyn.poll())
    finally:
        reader.close()
    feed(dyn.poll(flush=True))
    out.windows.extend(stab.poll(flush=True))
    out.notices.extend(n.text for n in dyn.take_notices() + stab.take_notices()
                       if n.key in ('wrench_rejected',))
    out.rejected_samples += dyn.rejected_samples
    out.wall_time = time.perf_counter() - t0
    return out


def offline_outputs(out: StreamOutputs):
    """The ReplayOutputs of an offline run (the same arrays a ROS replay records)."""
    motion = [(m.stamp, m.period, m.motion) for m in out.motion]
    predicted = {m.stamp: m.accelerometer for m in out.motion if m.accelerometer is not None}
    windows = [(w.start, w.end, w.liftoff, w.slip, w.status) for w in out.windows]
    states = [(s.stamp, s.model.natural_frequencies) for s in out.states]
    outputs = outputs_from(motion, predicted, windows, states)
    outputs.notices.extend(out.notices)
    return outputs
