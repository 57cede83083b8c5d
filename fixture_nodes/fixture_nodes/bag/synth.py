"""Synthetic bags: simulate the TRUTH of a scenario and write the cell's input topics.

``fixture-cell synth --scenario NAME`` takes a fixture config and an operation, runs the
nonlinear truth model (:mod:`fixture_nodes.model.truth`: unilateral Hertz contacts,
stick-slip friction, hydraulic clamps, modal damping) on the mechanistic milling force
with runout, and writes a rosbag2 MCAP bag with the contract INPUT topics:

| topic | type | rate |
|---|---|---|
| ``/cell/dynamometer/wrench_batch`` | fixture_msgs/WrenchBatch | 10 kHz, batches of 100 |
| ``/cell/accelerometer/accel_batch`` | fixture_msgs/AccelBatch | 10 kHz, batches of 100 |
| ``/cell/tool/position`` | geometry_msgs/PointStamped | 250 Hz, frame ``fixture`` |
| ``/cell/clamps/state`` | fixture_msgs/ClampState | 10 Hz |
| ``/cell/tool/path`` | fixture_msgs/ToolPath | once at the start, transient local |

and, next to the bag directory, ``<bag>.yaml`` stating the scenario and its ground truth
(first lift-off and macro-slip of every contact, from the truth model).

Timeline of a bag (t = 0 at its first sample): ``lead_in`` of tool travel in air, then
the tool enters the part and the cutting force grows linearly over the time the feed
needs for one tool radius (entry), then steady cutting. Header stamps are the bag time;
batches are stamped at their first sample. The wrench is the force of the tool on the
workpiece and its torque about the machining point M (eq. 3.9's Gamma), in the
dynamometer frame; the acceleration is eq. 5.1 at the accelerometer (no gravity, as a
piezoelectric sensor), in its frame."""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
import math
import pathlib
import shutil
import zlib

from builtin_interfaces.msg import Time
from geometry_msgs.msg import PointStamped
import numpy as np
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import StoragePlugin, Writer
import yaml

from fixture_msgs.msg import AccelBatch, ClampState, WrenchBatch
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.recorder import bag_qos
from fixture_nodes.bag.scenarios import ClampRamp, Scenario, SCENARIOS  # noqa: F401 (API)
from fixture_nodes.model import compliance
from fixture_nodes.model.config import BoxShape, FixtureConfig, load_config
from fixture_nodes.model.config import load as config_load
from fixture_nodes.model.frames import static_frames
from fixture_nodes.model.machining import geometry
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.machining.toolpath import slot_milling, step_milling, ToolPath
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import MassState
from fixture_nodes.model.truth import TruthModel, TruthResult, TruthSettings
from fixture_nodes.resources import config_dir
from fixture_nodes.ros import FIXTURE_FRAME, LATCHED, STREAM, toolpath_to_msg
from fixture_nodes.ros.markers import tf_message

SCHEMA = 'fixture-cell/synth/1'


SAMPLE_RATE = 10_000.0          # [Hz] dynamometer and accelerometer


BATCH = 100                     # samples per WrenchBatch / AccelBatch


POSITION_RATE = 250.0           # [Hz] tool position


CLAMP_RATE = 10.0               # [Hz] clamp state (default; a scenario may set its own)


START_NS = 1_700_000_000_000_000_000   # bag start stamp [ns since the epoch] (2023-11-14)


LEAD_IN = 0.05                  # [s] tool in air before it touches the part


RUNOUT = 15.0e-6                # [m] radial runout of the tool axis in the truth


RUNOUT_ANGLE = 0.3              # [rad] its direction relative to flute 0


FORCE_NOISE = 0.01              # Gaussian sigma / peak |F| (and |Gamma|)


ACCEL_NOISE = 0.01              # Gaussian sigma / peak |a|


ACCEL_BIAS = 0.005              # sigma of the constant bias per axis / peak |a|


# Step milling of Ch. 3 (Section 3.6.1): 254 mm wide in 20 passes of 12.7 mm, 150 mm deep in
# levels of the axial depth; the Ch. 6 slot is cut at x = 0 (between the top clamps).
STEP_WIDTH, STEP_DEPTH, STEPOVER = 0.254, 0.150, 0.0127   # [m]


SLOT_X = 0.0                                              # [m]

TOPIC_WRENCH = '/cell/dynamometer/wrench_batch'
TOPIC_ACCEL = '/cell/accelerometer/accel_batch'
TOPIC_POSITION = '/cell/tool/position'
TOPIC_CLAMPS = '/cell/clamps/state'
TOPIC_PATH = '/cell/tool/path'
TOPIC_TF_STATIC = '/tf_static'


class SynthError(Exception):
    """A scenario that cannot be generated; ``code`` is the exit status (1 or 2)."""

    def __init__(self, message: str, code: int = 1):
        super().__init__(message)
        self.code = code


TRUTH_FE = compliance.FEOptions(refine_size=0.005 / 6)   # finer than the predictor's /4


@dataclasses.dataclass
class SynthRun:
    """Everything a scenario produced: the truth, the sensor streams and the metadata."""

    scenario: Scenario
    config: FixtureConfig
    duration: float
    seed: int
    truth_model: TruthModel
    truth: TruthResult
    toolpath: ToolPath
    position_time: np.ndarray          # (P,) [s] since the bag start
    positions: np.ndarray              # (P, 3) tool tip [m]
    clamp_time: np.ndarray             # (K,) [s]
    clamp_values: np.ndarray           # (K, C) [N]
    wrench: np.ndarray                 # (N, 6) force [N], torque [N m], dynamometer frame
    accel: np.ndarray                  # (N, 3) [m/s^2] accelerometer frame
    noise: dict
    operation: dict
    mass: MassState


def _stamp(ns: int) -> Time:
    return Time(sec=int(ns // 1_000_000_000), nanosec=int(ns % 1_000_000_000))


def _cut_segment(path: ToolPath, pass_index: int) -> int:
    """Index of the waypoint that ends the cutting move of ``pass_index``."""
    hits = np.flatnonzero(path.cutting & (path.pass_index == pass_index))
    if hits.size == 0:
        raise SynthError(f'the tool path has no cutting move in pass {pass_index}')
    return int(hits[0])


@dataclasses.dataclass(frozen=True)
class _Timeline:
    """The cutting move of the window: tool tip p(t) = start + s(t) u along the move."""

    start: np.ndarray        # [m] tool tip at the bag start
    direction: np.ndarray    # unit vector of the feed
    entry: float             # [s] bag time the tool touches the part (= lead-in)
    entry_duration: float    # [s] one tool radius at the initial feed rate
    feed_rates: tuple[float, float]   # [m/s] before and after the feed step
    step_time: float         # [s] inf without a feed step

    def travel(self, t: np.ndarray) -> np.ndarray:
        """s(t) [m] along the move since the bag start."""
        t = np.asarray(t, dtype=float)
        v0, v1 = self.feed_rates
        return v0 * np.minimum(t, self.step_time) + v1 * np.maximum(t - self.step_time, 0.0)

    def tip(self, t: np.ndarray) -> np.ndarray:
        return self.start + np.outer(self.travel(t), self.direction)

    def engagement(self, t: np.ndarray) -> np.ndarray:
        """Fraction of the full cutting force: grows linearly with the tool's travel into
        the part over one tool radius (the entry)."""
        depth = self.travel(t) - self.travel(self.entry)
        return np.clip(depth / (self.feed_rates[0] * self.entry_duration), 0.0, 1.0)


def _feed_rate(condition: MillingCondition) -> float:
    return condition.feed_per_tooth * condition.tool.flutes * condition.spindle_speed / (
        2.0 * math.pi)


def run_scenario(scenario: Scenario, duration: float | None = None, seed: int = 0,
                 settings: TruthSettings | None = None) -> SynthRun:
    """Simulate ``scenario`` for ``duration`` [s] (default: the scenario's) and make the
    sensor streams; raises SynthError when the truth does not show what the scenario
    names."""
    duration = scenario.duration if duration is None else float(duration)
    if not duration >= scenario.min_duration:
        raise SynthError(f'scenario {scenario.name}: --duration {duration:g} s is too short '
                         f'(at least {scenario.min_duration:g} s shows what it is about)', 2)
    samples = int(round(duration * SAMPLE_RATE / BATCH)) * BATCH
    if abs(samples / SAMPLE_RATE - duration) > 1e-9:
        raise SynthError(f'--duration must be a multiple of {BATCH / SAMPLE_RATE:g} s '
                         f'(whole batches), got {duration:g}', 2)
    settings = settings or TruthSettings(clamp_model=scenario.clamp_model)
    config = load_config(config_dir() / scenario.config)
    op = config.operation
    if op is None or not isinstance(config.workpiece.shape, BoxShape):
        raise SynthError(f'{scenario.config}: needs an operation section and a box workpiece')

    # Tool path of the operation at the scenario's (initial) feed.
    overrides = dict(feed_per_tooth=scenario.feed_per_tooth, axial_depth=scenario.axial_depth,
                     spindle_speed=(scenario.spindle_rpm * math.pi / 30.0
                                    if scenario.spindle_rpm else None))
    program = _program(scenario, config) if scenario.path == 'program' else None
    if program is not None:
        # The program's tool, and the spindle speed and feed of the pass's first cut.
        try:
            cut = program.pass_cut(scenario.pass_index, first=True)
        except ValueError as exc:
            raise SynthError(str(exc), 2) from None
        if abs(cut.direction[2]) > 1e-9:
            raise SynthError(f'{program.source}: pass {scenario.pass_index} starts cutting '
                             f'along the tool axis (line {program.line[cut.move]}): the '
                             'synthetic window needs a cut across it that enters the part '
                             'from outside (air, entry, steady cut); choose another --pass', 2)
        tool = program.toolpath.tool
        speed = overrides['spindle_speed'] or cut.spindle_speed
        overrides.update(tool=tool, spindle_speed=speed, feed_per_tooth=(
            overrides['feed_per_tooth']
            or cut.feed_rate * 2.0 * math.pi / (tool.flutes * speed)))
    try:
        base = MillingCondition.from_operation(op, **overrides)
    except ValueError as exc:
        raise SynthError(f'{scenario.config}: {exc}') from None
    feed0 = _feed_rate(base)
    if program is not None:
        full = program.toolpath
    elif scenario.path == 'step':
        full = step_milling(config, STEP_WIDTH, STEP_DEPTH, STEPOVER, base.axial_depth,
                            feed_rate=feed0)
    else:
        full = slot_milling(config, SLOT_X, base.axial_depth, base.axial_depth, feed_rate=feed0)
        # A full-width slot: the whole half circle is engaged, whatever the config's
        # operation says (its radial depth is that of the thesis's later passes).
        base = dataclasses.replace(base, radial_depth=base.tool.diameter)
    end = _cut_segment(full, scenario.pass_index)
    a_pt, b_pt = full.points[end - 1], full.points[end]
    direction = (b_pt - a_pt) / np.linalg.norm(b_pt - a_pt)
    condition = dataclasses.replace(base, feed_direction=direction, runout=RUNOUT,
                                    runout_angle=RUNOUT_ANGLE)
    radius = condition.tool.diameter / 2.0
    shape = config.workpiece.shape
    corners = shape.center + shape.size / 2.0 * np.array(
        [[i, j, k] for i in (-1, 1) for j in (-1, 1) for k in (-1, 1)])
    extent = corners @ direction
    s_contact = extent.min() - a_pt @ direction - radius     # tool front touches the part
    s_exit = extent.max() - a_pt @ direction - radius        # tool front leaves it
    if program is not None and s_contact < 0.0:
        raise SynthError(f'{program.source}: pass {scenario.pass_index} '
                         f'starts cutting inside the part (line {program.line[end]}): the '
                         'synthetic window needs a cut that enters the part from outside '
                         '(air, entry, steady cut); choose another --pass', 2)
    lead_in = min(LEAD_IN, max(s_contact, 0.0) / feed0)     # the move starts in air
    s_start = s_contact - feed0 * lead_in
    step_time, feed1 = scenario.feed_step or (math.inf, condition.feed_per_tooth)
    late = dataclasses.replace(condition, feed_per_tooth=feed1)
    timeline = _Timeline(a_pt + s_start * direction, direction, lead_in, radius / feed0,
                         (feed0, _feed_rate(late)), step_time)
    if s_start + timeline.travel(duration) > s_exit:
        raise SynthError(f'scenario {scenario.name}: {duration:g} s is longer than the pass '
                         f'(the tool leaves the part after '
                         f'{_time_for(timeline, s_exit - s_start):.2f} s)', 2)
    path_time0 = float(full.time_from_start[end - 1]) + s_start / feed0
    toolpath = _truncated_path(full, end, scenario.whole_operation,
                               timeline.tip(np.array([duration]))[0])

    # Mass state and clamp forces.
    if scenario.mass_from_schedule:
        mass = _mass_at(config, full, end - 1)
    else:
        mass = MassState.initial(config)
    clamps = [e.name for e in config.clamps]
    if scenario.clamp_forces is not None:
        forces0 = np.asarray(scenario.clamp_forces, dtype=float)
    elif scenario.pass_index in op.clamp_forces_by_pass:
        forces0 = np.asarray(op.clamp_forces_by_pass[scenario.pass_index], dtype=float)
    else:
        forces0 = np.array([e.force for e in config.clamps], dtype=float)
    clamp_fn = _clamp_schedule(scenario.ramps, clamps, forces0)

    try:
        k_w = math.inf
        if scenario.workpiece_compliance:
            solid = (geometry.build_schedule(config, full, check_fixture=False,
                                             solids_at=frozenset([end - 1]))[1][end - 1]
                     if scenario.mass_from_schedule else geometry.initial_solid(config))
            k_w = compliance.workpiece_compliance(config, solid, TRUTH_FE).stiffness
        model = TruthModel(config, forces0, mass, friction=scenario.friction,
                           settings=settings, workpiece_stiffness=k_w)
    except StaticModelError as exc:
        raise SynthError(f'scenario {scenario.name}: {exc}') from None
    offset = condition.machining_point_offset()

    def wrench(times: np.ndarray):
        force, torque = milling_forces(condition, times)
        if scenario.feed_step is not None and np.any(times >= step_time):
            f1, g1 = milling_forces(late, times)
            after = (times >= step_time)[:, None]
            force, torque = np.where(after, f1, force), np.where(after, g1, torque)
        scale = timeline.engagement(times)[:, None]
        return force * scale, torque * scale, timeline.tip(times) + offset

    truth = model.simulate(1.0 / SAMPLE_RATE, samples, wrench,
                           clamp_fn if scenario.ramps else None)
    _check(scenario, truth)

    # Sensors.
    key = scenario.noise_key or scenario.name
    rng = np.random.default_rng([seed, zlib.crc32(key.encode())])
    dyn = config.sensors['dynamometer'].rotation
    f_peak = float(np.abs(truth.force).max())
    g_peak = float(np.abs(truth.torque).max())
    wrench_s = np.hstack((truth.force @ dyn, truth.torque @ dyn))    # R^T v, row-wise
    sigma_f, sigma_g = FORCE_NOISE * f_peak, FORCE_NOISE * g_peak
    wrench_s[:, :3] += rng.normal(0.0, sigma_f, (samples, 3)) if sigma_f > 0 else 0.0
    wrench_s[:, 3:] += rng.normal(0.0, sigma_g, (samples, 3)) if sigma_g > 0 else 0.0
    acc_mount = config.sensors.get('accelerometer')
    if acc_mount is None:
        raise SynthError(f'{scenario.config}: sensors.accelerometer is missing')
    acc = dynamics.accelerometer_acceleration(acc_mount.position, mass.center_of_mass,
                                              truth.velocity, truth.acceleration)
    acc = acc @ acc_mount.rotation
    a_peak = float(np.linalg.norm(acc, axis=1).max())
    sigma_a = ACCEL_NOISE * a_peak
    bias = rng.normal(0.0, ACCEL_BIAS * a_peak, 3) if a_peak > 0 else np.zeros(3)
    acc = acc + bias + (rng.normal(0.0, sigma_a, acc.shape) if sigma_a > 0 else 0.0)

    position_time = np.arange(int(round(duration * POSITION_RATE))) / POSITION_RATE
    rate = scenario.clamp_rate
    clamp_time = np.arange(int(round(duration * rate))) / rate
    noise = {'force_sigma_N': sigma_f, 'torque_sigma_N_m': sigma_g,
             'force_sigma_of_peak': FORCE_NOISE, 'accel_sigma_m_s2': sigma_a,
             'accel_sigma_of_peak': ACCEL_NOISE, 'accel_bias_m_s2': bias.tolist(),
             'tool_position': 'none', 'clamp_state': 'none'}
    operation = {
        'path': scenario.path, 'pass_index': scenario.pass_index,
        **({} if program is None else {
            'program': scenario.program, 'tools': scenario.tools,
            'program_line': int(program.line[end]),
            'work_offset_m': program.work_offset.tolist(),
            'work_offset_source': program.work_offset_source}),
        'tool': dataclasses.asdict(condition.tool),
        'spindle_speed_rad_s': condition.spindle_speed,
        'spindle_speed_rpm': condition.spindle_speed * 30.0 / math.pi,
        'feed_per_tooth_m': condition.feed_per_tooth, 'feed_rate_m_s': feed0,
        'feed_step': (None if scenario.feed_step is None else
                      {'time_s': step_time, 'feed_per_tooth_m': feed1,
                       'feed_rate_m_s': timeline.feed_rates[1]}),
        'radial_depth_m': condition.radial_depth, 'axial_depth_m': condition.axial_depth,
        'milling_mode': condition.milling_mode, 'feed_direction': direction.tolist(),
        'coefficients': condition.coefficients.source,
        'runout_m': condition.runout, 'runout_angle_rad': condition.runout_angle,
        'machining_point_offset_m': offset.tolist(),
        'tool_tip_at_start_m': timeline.start.tolist(),
        'lead_in_s': lead_in, 'entry_s': timeline.entry_duration,
        'full_engagement_from_s': lead_in + timeline.entry_duration,
        'path_time_at_bag_start_s': path_time0,
        'torque_reference': 'machining point M = tool tip + machining_point_offset_m',
    }
    return SynthRun(scenario, config, duration, seed, model, truth, toolpath, position_time,
                    timeline.tip(position_time), clamp_time, clamp_fn(clamp_time), wrench_s,
                    acc, noise, operation, mass)


def _program(scenario: Scenario, config: FixtureConfig):
    """The NC program of a 'program' scenario (model.machining.gcode); SynthError (exit 2)
    naming the line and the reason when it is refused."""
    from fixture_nodes.model.machining.gcode import CHORD_TOLERANCE, GCodeError, read_program
    from fixture_nodes.model.machining.tooltable import load_tool_table, ToolTableError
    if scenario.program is None:
        raise SynthError(f'scenario {scenario.name}: no NC program', 2)
    try:
        tools = load_tool_table(scenario.tools) if scenario.tools else None
        offset = (np.asarray(scenario.work_offset, dtype=float)
                  if scenario.work_offset is not None else None)
        return read_program(scenario.program, tools, config, offset,
                            scenario.chord_tolerance or CHORD_TOLERANCE)
    except (GCodeError, ToolTableError) as exc:
        raise SynthError(str(exc), 2) from None


def _time_for(timeline: _Timeline, distance: float) -> float:
    v0, v1 = timeline.feed_rates
    if distance <= v0 * timeline.step_time:
        return distance / v0
    return timeline.step_time + (distance - v0 * timeline.step_time) / v1


def _truncated_path(full: ToolPath, end: int, whole: bool, last: np.ndarray) -> ToolPath:
    """The path up to the window's last tool position: from the operation start, or from
    the waypoint before the pass; the cutting move ends at ``last``, planned (as every
    waypoint) at the nominal feed rate."""
    first = 0
    if not whole:
        first = int(np.flatnonzero(full.pass_index == full.pass_index[end])[0]) - 1
        first = max(first, 0)
    keep = slice(first, end + 1)
    t = full.time_from_start[keep].copy()
    a, b = full.points[end - 1], full.points[end]
    t[-1] = t[-2] + np.linalg.norm(last - a) / np.linalg.norm(b - a) * (t[-1] - t[-2])
    t -= t[0]
    pts = full.points[keep].copy()
    pts[-1] = last
    return ToolPath(full.operation_id, full.tool, full.spindle_speed, full.feed_rate,
                    pts[:, 0], pts[:, 1], pts[:, 2], t, full.pass_index[keep].copy(),
                    full.cutting[keep].copy())


def _mass_at(config: FixtureConfig, full: ToolPath, row: int) -> MassState:
    """Mass properties after the path up to waypoint ``row`` (one increment per move)."""
    from fixture_nodes.model.machining.geometry import build_schedule
    keep = slice(0, row + 1)
    part = ToolPath(full.operation_id, full.tool, full.spindle_speed, full.feed_rate,
                    full.x[keep], full.y[keep], full.z[keep], full.time_from_start[keep],
                    full.pass_index[keep], full.cutting[keep])
    schedule = build_schedule(config, part, increment=1.0, check_fixture=False)
    return MassState.from_schedule(schedule, len(schedule) - 1)


def _clamp_schedule(ramps: tuple[ClampRamp, ...], names: list[str],
                    forces: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
    """(times) -> (k, C) clamp normal forces [N]: each ramp takes its clamp linearly from
    its initial force to the ramp's between the ramp's two times."""
    index = []
    for ramp in ramps:
        if ramp.clamp not in names:
            raise SynthError(f'clamp ramp: no clamp {ramp.clamp!r} (clamps: {", ".join(names)})')
        index.append(names.index(ramp.clamp))

    def schedule(times: np.ndarray) -> np.ndarray:
        times = np.atleast_1d(np.asarray(times, dtype=float))
        out = np.tile(forces, (times.size, 1))
        for ramp, i in zip(ramps, index, strict=True):
            w = np.clip((times - ramp.start) / (ramp.end - ramp.start), 0.0, 1.0)
            out[:, i] = forces[i] + (ramp.force - forces[i]) * w
        return out
    return schedule


def _check(scenario: Scenario, truth: TruthResult) -> None:
    """Refuse a scenario whose truth does not show what its name says."""
    kind, contact = scenario.expect
    if kind is None:
        return
    got = ', '.join(f'{e.contact} {e.kind} at {e.time:.4f} s' for e in truth.events) or 'none'
    if kind == 'stable':
        if truth.events:
            raise SynthError(f'scenario {scenario.name}: expected no lift-off or slip, the '
                             f'truth gives: {got}')
        return
    first = truth.first(kind)
    if first is None or first.contact != contact:
        raise SynthError(f'scenario {scenario.name}: expected the first {kind} at {contact}, '
                         f'the truth gives: {got}')


def write_bag(run: SynthRun, bag: pathlib.Path, start_ns: int = START_NS) -> dict[str, int]:
    """Write the run's input topics to a new MCAP bag directory; returns message counts."""
    store = fixture_typestore()
    cfg = run.config
    dt_ns = int(round(1e9 / SAMPLE_RATE))
    dyn_frame = cfg.sensors['dynamometer'].frame_id
    acc_frame = cfg.sensors['accelerometer'].frame_id
    clamps = [e.name for e in cfg.clamps]
    records: list[tuple[int, int, str, bytes]] = []     # (stamp, order, topic, data)

    # The frames of the cell, as a live cell publishes them (view_node, robot_state_publisher).
    frames_msg = tf_message(static_frames(cfg), _stamp(start_ns))
    records.append((start_ns, -1, TOPIC_TF_STATIC, serialize_message(frames_msg)))
    path_msg = toolpath_to_msg(run.toolpath)
    path_msg.header.stamp = _stamp(start_ns)
    records.append((start_ns, 0, TOPIC_PATH, serialize_message(path_msg)))
    n = run.wrench.shape[0]
    for k0 in range(0, n, BATCH):
        ns = start_ns + k0 * dt_ns
        w = run.wrench[k0:k0 + BATCH]
        msg = WrenchBatch(sample_period=1.0 / SAMPLE_RATE, force_x=w[:, 0].tolist(),
                          force_y=w[:, 1].tolist(), force_z=w[:, 2].tolist(),
                          torque_x=w[:, 3].tolist(), torque_y=w[:, 4].tolist(),
                          torque_z=w[:, 5].tolist())
        msg.header.stamp, msg.header.frame_id = _stamp(ns), dyn_frame
        records.append((ns, 1, TOPIC_WRENCH, serialize_message(msg)))
        a = run.accel[k0:k0 + BATCH]
        msg = AccelBatch(sample_period=1.0 / SAMPLE_RATE, accel_x=a[:, 0].tolist(),
                         accel_y=a[:, 1].tolist(), accel_z=a[:, 2].tolist())
        msg.header.stamp, msg.header.frame_id = _stamp(ns), acc_frame
        records.append((ns, 2, TOPIC_ACCEL, serialize_message(msg)))
    for t, p in zip(run.position_time, run.positions, strict=True):
        ns = start_ns + int(round(t * 1e9))
        msg = PointStamped()
        msg.header.stamp, msg.header.frame_id = _stamp(ns), FIXTURE_FRAME
        msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
        records.append((ns, 3, TOPIC_POSITION, serialize_message(msg)))
    for t, forces in zip(run.clamp_time, run.clamp_values, strict=True):
        ns = start_ns + int(round(t * 1e9))
        msg = ClampState(name=clamps, force=[float(f) for f in forces])
        msg.header.stamp = _stamp(ns)
        records.append((ns, 4, TOPIC_CLAMPS, serialize_message(msg)))
    records.sort(key=lambda r: (r[0], r[1]))

    types = {TOPIC_TF_STATIC: 'tf2_msgs/msg/TFMessage',
             TOPIC_PATH: 'fixture_msgs/msg/ToolPath',
             TOPIC_WRENCH: 'fixture_msgs/msg/WrenchBatch',
             TOPIC_ACCEL: 'fixture_msgs/msg/AccelBatch',
             TOPIC_POSITION: 'geometry_msgs/msg/PointStamped',
             TOPIC_CLAMPS: 'fixture_msgs/msg/ClampState'}
    counts = dict.fromkeys(types, 0)
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        writer.set_custom_data('fixture_cell.scenario', run.scenario.name)
        writer.set_custom_data('fixture_cell.sidecar', f'{bag.name}.yaml')
        conns = {topic: writer.add_connection(
            topic, msgtype, typestore=store, offered_qos_profiles=[
                bag_qos(LATCHED if topic in (TOPIC_PATH, TOPIC_TF_STATIC) else STREAM)])
            for topic, msgtype in types.items()}
        for ns, _, topic, data in records:
            writer.write(conns[topic], ns, data)
            counts[topic] += 1
    return counts


def sidecar(run: SynthRun, bag: pathlib.Path, counts: dict[str, int],
            start_ns: int = START_NS) -> dict:
    """The scenario and its ground truth, as written to ``<bag>.yaml``."""
    sc, truth, model = run.scenario, run.truth, run.truth_model
    names = truth.names

    def stamp(t: float) -> dict:
        ns = start_ns + int(round(t * 1e9))
        return {'stamp_ns': ns, 'stamp': {'sec': ns // 1_000_000_000,
                                          'nanosec': ns % 1_000_000_000}}

    events = [{'contact': e.contact, 'kind': e.kind, 'time_s': round(e.time, 6),
               **stamp(e.time)} for e in truth.events]
    first = {}
    for kind in ('liftoff', 'slip'):
        e = truth.first(kind)
        first[f'first_{kind}'] = None if e is None else {'contact': e.contact,
                                                         'time_s': round(e.time, 6)}
    with np.errstate(divide='ignore', invalid='ignore'):
        util = np.where(truth.normal_force > 0, np.hypot(
            truth.tangential_force[..., 0], truth.tangential_force[..., 1])
            / (model.friction * truth.normal_force), 0.0)
    contacts = [{'name': name, 'role': e.role,
                 'static_normal_force_N': float(model.static.normal_force[i]),
                 'min_normal_force_N': float(truth.normal_force[:, i].min()),
                 'max_friction_utilisation': float(util[:, i].max()),
                 'slip_distance_m': float(truth.slip_distance[-1, i])}
                for i, (name, e) in enumerate(zip(names, run.config.elements, strict=True))]
    ramps = sc.ramps
    st = model.settings
    clamps = [e.name for e in run.config.clamps]
    return {
        'schema': SCHEMA,
        'scenario': sc.name,
        'description': sc.summary,
        'bag': bag.name,
        'config': scenario_config_name(sc),
        'config_source': config_source(sc),
        'config_name': run.config.name,
        'seed': run.seed,
        'start_stamp_ns': start_ns,
        'duration_s': run.duration,
        'clamp_forces_N': dict(zip(clamps, (float(f) for f in run.clamp_values[0]),
                                   strict=True)),
        'clamp_force_ramp': [{'clamp': r.clamp, 'start_s': r.start, 'end_s': r.end,
                              'force_N': r.force} for r in ramps] or None,
        'friction': model.friction,
        'operation': run.operation,
        'mass_properties': {'mass_kg': run.mass.mass,
                            'center_of_mass_m': run.mass.center_of_mass.tolist(),
                            'inertia_kg_m2': run.mass.inertia.ravel().tolist()},
        'topics': {topic: {'count': count} for topic, count in counts.items()},
        'sample_rates_Hz': {'wrench_batch': SAMPLE_RATE, 'accel_batch': SAMPLE_RATE,
                            'batch_samples': BATCH, 'tool_position': POSITION_RATE,
                            'clamp_state': sc.clamp_rate},
        'frames': {'wrench_batch': run.config.sensors['dynamometer'].frame_id,
                   'accel_batch': run.config.sensors['accelerometer'].frame_id,
                   'tool_position': FIXTURE_FRAME},
        'noise': run.noise,
        'truth_model': {
            'contacts': 'unilateral Hertz + element spring in series; Mindlin tangential '
                        'spring with Coulomb cap (stick/slip)',
            'clamp_model': st.clamp_model, 'damping': 'modal', 'damping_ratio': st.damping_ratio,
            'integrator': 'velocity Verlet with friction return mapping',
            'internal_step_s': 1.0 / (SAMPLE_RATE * st.substeps),
            'slip_threshold_m': st.slip_threshold,
            'natural_frequencies_Hz': model.natural_frequencies.tolist(),
            'runout_m': run.operation['runout_m'],
            'workpiece_compliance': ('FE (thesis 5.4), refine '
                                     f'{TRUTH_FE.refine_size * 1e3:.2f} mm'
                                     if sc.workpiece_compliance else 'rigid part')},
        'ground_truth': {'stable': truth.stable, **first, 'events': events,
                         'contacts': contacts},
        # How to replay it: the predictor level that models what the truth contains.
        'predictor': ({'mre_level': 5, 'fe_refine_size': TRUTH_FE.refine_size}
                      if sc.workpiece_compliance else {'mre_level': 4}),
    }


def generate(scenario: Scenario, out: pathlib.Path, duration: float | None = None,
             seed: int = 0) -> tuple[SynthRun, pathlib.Path, dict]:
    """Run ``scenario`` and write ``out/<name>/`` (the bag) and ``out/<name>.yaml``.
    Refuses to overwrite either; leaves neither behind when writing fails."""
    bag = out / scenario.name
    side = out / f'{scenario.name}.yaml'
    config_file = out / scenario_config_name(scenario)
    for p in (bag, side, config_file):
        if p.exists():
            raise SynthError(f'{p} exists; remove it or choose another --out')
    run = run_scenario(scenario, duration, seed)
    out.mkdir(parents=True, exist_ok=True)
    try:
        counts = write_bag(run, bag)
        data = _plain(sidecar(run, bag, counts))
        side.write_text(yaml.safe_dump(data, sort_keys=False, width=99))
        config_file.write_text(scenario_config_text(scenario, run))
    except BaseException:
        shutil.rmtree(bag, ignore_errors=True)
        side.unlink(missing_ok=True)
        config_file.unlink(missing_ok=True)
        raise
    return run, bag, data


def config_source(scenario: Scenario) -> str:
    """Where the scenario's config comes from: a bundled config, or the file given."""
    if pathlib.Path(scenario.config).is_absolute():
        return scenario.config
    return f'fixture_nodes/config/{scenario.config}'


def scenario_config_name(scenario: Scenario) -> str:
    """The file name of the predictor's config beside the bag."""
    return f'{scenario.name}.config.yaml'


# The fixture-config keys of the interface contract (shared/spec/interfaces.md).
CONTRACT_KEYS = ('name', 'gravity', 'materials', 'workpiece', 'friction', 'element_types',
                 'elements', 'sensors')


def scenario_config_text(scenario: Scenario, run: SynthRun) -> str:
    """The fixture config the bag is replayed with: the bundled config of the scenario with
    the physical values of the cell that was "recorded" (its friction, clamp forces at the
    start and the truth's modal damping), and with only the contract's keys (plus
    model.damping_ratio) for a ``contract_only`` scenario."""
    source = config_dir() / scenario.config
    doc = yaml.load(source.read_text(), Loader=config_load._Loader)  # noqa: S506
    doc['name'] = f'{doc.get("name", "fixture")}-{scenario.name}'
    doc.setdefault('friction', {})['static'] = float(run.truth_model.friction)
    forces = iter(float(f) for f in run.clamp_values[0])
    for element in doc['elements']:
        if element.get('role') == 'clamp':
            element['force'] = next(forces)
    if scenario.path == 'program' and doc.get('operation') is not None:
        # The operation that was cut: the program's tool, spindle speed and feed.
        doc['operation'].update(tool=run.operation['tool'],
                                spindle_speed=run.operation['spindle_speed_rad_s'],
                                feed_per_tooth=run.operation['feed_per_tooth_m'])
    model = dict(doc.get('model') or {})
    model['damping_ratio'] = float(run.truth_model.settings.damping_ratio)
    if scenario.contract_only:
        doc = {k: doc[k] for k in CONTRACT_KEYS if k in doc}
        model = {'damping_ratio': model['damping_ratio']}
    shape = doc['workpiece']['shape']
    if 'mesh' in shape:        # relative to the config file: keep it findable from bags/
        shape['mesh'] = str((source.parent / shape['mesh']).resolve())
    doc['model'] = model
    header = (f'# Fixture config of the synthetic scenario {scenario.name!r}, written by '
              f'fixture-cell synth from\n# {config_source(scenario)}: '
              f'the physical values of the simulated cell\n# (friction, clamp forces at '
              'the start, the modal damping of the truth)'
              + (';\n# only the keys of the interface contract, plus model.damping_ratio.'
                 if scenario.contract_only else '.') + '\n')
    text = header + yaml.safe_dump(_plain(doc, keys=None), sort_keys=False, width=99)
    config_load.parse_config(yaml.load(text, Loader=config_load._Loader),  # noqa: S506
                             source=f'<{scenario.name} config>')
    return text


def _plain(value, keys=str):
    """numpy scalars and arrays inside ``value`` as plain Python (for YAML); mapping keys
    through ``keys`` (None: as they are)."""
    if isinstance(value, dict):
        return {(k if keys is None else keys(k)): _plain(v, keys) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_plain(v, keys) for v in value]
    if isinstance(value, np.ndarray):
        return _plain(value.tolist())
    if isinstance(value, np.bool_):
        return bool(value)
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value


def _size(path: pathlib.Path) -> int:
    return sum(f.stat().st_size for f in path.rglob('*') if f.is_file())
