"""dynamics_node: measured cutting wrench -> predicted workpiece motion (thesis eq. 3.8).

A thin adapter around :class:`fixture_nodes.model.stream.DynamicsStream`, which holds the
physics and the time semantics (every state change applies from its stamp; see its
docstring). Subscribes ``/cell/dynamometer/wrench_batch`` and ``/cell/dynamometer/wrench``,
``/cell/clamps/state``, ``/cell/workpiece/mass_properties``, ``/cell/tool/position`` and,
at MRE5, ``/cell/tool/path``. Publishes one ``/cell/workpiece/motion_batch`` and one
``/cell/accelerometer/predicted_batch`` per input batch (same stamp), and
``/cell/fixture/state`` whenever the static solution changes, stamped with the data time
from which it applies.

Live (``exact: false``) a batch waits at most ``reorder_window`` [s] of data time for the
state streams to pass its last sample; a replay (``exact: true``) waits until every stream
of ``expected_inputs`` has, so that its outputs do not depend on the replay's speed. A
message that cannot be used is a WARN naming the topic, the field and the reason; the node
goes on with the next one.

``mre_level`` (thesis Section 5.5) chooses which effects of material removal the predictor
includes, 0 (none) to 5 (all, with the workpiece's FE compliance: computed at start-up for
the uncut part and in a worker thread for the part along ``/cell/tool/path``; cached on
disk by geometry hash).
"""

from __future__ import annotations

import math
import threading
import time

from geometry_msgs.msg import PointStamped, WrenchStamped
import numpy as np

from fixture_msgs.msg import (
    AccelBatch,
    ClampState,
    FixtureState,
    MassProperties,
    WorkpieceMotionBatch,
    WrenchBatch,
)
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.model import compliance, mre
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import MassState
from fixture_nodes.model.stream import DynamicsStream, inputs, MotionOutput
from fixture_nodes.ros import (
    CellNode,
    ERROR,
    FIXTURE_FRAME,
    fixture_state_msg,
    float_array,
    float_arrays,
    input_qos,
    LATCHED,
    LOSSLESS,
    ns_to_stamp,
    OK,
    ParameterSchema,
    set_stamp,
    STATE,
    STREAM,
    toolpath_from_msg,
    WARN,
)
from fixture_nodes.ros.convert import MessageTemplate

# The core's notice levels (0, 1, 2) as DiagnosticStatus levels.
LEVELS = {0: OK, 1: WARN, 2: ERROR}
# The outputs' fields written per batch (the rest is constant), and how many batch sizes
# keep serialised templates (live: one; a fast replay: the coalesced size and the last).
MOTION_FIELDS = {'header.stamp': 'time', 'sample_period': 'float64', 'dx': 'float64',
                 'dy': 'float64', 'dz': 'float64', 'rx': 'float64', 'ry': 'float64',
                 'rz': 'float64', 'fixture_state_stamp': 'time'}
ACCEL_FIELDS = {'header.stamp': 'time', 'sample_period': 'float64', 'accel_x': 'float64',
                'accel_y': 'float64', 'accel_z': 'float64'}
TEMPLATES = 4


class DynamicsNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('dynamics_node', 'workpiece dynamics', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.core: DynamicsStream | None = None
        self.compliance = None          # ComplianceSchedule of the FE levels (MRE5)
        self._lock = threading.Lock()
        self._fe_thread = None
        self._fe_pending = None
        self._fe_running = False
        self._closing = False
        self._last_input = time.monotonic()
        self._last_wrench = time.monotonic()
        self._armed = False
        self.received: dict[str, int] = {}      # messages per input topic
        self.rejected: dict[str, int] = {}      # messages refused per input topic
        self.rejections: list[str] = []         # why (the first 1000)
        self.rejected_samples = 0               # wrench samples refused
        self.published_motion = 0
        # Resolved input topic names (in the node's namespace), for diagnostics and counts.
        self.topics = {name: self.resolve_topic_name(f'cell/{name}') for name in (
            'dynamometer/wrench_batch', 'dynamometer/wrench', 'clamps/state',
            'workpiece/mass_properties', 'tool/position')}
        self._core_rejected = 0
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        cfg = self.config
        self.clamp_names = [e.name for e in cfg.clamps]
        self.initial_state = MassState.initial(cfg)
        acc = cfg.sensors.get('accelerometer')
        self.acc_frame = acc.frame_id if acc else None
        if self.mre_level == 5 and not self._initial_compliance():
            self.config = None
            return
        expected = tuple(e for e in self.expected_inputs if e)
        damping = None if self.damping_ratio < 0 else self.damping_ratio
        try:
            self.core = DynamicsStream(
                cfg, damping_ratio=damping, mre_level=self.mre_level, exact=self.exact,
                reorder_window=self.reorder_window, max_gap=self.max_gap,
                resync_jump=self.resync_jump, clamp_resolution=self.clamp_resolution,
                expected=expected, workpiece_stiffness=self._workpiece_stiffness)
        except (StaticModelError, ValueError) as exc:
            self.diagnostics.set(ERROR, f'no valid static solution of the config '
                                 f'{cfg.name!r}: {exc}')
            self.config = None
            return
        self.period_range = (self.min_sample_period, self.max_sample_period)
        self.model = self.core.model
        self.motion_pub = self.create_publisher(WorkpieceMotionBatch,
                                                'cell/workpiece/motion_batch', STREAM)
        self.accel_pub = self.create_publisher(AccelBatch, 'cell/accelerometer/predicted_batch',
                                               STREAM)
        self.state_pub = self.create_publisher(FixtureState, 'cell/fixture/state', STATE)
        self._motion_msg = WorkpieceMotionBatch()
        self._motion_msg.header.frame_id = FIXTURE_FRAME
        self._accel_msg = AccelBatch()
        self._accel_msg.header.frame_id = self.acc_frame or ''
        self._template: dict[int, tuple[MessageTemplate, MessageTemplate]] = {}
        self._last_size = 0
        self.create_subscription(MassProperties, 'cell/workpiece/mass_properties',
                                 self.on_mass_properties, STATE)
        self.create_subscription(ClampState, 'cell/clamps/state', self.on_clamps, LOSSLESS)
        self.create_subscription(PointStamped, 'cell/tool/position', self.on_position,
                                 input_qos(self.position_qos))
        if self.mre_level == 5:
            self.create_subscription(ToolPathMsg, 'cell/tool/path', self.on_path, LATCHED)
        self.create_subscription(WrenchBatch, 'cell/dynamometer/wrench_batch', self.on_batch,
                                 input_qos(self.wrench_qos), view=True)
        self.create_subscription(WrenchStamped, 'cell/dynamometer/wrench', self.on_single,
                                 input_qos(self.wrench_qos))
        # Only batches left waiting when the inputs stop need it: it runs from the last input
        # on (each input resets it) until nothing waits, then it is cancelled (no wake-ups
        # while the data flows or when there is nothing to flush).
        self._tick = self.create_timer(
            max(0.01, min(self.reorder_window, self.input_patience) / 2), self.on_tick)
        # Only MRE5 computes FE levels in a worker (and rclpy's EventsExecutor takes no
        # guard conditions).
        self._fe_done = (self.create_guard_condition(self._after_fe) if self.mre_level == 5
                         else None)
        f = self.model.natural_frequencies
        self.diagnostics.set(OK, f'static solution of the uncut part: residual '
                             f'{self.model.static.residual:.1e} N, lowest natural frequency '
                             f'{f[0]:.1f} Hz, MRE{self.model.mre_level} '
                             f'({mre.MRE_LEVELS[self.model.mre_level]}), damping '
                             f'{self.model.damping_ratio:g} '
                             f'({"parameter" if damping is not None else "fixture config"})',
                             log=False)

    @property
    def busy(self) -> bool:
        """An FE computation (MRE5) is running: batches may wait for it."""
        return self._fe_running

    def destroy_node(self) -> None:
        with self._lock:
            self._closing = True
        # An FE level in progress finishes (seconds); the rest are cancelled. A thread left
        # running into interpreter shutdown crashes it inside the native libraries.
        if self._fe_thread is not None:
            self._fe_thread.join(timeout=120.0)
        super().destroy_node()

    # --- inputs ------------------------------------------------------------------------

    def on_batch(self, msg: WrenchBatch) -> None:
        self._input(self.topics['dynamometer/wrench_batch'], lambda: self.core.add_wrench(
            inputs.wrench_batch(msg, self.config, self.period_range)), wrench=True,
            samples=len(msg.force_x), header=msg.header)

    def on_single(self, msg: WrenchStamped) -> None:
        def add():
            stamp, values = inputs.single_wrench(msg, self.config)
            self.core.add_single(stamp, values, self.single_sample_period or None)
        self._input(self.topics['dynamometer/wrench'], add, wrench=True)

    def on_clamps(self, msg: ClampState) -> None:
        self._input(self.topics['clamps/state'], lambda: self.core.add_clamps(
            *inputs.clamp_state(msg, self.clamp_names)))

    def on_mass_properties(self, msg: MassProperties) -> None:
        self._input(self.topics['workpiece/mass_properties'], lambda: self.core.add_mass(
            *inputs.mass_properties(msg)))

    def on_position(self, msg: PointStamped) -> None:
        self._input(self.topics['tool/position'], lambda: self.core.add_position(
            *inputs.tool_position(msg)))

    def _input(self, topic: str, add, wrench: bool = False, samples: int = 0,
               header=None) -> None:
        self.received[topic] = self.received.get(topic, 0) + 1
        try:
            add()
        except inputs.InputError as exc:
            # The stamp names the batch whatever the message count (a fast replay merges
            # batches, so the count on the wire is not the bag's).
            stamped = '' if header is None else \
                f' (stamped {header.stamp.sec}.{header.stamp.nanosec:09d} s)'
            self._reject(topic, f'{topic} message {self.received[topic]}{stamped} rejected: '
                         f'{exc}', samples)
            return
        now = time.monotonic()
        self._last_input, self._armed = now, False
        if wrench:
            self._last_wrench = now
        self._publish(self.core.poll())
        # What on_tick measures its pause from; only batches still waiting need the tick
        # (it cancels itself when nothing waits).
        if (wrench or self.exact) and self.core.pending:
            self._tick.reset()

    def unreadable(self, topic: str, error) -> None:
        """A message whose bytes are not its type: counted and reported as a rejection."""
        topic = self.resolve_topic_name(topic)
        self.received[topic] = self.received.get(topic, 0) + 1
        self._reject(topic, f'{topic} message {self.received[topic]} rejected: its bytes are '
                            f'not its type: {error}')

    def _reject(self, topic: str, text: str, samples: int = 0) -> None:
        self.rejected[topic] = self.rejected.get(topic, 0) + 1
        self.rejected_samples += samples
        if len(self.rejections) < 1000:
            self.rejections.append(text)
        self.diagnostics.set(WARN, text, rejected=sum(self.rejected.values()))

    def on_tick(self) -> None:
        """Batches that wait for state streams that have stopped: live, once the wrench
        stream has paused for the reorder window; exact, after ``input_patience`` without
        any input, seen on two ticks in a row (a tick that the executor serves before
        queued messages does not count)."""
        if self.core is None or not self.core.pending:
            self._tick.cancel()         # until the next input
            return
        now = time.monotonic()
        if self.exact:
            if now - self._last_input < self.input_patience:
                return
            if not self._armed:
                self._armed = True
                return
        elif now - self._last_wrench < self.reorder_window:
            return
        self._armed = False
        self._publish(self.core.poll(flush=True))

    def inputs_ended(self) -> None:
        """No more input will come (a replay's player has played the bag and this node has
        taken all of it): the batches still waiting for the state streams go now, as after
        ``input_patience`` without input (run it in the node's executor thread)."""
        if self.core is not None and self.core.pending:
            self._armed = False
            self._publish(self.core.poll(flush=True))

    # --- outputs -----------------------------------------------------------------------

    def _publish(self, outputs: list) -> None:
        for out in outputs:
            if isinstance(out, MotionOutput):
                self._publish_motion(out)
            else:
                self.model = out.model
                self.state_pub.publish(fixture_state_msg(out.model, ns_to_stamp(out.stamp)))
                f = out.model.natural_frequencies
                self.diagnostics.values.update(
                    natural_frequencies_Hz=str(np.round(f, 2).tolist()),
                    clamp_forces_N=str(np.round(out.model.clamp_forces, 1).tolist()),
                    mass_kg=f'{out.model.mass_state.mass:.4f}',
                    damping_ratio=f'{out.model.damping_ratio:g}',
                    state_since_s=f'{out.stamp * 1e-9:.6f}')
        for notice in self.core.take_notices():
            if notice.key == 'wrench_rejected':
                self._reject(self.topics['dynamometer/wrench_batch'], notice.text)
            else:
                self.diagnostics.set(LEVELS[notice.level], notice.text)
        self.rejected_samples += self.core.rejected_samples - self._core_rejected
        self._core_rejected = self.core.rejected_samples

    def _templates(self, n: int) -> tuple | None:
        """The serialised (motion, accelerometer) messages of batches of ``n`` samples,
        made for a size that comes twice in a row (at most TEMPLATES sizes are kept); None:
        the messages are filled and serialised field by field."""
        pair = self._template.get(n)
        if pair is None:
            if n != self._last_size:
                self._last_size = n
                return None
            if len(self._template) >= TEMPLATES:
                self._template.pop(next(iter(self._template)))
            motion = WorkpieceMotionBatch()
            motion.header.frame_id = FIXTURE_FRAME
            motion.dx = motion.dy = motion.dz = motion.rx = motion.ry = motion.rz = \
                float_array(np.zeros(n))
            accel = AccelBatch()
            accel.header.frame_id = self.acc_frame or ''
            accel.accel_x = accel.accel_y = accel.accel_z = float_array(np.zeros(n))
            pair = self._template[n] = (
                MessageTemplate(motion, MOTION_FIELDS), MessageTemplate(accel, ACCEL_FIELDS))
        return pair

    def _publish_motion(self, out: MotionOutput) -> None:
        templates = self._templates(len(out.motion))
        if templates is not None:
            q, stamp = out.motion, out.stamp
            self.motion_pub.publish(templates[0].fill(
                header__stamp=stamp, sample_period=out.period, dx=q[:, 0], dy=q[:, 1],
                dz=q[:, 2], rx=q[:, 3], ry=q[:, 4], rz=q[:, 5],
                fixture_state_stamp=out.state_stamp))
            self.published_motion += 1
            a = out.accelerometer
            if a is not None:
                self.accel_pub.publish(templates[1].fill(
                    header__stamp=stamp, sample_period=out.period, accel_x=a[:, 0],
                    accel_y=a[:, 1], accel_z=a[:, 2]))
            return
        # The two messages are kept and filled again for every batch: publish() serialises
        # a message before it returns, and building them afresh cost more than their data.
        msg = self._motion_msg
        set_stamp(msg.header.stamp, out.stamp)
        msg.sample_period = out.period
        msg.dx, msg.dy, msg.dz, msg.rx, msg.ry, msg.rz = float_arrays(out.motion)
        set_stamp(msg.fixture_state_stamp, out.state_stamp)
        self.motion_pub.publish(msg)
        self.published_motion += 1
        if out.accelerometer is not None:
            pred = self._accel_msg
            pred.header.stamp = msg.header.stamp
            pred.sample_period = out.period
            pred.accel_x, pred.accel_y, pred.accel_z = float_arrays(out.accelerometer)
            self.accel_pub.publish(pred)

    # --- workpiece compliance (MRE5) -----------------------------------------------------

    def _fe_options(self) -> compliance.FEOptions:
        return compliance.FEOptions(mesh_size=self.fe_mesh_size or None,
                                    refine_size=self.fe_refine_size or None,
                                    patch_radius=self.fe_patch_radius)

    def _initial_compliance(self) -> bool:
        try:
            self.compliance = compliance.initial_compliance(self.config, self._fe_options())
        except compliance.ComplianceError as exc:
            self.diagnostics.set(ERROR, f'MRE5: FE compliance of the uncut part failed: {exc}')
            return False
        k = self.compliance.stiffness[0]
        self.diagnostics.set(OK, f'MRE5: FE compliance of the uncut part, k_w '
                             f'{k.min() / 1e6:.0f}-{k.max() / 1e6:.0f} N/um')
        return True

    def _workpiece_stiffness(self, mass_state: MassState):
        if self.compliance is None:
            return math.inf
        removed = 1.0 - mass_state.mass / self.initial_state.mass
        return self.compliance.at_fraction(removed)

    def on_path(self, msg: ToolPathMsg) -> None:
        try:
            path = toolpath_from_msg(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'MRE5: tool path ignored: {exc}')
            return
        with self._lock:
            self._fe_pending = path
            if self._fe_running:
                return                  # the worker takes the latest path when it is done
            self._fe_running = True
        if self.exact:
            self.core.blocked = True    # a replay waits for the levels of its path
        self._fe_thread = threading.Thread(target=self._fe_worker, daemon=True)
        self._fe_thread.start()

    def _fe_worker(self) -> None:
        """One FE computation at a time (gmsh is one global state), latest path first."""
        while True:
            with self._lock:
                path, self._fe_pending = self._fe_pending, None
                if path is None or self._closing:
                    self._fe_running = False
                    break
            self._path_compliance(path)
        if not self._closing:
            self._fe_done.trigger()

    def _path_compliance(self, path) -> None:
        try:
            levels = compliance.compliance_for_path(
                self.config, path, self.fe_every_passes or None,
                self.fe_removed_fraction_step or None, self._fe_options(),
                cancel=lambda: self._closing)
        except compliance.Cancelled:
            return
        except Exception as exc:        # keep the node and the previous levels
            self.diagnostics.set(ERROR, f'MRE5: FE compliance along {path.operation_id!r} '
                                 f'failed, keeping the previous levels: {exc}')
            return
        with self._lock:
            if self._closing:
                return
            self.compliance = levels
        self.diagnostics.set(OK, f'MRE5: FE compliance at {len(levels.rows)} levels of '
                             f'{path.operation_id!r} (removed fractions '
                             f'{", ".join(f"{f:.2f}" for f in levels.removed_fraction)})')

    def _after_fe(self) -> None:
        """On the executor: the new levels apply from the next sample."""
        self.core.compliance_changed()
        self.core.blocked = False
        self._publish(self.core.poll())
        self._tick.reset()              # what still waits goes out if no input follows


main = DynamicsNode.main


if __name__ == '__main__':
    main()
