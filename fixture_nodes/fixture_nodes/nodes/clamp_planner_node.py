"""clamp_planner_node: minimum clamp forces per pass (thesis Ch. 7) as a service.

Serves ``/cell/clamps/recommend`` (fixture_msgs/srv/RecommendClamps). Every request is
answered: the (coroutine) service callback, in a reentrant callback group, checks the
request and puts it on a bounded queue (``queue_depth``) that one worker thread answers in
order; the callback awaits its answer, so the executor, single- or multi-threaded, goes on
with the node's other callbacks (and takes the next requests) while it searches. When the
queue is full the reply is immediate: ``success: false``, ``busy: N requests queued``. The
service's QoS keeps all requests (the default keeps 10, and a burst of more was lost).
The search is :mod:`fixture_nodes.model.clamping`, ``method``: ray (with its global
safeguard) or pso. Subscribes the latched
``/cell/tool/path`` (passes after the first need the geometry schedule of the path),
``/cell/tool/position`` (which pass and move the tool is on),
``/cell/workpiece/mass_properties`` (the pass being cut, from the geometry node) and
``/cell/dynamometer/wrench_batch`` (the measured cutting force).

Dynamic clamping: when the tool enters pass k the node plans pass k + 1 in its worker
thread and publishes ``/cell/clamps/setpoints`` while the tool is still on pass k: first
the boundary search's plan (``provisional: true``; stable, a local optimum, about a sixth
of the search), then the safeguarded plan of the same pass and stamp (``provisional:
false``), which supersedes it and is never of a larger norm. The service answers with the
safeguarded plans only. When
the tool leaves the cutting move of pass k, the cutting coefficients are fitted by least
squares to the forces measured on the last ``fit_passes`` passes
(:func:`fixture_nodes.model.machining.coefficient_fit.fit_measured_forces`, tooth phase
estimated per segment), published latched on ``/cell/clamps/cutting_coefficients``
(fixture_msgs/CuttingCoefficients; the preset before any cut), and pass k + 1 is planned
again with them. The loads of later passes use the last accepted fit; a fit whose
residual exceeds ``max_fit_residual`` or whose coefficients are not positive is reported
(WARN) and not used. ``recorded_bag`` / ``recorded_pass``: plan that pass on the wrench
recorded in a bag (e.g. the same pass of a part cut before) instead of the force model.
Which pass is cut and the steady-cut segments of the fit are
:mod:`fixture_nodes.model.clamping.passes`; this module translates.
"""

from __future__ import annotations

from collections.abc import Callable
import copy
import dataclasses
import math
import queue
import threading
import time

from geometry_msgs.msg import PointStamped
import numpy as np
from rclpy.callback_groups import ReentrantCallbackGroup
from rclpy.qos import HistoryPolicy, qos_profile_services_default
from rclpy.task import Future

from fixture_msgs.msg import (
    ClampSetpoints,
    ContactMargins,
    CuttingCoefficients,
    MassProperties,
    WrenchBatch,
)
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_msgs.srv import RecommendClamps
from fixture_nodes.bag.io import read_recorded_force
from fixture_nodes.model.clamping import (
    ClampPlan,
    ClampProblem,
    ForceSegmentCollector,
    optimize_clamps,
    pass_load,
    PassEvents,
    PassTracker,
)
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.coefficient_fit import fit_measured_forces
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.machining.solids import GeometryError
from fixture_nodes.model.stream import inputs
from fixture_nodes.ros import (
    CellNode,
    ERROR,
    FIXTURE_FRAME,
    LATCHED,
    ns_to_stamp,
    OK,
    ParameterSchema,
    stamp_to_seconds,
    STREAM,
    toolpath_from_msg,
    WARN,
)


class ClampPlannerNode(CellNode):

    executor_threads = 2       # the service has its own callback group

    def __init__(self, **kwargs):
        super().__init__('clamp_planner_node', 'clamp planning', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        try:
            self.condition = MillingCondition.from_operation(self.config.operation)
        except (ValueError, AttributeError) as exc:
            self.diagnostics.set(ERROR, f'cannot plan: {exc}')
            self.config = None
            return
        self.dyn_frame = self.config.sensors['dynamometer'].frame_id \
            if 'dynamometer' in self.config.sensors else FIXTURE_FRAME
        self.dyn_rotation = self.config.sensors['dynamometer'].rotation \
            if 'dynamometer' in self.config.sensors else np.eye(3)
        self.record = None
        if self.recorded_bag:
            try:
                self.record = read_recorded_force(self.recorded_bag, self.config)
            except (OSError, ValueError) as exc:
                self.diagnostics.set(ERROR, f'recorded_bag refused: {exc}')
                return
        self.path = None
        self.schedule = None
        # Of the current path (None before the first): the pass and move the tool is on,
        # and the forces measured on each pass. Both are replaced, under the lock, by a new
        # path; the worker thread reads them too.
        self.tracker: PassTracker | None = None
        self.forces: ForceSegmentCollector | None = None
        self._version = 0              # coefficient version, bumped by each accepted fit
        self._planned: dict[int, int] = {}
        self._lock = threading.Lock()
        self._tasks: queue.Queue = queue.Queue()
        self.published_setpoints = 0
        self.planning = False           # the worker is on a task
        self.setpoints_pub = self.create_publisher(ClampSetpoints, 'cell/clamps/setpoints',
                                                   LATCHED)
        self.coefficients_pub = self.create_publisher(
            CuttingCoefficients, 'cell/clamps/cutting_coefficients', LATCHED)
        self._publish_coefficients(None)
        self.create_subscription(ToolPathMsg, 'cell/tool/path', self.on_path, LATCHED)
        self.create_subscription(MassProperties, 'cell/workpiece/mass_properties',
                                 self.on_mass_properties, LATCHED)
        self.create_subscription(PointStamped, 'cell/tool/position', self.on_position, STREAM)
        self.create_subscription(WrenchBatch, 'cell/dynamometer/wrench_batch', self.on_wrench,
                                 STREAM, view=True)
        self.create_subscription(ContactMargins, 'cell/contacts/margins', self.on_margins,
                                 STREAM, view=True)
        self._stable = True             # the last margins window was stable
        # Requests waiting for the service worker: (passes, lower, upper, future).
        self._requests: queue.Queue = queue.Queue(maxsize=self._p('queue_depth'))
        qos = copy.copy(qos_profile_services_default)
        qos.history = HistoryPolicy.KEEP_ALL
        # Reentrant: an awaiting callback holds its group until answered, and a mutually
        # exclusive group would leave the other requests in the middleware.
        self.create_service(RecommendClamps, 'cell/clamps/recommend', self.on_request,
                            qos_profile=qos, callback_group=ReentrantCallbackGroup())
        threading.Thread(target=self._work, daemon=True).start()
        threading.Thread(target=self._serve, daemon=True).start()
        self.diagnostics.set(OK, 'ready', coefficients=self.condition.coefficients.source)

    def _p(self, name: str):
        """Current value of a run-time parameter (set_parameters takes effect at once)."""
        return self.get_parameter(name).value

    # --- inputs --------------------------------------------------------------------------

    def on_path(self, msg: ToolPathMsg) -> None:
        try:
            path = toolpath_from_msg(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'tool path refused: {exc}')
            return

        def build():
            try:
                schedule = geo.build_schedule(self.config, path, increment=1.0)
            except GeometryError as exc:
                self.diagnostics.set(ERROR, f'tool path refused: {exc}')
                return
            with self._lock:        # a new operation: its passes start again at 1
                self.path, self.schedule = path, schedule
                self.tracker = PassTracker(path, schedule)
                self.forces = ForceSegmentCollector(path, self.condition)
            self._tasks.put(('new path', 0, 0))
            self.diagnostics.set(OK, f'schedule of {int(schedule.pass_index.max())} passes '
                                 'ready')
        threading.Thread(target=build, daemon=True).start()

    def on_mass_properties(self, msg: MassProperties) -> None:
        with self._lock:
            if self.tracker is None:
                return
            events = self.tracker.pass_reported(msg.pass_index)
        self._queue(events, inputs.stamp_ns(msg.header.stamp))

    def on_position(self, msg: PointStamped) -> None:
        if msg.header.frame_id not in ('', FIXTURE_FRAME):
            return
        with self._lock:
            if self.tracker is None:
                return
            events = self.tracker.tool_at(np.array([msg.point.x, msg.point.y, msg.point.z]))
        self._queue(events, inputs.stamp_ns(msg.header.stamp))

    def on_wrench(self, msg: WrenchBatch) -> None:
        with self._lock:
            move = self.tracker.cutting_move if self.tracker is not None else None
            forces = self.forces
        if move is None:
            return                  # only the forces of cutting moves are fitted
        n = len(msg.force_x)
        if msg.header.frame_id not in (self.dyn_frame, FIXTURE_FRAME) or \
                len(msg.force_y) != n or len(msg.force_z) != n:
            self.diagnostics.set(WARN, 'wrench batch refused for the coefficient fit '
                                 f'(frame {msg.header.frame_id!r}, {n} samples)')
            return
        force = np.column_stack((msg.force_x, msg.force_y, msg.force_z))
        if msg.header.frame_id != FIXTURE_FRAME:
            force = force @ self.dyn_rotation.T
        try:
            with self._lock:
                forces.add(move, stamp_to_seconds(msg.header.stamp), float(msg.sample_period),
                           force)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'wrench batch refused for the coefficient fit: {exc}')

    def on_margins(self, msg: ContactMargins) -> None:
        """The alarm: when the contacts become unstable (a clamp losing pressure, a cut
        heavier than planned), the setpoints of the pass being cut are published again,
        stamped with the window's end: what the clamps must be set back to."""
        stable = bool(msg.stable)
        if self._stable and not stable:
            with self._lock:
                current = self.tracker.current_pass if self.tracker is not None else 0
            if current >= 1:
                self._tasks.put(('replan', current, inputs.stamp_ns(msg.header.stamp)))
        self._stable = stable

    # --- planning ------------------------------------------------------------------------

    def _queue(self, events: PassEvents, stamp: int) -> None:
        """The worker's tasks for what the tool did at data time ``stamp`` [ns]: when the
        cutting move of a pass is over, fit its forces (and re-plan the next pass); when the
        tool enters pass k, plan pass k + 1. The setpoints carry that stamp."""
        if events.cut_left is not None:
            self._tasks.put(('fit', events.cut_left, stamp))
        if events.entered is not None:
            self._tasks.put(('plan', events.entered + 1, stamp))

    def _work(self) -> None:
        """Worker thread: fits and plans in order, off the executor."""
        while True:
            kind, value, stamp = self._tasks.get()
            self.planning = True
            try:
                if kind == 'new path':
                    self._planned.clear()
                elif kind == 'fit':
                    if self._fit(value):
                        self._plan_ahead(value + 1, stamp)
                elif kind == 'replan':
                    self._planned.pop(value, None)
                    self._plan_ahead(value, stamp)
                else:
                    self._plan_ahead(value, stamp)
            except Exception as exc:  # noqa: BLE001 -- the worker must survive any failure
                self.diagnostics.set(ERROR, f'{kind} of pass {value} failed: {exc!r}')
            finally:
                self.planning = False

    def _plan_ahead(self, pass_index: int, stamp: int) -> None:
        if self.schedule is None or pass_index > int(self.schedule.pass_index.max()) or \
                self._planned.get(pass_index) == self._version:
            return
        self._planned[pass_index] = self._version
        start = time.monotonic()
        first: list[float] = []

        def provisional(sp: ClampSetpoints) -> None:
            self.setpoints_pub.publish(sp)
            self.published_setpoints += 1
            first.append(time.monotonic() - start)

        try:
            sp = self.plan(pass_index, None, None, stamp, provisional=provisional)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'pass {pass_index} not planned: {exc}')
            return
        self.setpoints_pub.publish(sp)
        self.published_setpoints += 1
        # Wall time of the search, for the operator: how far ahead of the pass it can plan.
        self.diagnostics.values.update(
            planned_pass=str(pass_index),
            first_plan_s=f'{first[0]:.3f}' if first else 'none (not stable)',
            plan_s=f'{time.monotonic() - start:.3f}')

    def _fit(self, pass_index: int) -> bool:
        """Fit the coefficients to the passes cut up to ``pass_index``; True if accepted."""
        if not self._p('fit_coefficients'):
            return False
        with self._lock:
            segments = [] if self.forces is None else self.forces.segments_for_fit(
                pass_index, self._p('fit_passes'), self._p('fit_segments_per_pass'))
        if not segments:
            self.diagnostics.set(WARN, f'no steady-cut forces measured on pass {pass_index}: '
                                 'coefficients not fitted')
            return False
        try:
            fit = fit_measured_forces(segments)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'coefficient fit after pass {pass_index} failed: {exc}')
            return False
        c = fit.coefficients
        values = dict(fit_residual=f'{fit.relative_residual:.4f}',
                      fit_condition_number=f'{fit.condition_number:.3g}',
                      fit_passes=','.join(map(str, fit.passes)), fit_samples=fit.samples)
        if not fit.relative_residual <= self._p('max_fit_residual') or c.ktc <= 0 or c.krc <= 0:
            self.diagnostics.set(WARN, f'coefficient fit after pass {pass_index} not used: '
                                 f'relative residual {fit.relative_residual:.3f} (max '
                                 f'{self._p("max_fit_residual"):g}), Ktc {c.ktc / 1e6:.1f}, Krc '
                                 f'{c.krc / 1e6:.1f} N/mm^2', **values)
            return False
        self.condition = dataclasses.replace(self.condition, coefficients=c)
        self._version += 1
        self._publish_coefficients(fit)
        self.diagnostics.set(OK, f'cutting coefficients fitted to passes '
                             f'{values["fit_passes"]}: Ktc {c.ktc / 1e6:.1f}, Krc '
                             f'{c.krc / 1e6:.1f}, Kac {c.kac / 1e6:.1f} N/mm^2, residual '
                             f'{fit.relative_residual:.3f}', coefficients=c.source, **values)
        return True

    def _publish_coefficients(self, fit) -> None:
        c = self.condition.coefficients
        msg = CuttingCoefficients(source=c.source, ktc=c.ktc, krc=c.krc, kac=c.kac, kte=c.kte,
                                  kre=c.kre, kae=c.kae, relative_residual=math.nan,
                                  condition_number=math.nan, samples=0)
        if fit is not None:
            msg.passes = list(fit.passes)
            msg.relative_residual = fit.relative_residual
            msg.condition_number = fit.condition_number
            msg.samples = fit.samples
        msg.header.stamp = ns_to_stamp(self.data_time)
        msg.header.frame_id = FIXTURE_FRAME
        self.coefficients_pub.publish(msg)

    def plan(self, pass_index: int, lower, upper, stamp: int | None = None,
             provisional: Callable[[ClampSetpoints], None] | None = None) -> ClampSetpoints:
        """ClampSetpoints of one pass (ValueError names an impossible request), stamped
        ``stamp`` [ns] (default: the latest data time the node has seen). ``provisional``
        (method ray) gets the boundary search's plan first when it is stable
        (``provisional: true``)."""
        clamps = self.config.clamps
        lower = np.array([e.force_range[0] for e in clamps]) if lower is None else lower
        upper = np.array([e.force_range[1] for e in clamps]) if upper is None else upper
        record = self.record if pass_index == self.recorded_pass else None
        load = pass_load(self.config, self.condition, pass_index, self.schedule
                         if pass_index > 1 else None, record=record)
        damping = self._p('damping_ratio')
        problem = ClampProblem(self.config, load, lower, upper, self._p('liftoff_margin'),
                               self._p('slip_margin'), self._p('mu_factor'),
                               damping_ratio=None if damping < 0 else damping)
        stamp = self.data_time if stamp is None else stamp

        def message(plan: ClampPlan, first: bool) -> ClampSetpoints:
            e = plan.evaluation
            sp = ClampSetpoints(pass_index=pass_index, clamp_name=[c.name for c in clamps],
                                force=plan.forces.tolist(), liftoff_margin=float(e.liftoff),
                                slip_margin=float(e.slip), feasible=bool(plan.feasible),
                                provisional=first)
            sp.header.stamp = ns_to_stamp(stamp)
            sp.header.frame_id = FIXTURE_FRAME
            return sp

        def first_plan(plan: ClampPlan) -> None:
            if plan.feasible and provisional is not None:
                provisional(message(plan, True))

        plan = optimize_clamps(problem, self._p('method'),
                               safeguard_points=self._p('safeguard_points'),
                               first_plan=first_plan)
        e = plan.evaluation
        sp = message(plan, False)
        if not plan.feasible:
            raise ValueError(f'no stable forces for pass {pass_index} within the bounds '
                             f'({e.kind} at {e.limiting}; best {np.round(plan.forces, 1)} N)')
        return sp

    def _serve(self) -> None:
        """Service worker thread: the queued requests in order, each answered through its
        future (whatever happens, so that no caller waits for ever)."""
        while True:
            passes, lower, upper, done = self._requests.get()
            try:
                done.set_result(([self.plan(p, lower, upper) for p in passes], ''))
            except ValueError as exc:
                done.set_result((None, str(exc)))
            except Exception as exc:  # noqa: BLE001 -- reported in the response
                done.set_result((None, f'planning failed: {exc!r}'))

    async def on_request(self, request, response):
        """The service: validation here, the search on the worker's queue, awaited (the
        executor serves the node's other callbacks meanwhile, even a single-threaded one);
        a full queue is an immediate busy reply."""
        n = len(self.config.clamps) if self.config else 0
        lower = np.asarray(request.lower_bound, dtype=float) if len(request.lower_bound) \
            else None
        upper = np.asarray(request.upper_bound, dtype=float) if len(request.upper_bound) \
            else None
        current = self.tracker.current_pass if self.tracker is not None else 0
        passes = [int(p) for p in request.pass_index] or [current + 1]
        if self.config is None:
            response.success, response.message = False, 'no fixture config'
            return response
        for name, b in (('lower_bound', lower), ('upper_bound', upper)):
            if b is not None and b.size != n:
                response.success = False
                response.message = f'{name} has {b.size} values for {n} clamps'
                return response
        done = Future(executor=self.executor)
        done.add_done_callback(lambda _: None)      # its task wakes the executor
        try:
            self._requests.put_nowait((passes, lower, upper, done))
        except queue.Full:
            response.success = False
            response.message = f'busy: {self._requests.qsize()} requests queued'
            return response
        setpoints, message = await done
        response.success, response.message = setpoints is not None, message
        if setpoints is not None:
            response.setpoints = setpoints
        return response


main = ClampPlannerNode.main


if __name__ == '__main__':
    main()
