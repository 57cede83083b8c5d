"""dynamics_node: measured cutting wrench -> predicted workpiece motion (thesis eq. 3.8).

Subscribes ``/cell/dynamometer/wrench_batch`` (fixture_msgs/WrenchBatch) and
``/cell/dynamometer/wrench`` (geometry_msgs/WrenchStamped), ``/cell/workpiece/mass_properties``
(latched), ``/cell/clamps/state`` and ``/cell/tool/position``. Publishes one
``/cell/workpiece/motion_batch`` and one ``/cell/accelerometer/predicted_batch`` per input
batch, and ``/cell/fixture/state`` (latched) whenever the static solution changes.

The static model and [K] are re-solved in a worker thread when clamp forces or mass
properties change; the stream keeps flowing with the previous matrices until the new ones
are ready (with ``hold_for_solve``, as in a replay, the batches stamped after the change
wait for them), and the integrator's state carries over.

The torque arm of the wrench (eq. 3.9) is taken about the machining point M(t), which
follows the reported tool tip (the config's operation gives M's offset from the tip,
thesis Fig. 3.5); a batch that ends more than ``position_wait`` after the latest tool
position waits for the positions (a fast replay delivers them late), unless they stop for
0.5 s or stay behind for 5 s.
Without tool positions: the mass properties' machining point, the config's
``operation.machining_point`` or the CG. All physics is :mod:`fixture_nodes.model`.

``mre_level`` (thesis Section 5.5) chooses which effects of material removal the predictor
includes, 0 (none) to 5 (all, with the workpiece's FE compliance). At MRE5 the compliance
of the uncut part is computed at start-up, and that of the part along ``/cell/tool/path``
(every ``fe_every_passes`` passes or ``fe_removed_fraction_step`` of removed volume) in a
worker thread; each level applies once the part has lost that much volume. Results are
cached on disk by geometry hash.
"""

from __future__ import annotations

from collections import deque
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
from fixture_nodes.model.machining.machining_point import MachiningPointTrack
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import FixtureModel, MassState
from fixture_nodes.ros import (
    CellNode,
    declare,
    ERROR,
    FIXTURE_FRAME,
    fixture_state_msg,
    float_array,
    LATCHED,
    LOSSLESS,
    OK,
    on_set,
    seconds_to_stamp,
    stamp_to_seconds,
    STREAM,
    toolpath_from_msg,
    WARN,
)

GAP_TOLERANCE = 0.25     # a batch this many periods early or late is out of sequence
POSITION_PATIENCE = 0.5  # [s] wall time without a new tool position before batches go on
POSITION_MAX_WAIT = 5.0  # [s] wall time a batch waits for late-stamped positions at most


class DynamicsNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('dynamics_node', 'workpiece dynamics', **kwargs)
        self.damping_ratio = declare(self, 'damping_ratio', -1.0,
                                     'modal damping ratio; < 0: the config value',
                                     low=-1.0, high=1.0)
        self.single_sample_period = declare(
            self, 'single_sample_period', 0.0,
            'sample period [s] of /cell/dynamometer/wrench; 0: from the stamps', low=0.0,
            high=1.0)
        self.max_gap = declare(self, 'max_gap', 0.05,
                               'longest gap [s] bridged by interpolation; longer: restart '
                               'from rest', low=0.0, high=10.0)
        self.position_wait = declare(
            self, 'position_wait', 0.05, 'a wrench batch that ends more than this [s] after '
            'the latest tool position waits for the positions (a replay delivers them late)',
            low=0.0, high=10.0)
        self.hold_for_solve = declare(
            self, 'hold_for_solve', False, 'wrench batches stamped after a clamp or mass '
            'change wait for its static solution (exact replays); false: the stream goes on '
            'with the previous matrices until the new ones are ready (live, lowest latency)')
        self.mre_level = declare(self, 'mre_level', 4, 'material-removal effects in the '
                                 'predictor, thesis Table 5.5: 0 none .. 4 all but the '
                                 'workpiece compliance, 5 with the FE compliance',
                                 low=0, high=5, read_only=True)
        self.fe_every_passes = declare(self, 'fe_every_passes', 0, 'MRE5: recompute the FE '
                                       'compliance every N passes (0: by removed fraction)',
                                       low=0, high=100000, read_only=True)
        self.fe_fraction_step = declare(self, 'fe_removed_fraction_step', 0.1, 'MRE5: '
                                        'recompute the FE compliance every this fraction of '
                                        'removed volume (0: off)', low=0.0, high=0.99,
                                        read_only=True)
        self.fe_patch_radius = declare(self, 'fe_patch_radius', 0.005, 'MRE5: radius [m] of '
                                       'the FE load/support patch of a contact', low=1e-4,
                                       high=0.1, read_only=True)
        self.fe_mesh_size = declare(self, 'fe_mesh_size', 0.0, 'MRE5: largest FE element '
                                    '[m]; 0: an eighth of the smallest part edge',
                                    low=0.0, high=1.0, read_only=True)
        on_set(self, {'damping_ratio': lambda v: None if -1.0 <= v <= 1.0 else 'in [-1, 1]'})
        self.compliance = None          # ComplianceSchedule of the FE levels (MRE5)
        self._fe_thread = None
        self._fe_pending = None
        self._fe_running = False
        self._lock = threading.Lock()
        self.model = None
        self.integrators: dict[float, dynamics.StreamingIntegrator] = {}
        self.next_stamp = None          # expected stamp of the next sample [s]
        self.machining_point = None
        self._pending = None            # (clamp forces, mass state) waiting to be solved
        self._solving = False
        self._requests: list[tuple[int, float]] = []   # (id, stamp [s]) not yet solved
        self._request_id = 0
        self._single = []               # buffered single WrenchStamped samples
        self._closing = False
        # Wrench batches waiting for positions or a solve: (message, monotonic arrival [s]).
        self._deferred: deque = deque()
        self._last_position_wall = 0.0
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        cfg = self.config
        self.dyn_frame = cfg.sensors['dynamometer'].frame_id
        self.dyn_rotation = cfg.sensors['dynamometer'].rotation
        acc = cfg.sensors.get('accelerometer')
        self.acc_frame = acc.frame_id if acc else None
        self.acc_rotation = acc.rotation if acc else None
        self.acc_position = acc.position if acc else None
        if cfg.operation is not None and cfg.operation.machining_point is not None:
            self.machining_point = cfg.operation.machining_point
        self.track = None               # M(t) from the tool positions (needs the operation)
        if cfg.operation is not None:
            try:
                self.track = MachiningPointTrack(MillingCondition.from_operation(cfg.operation))
            except ValueError as exc:
                self.get_logger().info(f'machining point from the mass properties only: {exc}')
        self.clamp_names = [e.name for e in cfg.clamps]
        self.clamp_forces = np.array([e.force for e in cfg.clamps], dtype=float)
        self.mass_state = MassState.initial(cfg)
        self.initial_state = self.mass_state
        if self.mre_level == 5 and not self._initial_compliance():
            self.config = None
            return

        self.motion_pub = self.create_publisher(WorkpieceMotionBatch,
                                                '/cell/workpiece/motion_batch', STREAM)
        self.accel_pub = self.create_publisher(AccelBatch, '/cell/accelerometer/predicted_batch',
                                               STREAM)
        self.state_pub = self.create_publisher(FixtureState, '/cell/fixture/state', LATCHED)
        # The state topics first: the executor serves ready subscriptions in this order, so
        # a clamp change or tool position is seen before a wrench batch of the same instant.
        self.create_subscription(MassProperties, '/cell/workpiece/mass_properties',
                                 self.on_mass_properties, LATCHED)
        self.create_subscription(ClampState, '/cell/clamps/state', self.on_clamps, STREAM)
        if self.track is not None:
            self.create_subscription(PointStamped, '/cell/tool/position', self.on_position,
                                     LOSSLESS)
            self.create_timer(0.05, self._release_deferred)
        if self.mre_level == 5:
            self.create_subscription(ToolPathMsg, '/cell/tool/path', self.on_path, LATCHED)
        self.create_subscription(WrenchBatch, '/cell/dynamometer/wrench_batch', self.on_batch,
                                 LOSSLESS)
        self.create_subscription(WrenchStamped, '/cell/dynamometer/wrench', self.on_single,
                                 LOSSLESS)
        self._solved = self.create_guard_condition(self._drain)   # the worker wakes us
        # The first solution is needed before anything else: solve it here.
        self._solve(self.clamp_forces, self.mass_state)

    def destroy_node(self) -> None:
        with self._lock:                # the worker must not publish on a destroyed node
            self._closing = True
        # An FE level in progress finishes (seconds); the rest are cancelled. A thread left
        # running into interpreter shutdown crashes it inside the native libraries.
        if self._fe_thread is not None:
            self._fe_thread.join(timeout=120.0)
        super().destroy_node()

    # --- workpiece compliance (MRE5) -----------------------------------------------------

    def _fe_options(self) -> compliance.FEOptions:
        return compliance.FEOptions(mesh_size=self.fe_mesh_size or None,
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
        self._fe_thread = threading.Thread(target=self._fe_worker, daemon=True)
        self._fe_thread.start()

    def _fe_worker(self) -> None:
        """One FE computation at a time (gmsh is one global state), latest path first."""
        while True:
            with self._lock:
                path, self._fe_pending = self._fe_pending, None
                if path is None or self._closing:
                    self._fe_running = False
                    return
            self._path_compliance(path)

    def _path_compliance(self, path) -> None:
        try:
            levels = compliance.compliance_for_path(
                self.config, path, self.fe_every_passes or None, self.fe_fraction_step or None,
                self._fe_options(), cancel=lambda: self._closing)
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
        self.request_solve()

    def _workpiece_stiffness(self, mass_state: MassState):
        if self.compliance is None:
            return math.inf
        removed = 1.0 - mass_state.mass / self.initial_state.mass
        return self.compliance.at_fraction(removed)

    # --- re-solving the static model ----------------------------------------------------

    def request_solve(self, clamp_forces=None, mass_state=None, stamp: float = 0.0) -> None:
        """Re-solve with new clamp forces and/or mass properties in the worker thread; the
        change applies from ``stamp`` [s] on (see ``hold_for_solve``)."""
        with self._lock:
            forces = self.clamp_forces if clamp_forces is None else clamp_forces
            mass = self.mass_state if mass_state is None else mass_state
            self.clamp_forces, self.mass_state = forces, mass
            self._request_id += 1
            self._requests.append((self._request_id, stamp))
            self._pending = (forces, mass, self._request_id)
            if self._solving:
                return                   # the worker picks up the latest request
            self._solving = True
        threading.Thread(target=self._worker, daemon=True).start()

    def _worker(self) -> None:
        while True:
            with self._lock:
                job, self._pending = self._pending, None
                if job is None:
                    self._solving = False
                    return
            forces, mass, request = job
            self._solve(forces, mass)
            with self._lock:            # every request up to this one is answered
                self._requests = [r for r in self._requests if r[0] > request]
                if self._closing:
                    return
            self._solved.trigger()

    def _solve(self, clamp_forces, mass_state) -> None:
        damping = None if self.damping_ratio < 0 else self.damping_ratio
        try:
            previous = self.model.static if self.model is not None else None
            model = FixtureModel(self.config, clamp_forces=clamp_forces, mass_state=mass_state,
                                 damping_ratio=damping, warm_start=previous,
                                 mre_level=self.mre_level, initial_state=self.initial_state,
                                 workpiece_stiffness=self._workpiece_stiffness(mass_state))
        except (StaticModelError, ValueError) as exc:
            self.diagnostics.set(ERROR, f'static model failed, keeping the previous solution: '
                                 f'{exc}')
            return
        with self._lock:
            if self._closing:
                return
            self.model = model
            for integ in self.integrators.values():
                integ.set_system(model.mass_matrix, model.velocity_matrix,
                                 model.stiffness_matrix)
            self.state_pub.publish(fixture_state_msg(model, self.get_clock().now().to_msg()))
        f = model.natural_frequencies
        self.diagnostics.set(OK, f'static solution: residual {model.static.residual:.1e} N, '
                             f'lowest natural frequency {f[0]:.1f} Hz, MRE{model.mre_level} '
                             f'({mre.MRE_LEVELS[model.mre_level]})',
                             natural_frequencies_Hz=np.round(f, 2).tolist(),
                             clamp_forces_N=np.round(model.clamp_forces, 1).tolist(),
                             mass_kg=round(model.mass_state.mass, 4))

    def on_clamps(self, msg: ClampState) -> None:
        if self.model is None:
            return
        forces = dict(zip(msg.name, msg.force, strict=False))
        missing = [n for n in self.clamp_names if n not in forces]
        unknown = [n for n in msg.name if n not in self.clamp_names]
        if missing or unknown or len(msg.name) != len(msg.force):
            self.diagnostics.set(WARN, f'clamp state ignored: missing {missing}, unknown '
                                 f'{unknown}')
            return
        new = np.array([forces[n] for n in self.clamp_names], dtype=float)
        if not np.all(np.isfinite(new)) or np.any(new < 0):
            self.diagnostics.set(WARN, f'clamp state ignored: forces must be finite and >= 0 N, '
                                 f'got {new.tolist()}')
            return
        if np.allclose(new, self.clamp_forces, rtol=1e-4, atol=0.5):
            return
        self.request_solve(clamp_forces=new, stamp=stamp_to_seconds(msg.header.stamp))

    def on_mass_properties(self, msg: MassProperties) -> None:
        if self.model is None:
            return
        values = np.array([msg.mass, *msg.inertia, msg.mass_rate, *msg.inertia_rate])
        if msg.header.frame_id not in ('', FIXTURE_FRAME) or not np.all(np.isfinite(values)) \
                or msg.mass <= 0:
            self.diagnostics.set(WARN, f'mass properties ignored (frame '
                                 f'{msg.header.frame_id!r}, mass {msg.mass})')
            return
        c = msg.center_of_mass
        state = MassState(float(msg.mass), np.array([c.x, c.y, c.z]),
                          np.asarray(msg.inertia, dtype=float).reshape(3, 3),
                          float(msg.mass_rate),
                          np.asarray(msg.inertia_rate, dtype=float).reshape(3, 3))
        m = np.array([msg.machining_point.x, msg.machining_point.y, msg.machining_point.z])
        if np.all(np.isfinite(m)):
            self.machining_point = m
        current = self.mass_state
        if (state.mass == current.mass and np.array_equal(state.inertia, current.inertia)
                and state.mass_rate == current.mass_rate
                and np.array_equal(state.inertia_rate, current.inertia_rate)
                and np.array_equal(state.center_of_mass, current.center_of_mass)):
            return                      # only M moved with the tool: nothing to re-solve
        self.request_solve(mass_state=state, stamp=stamp_to_seconds(msg.header.stamp))

    def on_position(self, msg: PointStamped) -> None:
        p = np.array([msg.point.x, msg.point.y, msg.point.z])
        if msg.header.frame_id not in ('', FIXTURE_FRAME) or not np.all(np.isfinite(p)):
            self.diagnostics.set(WARN, f'tool position ignored (frame {msg.header.frame_id!r}, '
                                 f'{p.tolist()} m)')
            return
        if not self.track.add(stamp_to_seconds(msg.header.stamp), p):
            self.diagnostics.set(WARN, 'tool position ignored: stamp not after the previous one')
            return
        self._last_position_wall = time.monotonic()
        self._drain()

    def _waits_for_positions(self, msg: WrenchBatch) -> bool:
        """The batch ends more than ``position_wait`` after the latest tool position."""
        return self.track is not None and len(self.track) > 0 and \
            self._end(msg) - self.track.times[-1] > self.position_wait

    def _waits(self, msg: WrenchBatch, positions: bool = True) -> bool:
        """Whether a batch must wait: for tool positions or, with ``hold_for_solve``, for a
        static solution requested at or before its last sample."""
        if positions and self._waits_for_positions(msg):
            return True
        if self.hold_for_solve:
            end = self._end(msg)
            with self._lock:
                return any(stamp <= end for _, stamp in self._requests)
        return False

    def _drain(self, positions: bool = True) -> None:
        """Process the waiting batches, in order, as far as they are ready."""
        while self._deferred and not self._waits(self._deferred[0][0], positions):
            self._process(self._deferred.popleft()[0])

    def _release_deferred(self) -> None:
        """Timer: batches waiting for tool positions go on with M extrapolated when no
        position has come for POSITION_PATIENCE, or the first has waited POSITION_MAX_WAIT
        (positions that keep coming with stamps behind the wrench's: a clock offset)."""
        if not self._deferred:
            return
        head, arrival = self._deferred[0]
        now = time.monotonic()
        if self._waits_for_positions(head) and (
                now - self._last_position_wall > POSITION_PATIENCE
                or now - arrival > POSITION_MAX_WAIT):
            self.diagnostics.set(WARN, f'no tool position within {self.position_wait:g} s of '
                                 f'the wrench stream (latest at {self.track.times[-1]:.3f} s): '
                                 f'batches go on with the machining point extrapolated')
            self._drain(positions=False)

    @staticmethod
    def _end(msg: WrenchBatch) -> float:
        """Time [s] of the last sample of a wrench batch."""
        return stamp_to_seconds(msg.header.stamp) + (len(msg.force_x) - 1) * msg.sample_period

    # --- the stream ---------------------------------------------------------------------

    def on_single(self, msg: WrenchStamped) -> None:
        f, t = msg.wrench.force, msg.wrench.torque
        self._single.append((stamp_to_seconds(msg.header.stamp), [f.x, f.y, f.z],
                             [t.x, t.y, t.z], msg.header.frame_id))
        if len(self._single) < 2:
            return
        # Process the previous sample now that its period is known.
        (t0, force, torque, frame), (t1, *_rest) = self._single[0], self._single[1]
        self._single = self._single[1:]
        dt = self.single_sample_period or (t1 - t0)
        batch = WrenchBatch(sample_period=float(dt), force_x=[force[0]], force_y=[force[1]],
                            force_z=[force[2]], torque_x=[torque[0]], torque_y=[torque[1]],
                            torque_z=[torque[2]])
        batch.header.frame_id = frame
        batch.header.stamp = seconds_to_stamp(t0)
        self.on_batch(batch)

    def on_batch(self, msg: WrenchBatch) -> None:
        if self.model is None:
            return
        if self._deferred or self._waits(msg):
            self._deferred.append((msg, time.monotonic()))   # in order once it is ready
            self._drain()
            return
        self._process(msg)

    def _process(self, msg: WrenchBatch) -> None:
        n = len(msg.force_x)
        dt = float(msg.sample_period)
        reason = None
        if msg.header.frame_id not in (self.dyn_frame, FIXTURE_FRAME):
            reason = (f'wrench batch from undeclared frame {msg.header.frame_id!r} rejected '
                      f'(config: {self.dyn_frame!r} or {FIXTURE_FRAME!r})')
        elif n == 0 or len(msg.force_y) != n or len(msg.force_z) != n:
            reason = 'wrench batch with empty or unequal force arrays rejected'
        elif not dt > 0:
            reason = f'wrench batch with sample_period {dt} rejected'
        if reason is None:
            force = np.column_stack((msg.force_x, msg.force_y, msg.force_z))
            torque = None
            if len(msg.torque_x):
                if not len(msg.torque_x) == len(msg.torque_y) == len(msg.torque_z) == n:
                    reason = 'wrench batch with torque arrays of the wrong length rejected'
                else:
                    torque = np.column_stack((msg.torque_x, msg.torque_y, msg.torque_z))
            if reason is None and (not np.all(np.isfinite(force))
                                   or (torque is not None and not np.all(np.isfinite(torque)))):
                reason = 'wrench batch with NaN/inf samples rejected'
        stamp = stamp_to_seconds(msg.header.stamp)
        first_interval = None
        if reason is None and self.next_stamp is not None:
            gap = stamp - self.next_stamp
            if gap < -GAP_TOLERANCE * dt:
                reason = (f'out-of-order wrench batch rejected: stamp {stamp:.6f} s is before '
                          f'the expected {self.next_stamp:.6f} s')
            elif gap > GAP_TOLERANCE * dt:
                if gap > self.max_gap:
                    self.diagnostics.set(WARN, f'gap of {gap:.3f} s in the wrench stream: '
                                         f'prediction restarted from rest')
                    for integ in self.integrators.values():
                        integ.reset()
                else:
                    first_interval = gap + dt
        if reason is not None:
            self.diagnostics.set(WARN, reason)
            return
        if self.dyn_frame != FIXTURE_FRAME and msg.header.frame_id == self.dyn_frame:
            force = force @ self.dyn_rotation.T
            if torque is not None:
                torque = torque @ self.dyn_rotation.T
        with self._lock:
            model = self.model
            integ = self.integrators.get(dt)
            if integ is None:
                integ = dynamics.StreamingIntegrator(dt)
                integ.set_system(model.mass_matrix, model.velocity_matrix,
                                 model.stiffness_matrix)
                self.integrators[dt] = integ
            if self.track is not None and len(self.track):
                point = self.track.at(stamp + dt * np.arange(n))
            elif self.machining_point is not None:
                point = self.machining_point
            else:
                point = model.mass_state.center_of_mass
            load = model.generalized_force(force, torque, point)
            q, v, a = integ.step(load, first_interval)
        self.next_stamp = stamp + n * dt
        out = WorkpieceMotionBatch(sample_period=dt)
        out.header.stamp = msg.header.stamp
        out.header.frame_id = FIXTURE_FRAME
        out.dx, out.dy, out.dz, out.rx, out.ry, out.rz = (float_array(q[:, j]) for j in range(6))
        self.motion_pub.publish(out)
        if self.acc_position is not None:
            acc = dynamics.accelerometer_acceleration(self.acc_position,
                                                      model.mass_state.center_of_mass, v, a)
            acc = acc @ self.acc_rotation               # fixture -> accelerometer frame
            pred = AccelBatch(sample_period=dt)
            pred.header.stamp = msg.header.stamp
            pred.header.frame_id = self.acc_frame
            pred.accel_x, pred.accel_y, pred.accel_z = (float_array(acc[:, j]) for j in range(3))
            self.accel_pub.publish(pred)
        if self.diagnostics.level == WARN and 'rejected' in self.diagnostics.message:
            self.diagnostics.set(OK, 'wrench stream accepted again', log=False)


main = DynamicsNode.main


if __name__ == '__main__':
    main()
