"""view_node: the cell in 3D, for RViz and Foxglove: frames on /tf_static and /tf, the
contacts, forces, tool, path and clamp setpoints on ``/cell/markers``.

Publishes ``/tf_static`` (fixture -> dynamometer, accelerometer and one ``contact_<name>``
frame per locator and clamp, z along the inward normal; :mod:`fixture_nodes.model.frames`)
with the first fixture state, ``/tf`` fixture -> workpiece (the predicted pose, magnified
by ``magnification``) every ``pose_period`` of data time, and ``/cell/markers``
(visualization_msgs/MarkerArray) every ``marker_period`` of data time, peak-hold: each
array shows the worst margins of every window since the last array (a contact that lifted
off or slipped in any of them is red; no onset is missed, and a flickering alarm costs no
more arrays than a steady cut): every contact as a
sphere coloured by its margin (green; amber within ``amber_reserve`` of the limit; red
lift-off or macro-slip) with its name, the contact force as an arrow, the tool and the rest
of its path, and the clamp setpoints beside the clamps (what they show:
:mod:`fixture_nodes.analysis.scene`). The workpiece mesh is geometry_node's
``/cell/workpiece/mesh``, in the ``workpiece`` frame.

Every output is stamped with the data time it shows: a marker array with the end of the
last margins window it holds, with the fixture state, motion sample and tool position in
force then; a margins window waits for its motion sample (at most ``input_patience`` of wall time
after the inputs stop).
"""

from __future__ import annotations

import array
import bisect
import collections
import copy
import math
import time

from geometry_msgs.msg import PointStamped
import numpy as np
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from fixture_msgs.msg import ClampSetpoints, ContactMargins, FixtureState, WorkpieceMotionBatch
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.analysis.scene import contact_frames, contact_views, PathProgress
from fixture_nodes.model import frames
from fixture_nodes.model.stream import inputs
from fixture_nodes.model.stream.stability import criteria_builder, FixtureStateData
from fixture_nodes.ros import (
    CellNode,
    float_array,
    LATCHED,
    LOSSLESS,
    ns_to_stamp,
    OK,
    ParameterSchema,
    STATE,
    static_from_fixture_state,
    STREAM,
    toolpath_from_msg,
    WARN,
)
from fixture_nodes.ros.markers import SceneMarkers, tf_message, TransformMessage
from fixture_nodes.ros.qos import TF, TF_STATIC

MOTION_KEPT = 4.0       # [s] of data time of drawn windows kept (redrawn with setpoints)
# [s] of data time of motion kept ahead of the margins: the margins come later than the
# motion (the stability node works on it), by seconds of data in a fast replay; beyond this
# (no stability node) the oldest motion goes and its windows are drawn at rest.
MOTION_AHEAD = 30.0
POSITIONS_KEPT = 4.0    # [s] of tool positions kept


class ViewNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('view_node', '3D view', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        cfg = self.config
        self.names = [e.name for e in cfg.elements]
        self.roles = [e.role for e in cfg.elements]
        self.positions = np.array([e.position for e in cfg.elements], dtype=float)
        self.normals = np.array([e.normal for e in cfg.elements], dtype=float)
        self.frames = contact_frames(self.normals)
        self.force_criteria = criteria_builder(cfg, 'force')
        self.states: list[tuple[int, FixtureStateData, object]] = []  # by stamp
        self.state_stamps: list[int] = []     # [ns] of self.states
        self.motion: collections.deque = collections.deque()  # (t0, t_end, period, q)
        self.tool_stamps: list[int] = []
        self.tool_points: list[np.ndarray] = []
        self.waiting: collections.deque = collections.deque()   # margins without motion
        self.drawn: collections.deque = collections.deque()     # (end, margins, state, q)
        self.progress: PathProgress | None = None
        self.tool_diameter = cfg.operation.tool.diameter if cfg.operation and \
            cfg.operation.tool else 0.01
        self.setpoints: ClampSetpoints | None = None
        self.scene = SceneMarkers()
        self.pose_msg = TransformMessage()
        self._pose_index = -math.inf
        self._marker_index = -math.inf
        # The worst of the margins windows since the last array: (last window, liftoff,
        # slip, status), elementwise maxima [m], [N], state.
        self._held: tuple[ContactMargins, np.ndarray, np.ndarray, np.ndarray] | None = None
        self._margins_end = -math.inf     # [ns] end of the newest margins window
        self._static_sent = False
        self._last_input = time.monotonic()
        self.published = {'tf': 0, 'markers': 0}
        self.tf_pub = self.create_publisher(TFMessage, '/tf', TF)
        self.tf_static_pub = self.create_publisher(TFMessage, '/tf_static', TF_STATIC)
        self.markers_pub = self.create_publisher(MarkerArray, 'cell/markers', STREAM)
        self.create_subscription(FixtureState, 'cell/fixture/state', self.on_state, STATE)
        self.create_subscription(WorkpieceMotionBatch, 'cell/workpiece/motion_batch',
                                 self.on_motion, LOSSLESS, view=True)
        self.create_subscription(ContactMargins, 'cell/contacts/margins', self.on_margins,
                                 LOSSLESS, view=True)
        self.create_subscription(PointStamped, 'cell/tool/position', self.on_position,
                                 LOSSLESS)
        self.create_subscription(ToolPathMsg, 'cell/tool/path', self.on_path, LATCHED)
        self.create_subscription(ClampSetpoints, 'cell/clamps/setpoints', self.on_setpoints,
                                 LATCHED)
        # Draws what waits for its motion once the inputs stop: runs while windows wait or
        # are held, is cancelled when none do and restarted by the next input.
        self._tick = self.create_timer(max(0.01, self.input_patience / 2), self.on_tick)
        self.diagnostics.set(OK, 'waiting for /cell/fixture/state', log=False)

    # --- inputs ------------------------------------------------------------------------

    def on_state(self, msg: FixtureState) -> None:
        self._input_seen()
        if list(msg.contact_name) != self.names:
            self.diagnostics.set(WARN, f'fixture state for contacts {list(msg.contact_name)} '
                                 f'does not match the config {self.names}: ignored')
            return
        try:
            static, stiffness, cg, mu = static_from_fixture_state(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'fixture state ignored: {exc}')
            return
        stamp = inputs.stamp_ns(msg.header.stamp)
        data = FixtureStateData(static, stiffness, cg, mu)
        at = bisect.bisect_right(self.state_stamps, stamp)
        self.states.insert(at, (stamp, data, self.force_criteria(data)))
        self.state_stamps.insert(at, stamp)
        if not self._static_sent:
            self.tf_static_pub.publish(tf_message(frames.static_frames(self.config),
                                                  msg.header.stamp))
            self.tf_pub.publish(tf_message([frames.workpiece_pose(np.zeros(6), cg)],
                                           msg.header.stamp))
            self._static_sent = True
            self.diagnostics.set(OK, f'frames of {len(self.names)} contacts and '
                                 f'{len(self.config.sensors)} sensors on /tf_static',
                                 log=False)
        self._drain()

    def on_motion(self, msg: WorkpieceMotionBatch) -> None:
        self._input_seen()
        try:
            batch = inputs.motion_batch(msg)     # the stream nodes' reader, its checks
        except inputs.InputError as exc:
            self.diagnostics.set(WARN, f'motion batch ignored: {exc}')
            return
        q, t0, period_ns = batch.values, batch.stamp, batch.period * 1e9
        t_end = t0 + int(round((len(q) - 1) * period_ns))
        self.motion.append((t0, t_end, period_ns, q))
        self._prune_motion()
        index = math.floor(t_end / (self.pose_period * 1e9))
        if index > self._pose_index:
            self._pose_index = index
            state = self._state_at(t_end)
            if state is not None:
                pose = frames.workpiece_pose(q[-1], state[1].center_of_mass,
                                             self.magnification)
                self.tf_pub.publish(self.pose_msg(pose, t_end))
                self.published['tf'] += 1
        self._drain()

    def on_margins(self, msg: ContactMargins) -> None:
        self._input_seen()
        if list(msg.contact_name) != self.names:
            self.diagnostics.set(WARN, 'margins for other contacts than the config: ignored')
            return
        end = inputs.stamp_ns(msg.header.stamp)
        self._margins_end = max(self._margins_end, end)
        lift, slip = np.asarray(msg.liftoff), np.asarray(msg.slip)
        status = np.asarray(msg.status)
        if self._held is not None:
            _, held_lift, held_slip, held_status = self._held
            lift, slip = np.maximum(lift, held_lift), np.maximum(slip, held_slip)
            status = np.maximum(status, held_status)
        self._held = (msg, lift, slip, status)
        # Drawn with the first window of each marker_period of data time, holding the worst
        # of every window since the last array.
        index = math.floor(end / (self.marker_period * 1e9))
        if index > self._marker_index:
            self._marker_index = index
            self._release()
            self._drain()

    @property
    def held(self) -> bool:
        """Margins windows are held for the next array."""
        return self._held is not None

    def _release(self) -> None:
        """The held windows as one to draw: the last window's stamps with the maxima."""
        if self._held is None:
            return
        msg, lift, slip, status = self._held
        self._held = None
        shown = copy.copy(msg)
        shown.liftoff, shown.slip = float_array(lift), float_array(slip)
        shown.status = array.array('B', status.astype(np.uint8).tobytes())
        shown.stable = not bool(np.any(status != 0))
        self.waiting.append((inputs.stamp_ns(msg.header.stamp), shown))

    def on_position(self, msg: PointStamped) -> None:
        try:
            stamp, p = inputs.tool_position(msg)
        except inputs.InputError as exc:
            self.diagnostics.set(WARN, f'tool position ignored: {exc}')
            return
        at = bisect.bisect_right(self.tool_stamps, stamp)
        self.tool_stamps.insert(at, stamp)
        self.tool_points.insert(at, p)
        cut = bisect.bisect_left(self.tool_stamps, self.tool_stamps[-1] - POSITIONS_KEPT * 1e9)
        if cut > 0:
            del self.tool_stamps[:cut], self.tool_points[:cut]

    def on_path(self, msg: ToolPathMsg) -> None:
        try:
            path = toolpath_from_msg(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'tool path ignored: {exc}')
            return
        self.progress = PathProgress(path.points)
        self.tool_diameter = path.tool.diameter

    def on_setpoints(self, msg: ClampSetpoints) -> None:
        """The planner's setpoints apply from their stamp: the marker array of the window
        at that data time is drawn again with them (the planner answers after the fact). A
        provisional plan never replaces the final plan of the same pass and stamp."""
        held = self.setpoints
        if msg.provisional and held is not None and not held.provisional and \
                held.pass_index == msg.pass_index and held.header.stamp == msg.header.stamp:
            return
        self.setpoints = msg
        stamp = inputs.stamp_ns(msg.header.stamp)
        again = next((d for d in self.drawn if d[0] >= stamp), None)
        if again is not None:
            self._draw(*again, record=False)

    def _input_seen(self) -> None:
        # The tick is restarted only when it stopped (a reset per input cost ~1 % of the
        # executor thread in a fast replay).
        self._last_input = time.monotonic()
        if self._tick.is_canceled():
            self._tick.reset()

    def on_tick(self) -> None:
        if not self.waiting and self._held is None:
            self._tick.cancel()         # until the next input
            return
        if time.monotonic() - self._last_input > self.input_patience:
            self._release()             # the inputs stopped: the windows held last too
            self._drain(flush=True)

    # --- outputs -----------------------------------------------------------------------

    def _state_at(self, stamp: int):
        at = bisect.bisect_right(self.state_stamps, stamp)
        return self.states[at - 1] if at else (self.states[0] if self.states else None)

    def _prune_motion(self) -> None:
        """Drop the motion batches that no margins window still to come can need: those
        that end before the oldest window waiting or held (windows come in stamp order),
        and any more than MOTION_AHEAD of data time before the newest."""
        if self.waiting:
            needed = self.waiting[0][0]
        elif self._held is not None:
            needed = inputs.stamp_ns(self._held[0].header.stamp)
        else:
            needed = self._margins_end
        newest = self.motion[-1][1] if self.motion else -math.inf
        needed = max(needed, newest - MOTION_AHEAD * 1e9)
        while self.motion and self.motion[0][1] < needed:
            self.motion.popleft()

    def _motion_at(self, stamp: int) -> np.ndarray | None:
        for t0, t_end, period_ns, q in reversed(self.motion):
            if t0 <= stamp <= t_end:
                return q[min(len(q) - 1, int(round((stamp - t0) / period_ns)))]
        return None

    def _tool_at(self, stamp: int) -> np.ndarray | None:
        at = bisect.bisect_right(self.tool_stamps, stamp)
        return self.tool_points[at - 1] if at else None

    def _drain(self, flush: bool = False) -> None:
        """Draw the margins windows whose motion sample has come (all of them: ``flush``)."""
        while self.waiting:
            end, msg = self.waiting[0]
            q = self._motion_at(end)
            state = self._state_at(end)
            if (q is None or state is None) and not flush:
                return
            self.waiting.popleft()
            if state is not None:
                self._draw(end, msg, state, np.zeros(6) if q is None else q)
        self._prune_motion()

    def _draw(self, end: int, msg: ContactMargins, state, q: np.ndarray,
              record: bool = True) -> None:
        if record:
            self.drawn.append((end, msg, state, q))
            while self.drawn and self.drawn[0][0] < end - MOTION_KEPT * 1e9:
                self.drawn.popleft()
        _, data, criteria = state
        forces = criteria.contact_forces(q[None])[0]
        views = contact_views(self.names, self.roles, self.positions, self.normals, forces,
                              np.asarray(msg.liftoff), np.asarray(msg.slip),
                              np.asarray(msg.status), data.static.contact_deformation[:, 2],
                              data.static.normal_force, data.friction, self.amber_reserve,
                              frames=self.frames)
        tool = self._tool_at(end)
        remaining = None
        if tool is not None and self.progress is not None:
            self.progress.update(tool)
            remaining = self.progress.remaining(tool)
        setpoints = pass_index = None
        provisional = False
        if self.setpoints is not None and inputs.stamp_ns(self.setpoints.header.stamp) <= end:
            setpoints = dict(zip(self.setpoints.clamp_name, self.setpoints.force, strict=False))
            pass_index = int(self.setpoints.pass_index)
            provisional = bool(self.setpoints.provisional)
        # The array's CDR bytes, which rclpy publishes as they are (ros.markers: rclpy's
        # publish of the MarkerArray costs ~7 x more).
        self.markers_pub.publish(self.scene.serialised(
            views, ns_to_stamp(end), contact_radius=self.contact_radius,
            force_scale=self.force_scale, tool_position=tool, tool_diameter=self.tool_diameter,
            remaining_path=remaining, setpoints=setpoints, setpoint_pass=pass_index,
            provisional=provisional))
        self.published['markers'] += 1
        unstable = [v.name for v in views if v.state == 'unstable']
        self.diagnostics.values.update(markers=str(self.published['markers']),
                                       poses=str(self.published['tf']),
                                       red=', '.join(unstable) or 'none')


main = ViewNode.main


if __name__ == '__main__':
    main()
