"""geometry_node: material removal tracked along the tool path (thesis Sections 3.5, 5.3).

Subscribes ``/cell/tool/path`` (fixture_msgs/ToolPath, transient local) and
``/cell/tool/position`` (geometry_msgs/PointStamped, tool tip in ``fixture``); publishes
``/cell/workpiece/mass_properties`` (fixture_msgs/MassProperties, transient local, when the
schedule row changes and every ``heartbeat`` s of data time, stamped with the tool position
that reached the row, with the engagement of the increment being cut), a throttled
``/cell/workpiece/mesh`` (visualization_msgs/Marker, TRIANGLE_LIST) and ``/diagnostics``.
The schedule of mass properties is computed once per path in a worker thread (cached on
disk, so a restarted node resumes without recomputing); all geometry is
:mod:`fixture_nodes.model.machining.geometry` (the schedule, the part as cut), the rows
the tool reaches :class:`fixture_nodes.model.stream.geometry.GeometryStream`.
"""

from __future__ import annotations

import threading

from geometry_msgs.msg import Point, PointStamped
import numpy as np
from rclpy.callback_groups import MutuallyExclusiveCallbackGroup
from visualization_msgs.msg import Marker

from fixture_msgs.msg import MassProperties
from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.model.frames import WORKPIECE
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.solids import GeometryError
from fixture_nodes.model.stream import inputs
from fixture_nodes.model.stream.geometry import GeometryStream
from fixture_nodes.ros import (
    CellNode,
    ERROR,
    input_qos,
    LATCHED,
    mass_properties_msg,
    ns_to_stamp,
    OK,
    ParameterSchema,
    STATE,
    toolpath_from_msg,
    WARN,
)


class GeometryNode(CellNode):

    # One executor thread: the schedule and the mesh are built in worker threads, and
    # rclpy's multi-threaded executor costs ~10 ms of overhead a callback.
    executor_threads = 1

    def __init__(self, **kwargs):
        super().__init__('geometry_node', 'material removal', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.config = self.load_fixture_config()

        self._lock = threading.Lock()
        self.path = None
        self.schedule = None
        self.tracker = None             # the GeometryStream of the current path
        self.pending_positions: list = []   # positions received before the schedule
        self.positions_taken = 0        # tool positions taken (a replay waits for all)
        self.rows_published = 0         # mass properties published
        self.last_row = None
        self.last_row_stamp = 0         # [ns] data time at which the tool reached last_row
        self._workpiece = None          # the part as cut, for the mesh
        self._mesh_row = None
        self._mesh_thread = None
        self._build_thread = None
        self._path_digest = None

        self.mass_pub = self.create_publisher(MassProperties, 'cell/workpiece/mass_properties',
                                              STATE)
        self.mesh_pub = self.create_publisher(Marker, 'cell/workpiece/mesh', LATCHED)
        self.create_subscription(ToolPathMsg, 'cell/tool/path', self.on_path, LATCHED)
        self.create_subscription(PointStamped, 'cell/tool/position', self.on_position,
                                 input_qos(self.position_qos))
        self._mesh_group = MutuallyExclusiveCallbackGroup()
        self._mesh_timer = None
        self._reset_mesh_timer()
        if self.config is not None:
            self.diagnostics.set(OK, 'waiting for /cell/tool/path', config=self.config.name)

    # --- parameters --------------------------------------------------------------------

    def on_parameters_changed(self, names: set[str]) -> None:
        """Post-set: the validated values take effect."""
        if 'max_distance' in names and self.tracker is not None:
            self.tracker.tracker.max_distance = self.max_distance
        if 'mesh_period' in names:
            self._reset_mesh_timer()

    def _reset_mesh_timer(self) -> None:
        if self._mesh_timer is not None:
            self.destroy_timer(self._mesh_timer)
            self._mesh_timer = None
        if self.mesh_period > 0:
            self._mesh_timer = self.create_timer(self.mesh_period, self.publish_mesh,
                                                 callback_group=self._mesh_group)

    # --- tool path -> schedule ---------------------------------------------------------

    def destroy_node(self) -> None:
        # Worker threads left running into interpreter shutdown crash it inside manifold3d.
        for thread in (self._build_thread, self._mesh_thread):
            if thread is not None:
                thread.join(timeout=60.0)
        super().destroy_node()

    def on_path(self, msg: ToolPathMsg) -> None:
        if self.config is None:
            return
        try:
            path = toolpath_from_msg(msg)
        except ValueError as exc:
            self.diagnostics.set(ERROR, f'tool path refused: {exc}')
            return
        if path.digest() == self._path_digest:
            return                                   # the same path again (latched resend)
        self._path_digest = path.digest()
        self.diagnostics.set(OK, f'computing the material removal schedule of '
                             f'{path.operation_id!r} ({len(path.x)} waypoints)')
        stamp = inputs.stamp_ns(msg.header.stamp)
        self._build_thread = threading.Thread(target=self._build, args=(path, stamp),
                                              daemon=True)
        self._build_thread.start()

    def _build(self, path, stamp: int) -> None:
        """The schedule of ``path`` (its message stamped ``stamp`` [ns]: the data time of
        the uncut part's mesh)."""
        try:
            schedule, cached = geo.cached_schedule(
                self.config, path, self.increment or None, self.facet_tolerance,
                self.cache_dir or None)
        except GeometryError as exc:
            self.diagnostics.set(ERROR, f'tool path refused before cutting: {exc}')
            return
        except Exception as exc:      # keep the node alive; the reason goes to diagnostics
            self.diagnostics.set(ERROR, f'material removal failed: {exc!r}')
            return
        level = WARN if schedule.warnings else OK
        note = f'; {"; ".join(schedule.warnings)}' if schedule.warnings else ''
        self.diagnostics.set(level, f'schedule of {len(schedule)} increments '
                             f'{"loaded from cache" if cached else "computed"}{note}',
                             increments=len(schedule), from_cache=cached,
                             operation=path.operation_id)
        with self._lock:
            self.path = path
            self.schedule = schedule
            self.tracker = GeometryStream(schedule, path.tool.diameter, self.max_distance,
                                          self.heartbeat)
            self._workpiece = geo.InProcessWorkpiece(
                self.config, schedule, geo.tool_points(path.tool, self.facet_tolerance))
            self.last_row, self.last_row_stamp = 0, stamp
            pending, self.pending_positions = self.pending_positions, []
        for stamp, p in pending:                # in order, as if they had come now
            self._track(stamp, p)

    # --- tool position -> row ----------------------------------------------------------

    def on_position(self, msg: PointStamped) -> None:
        self.positions_taken += 1
        try:
            stamp, p = inputs.tool_position(msg)
        except inputs.InputError as exc:
            self.diagnostics.set(WARN, f'{self.resolve_topic_name("cell/tool/position")} '
                                 f'rejected: {exc}')
            return
        with self._lock:
            if self.tracker is None:
                if len(self.pending_positions) < 1_000_000:
                    self.pending_positions.append((stamp, p))
                return
        self._track(stamp, p)

    def _track(self, stamp: int, p: np.ndarray) -> None:
        with self._lock:        # one writer at a time: rows are published in order
            rows, distance = self.tracker.add_position(stamp, p)
            for r in rows:
                self.last_row, self.last_row_stamp = r.row, r.stamp
                self._publish_row(r.row, ns_to_stamp(r.stamp), r.engagement)
        if distance > self.max_distance:
            self.diagnostics.set(WARN, f'tool position {np.round(p * 1e3, 2).tolist()} mm is '
                                 f'{distance * 1e3:.1f} mm from the path: not used',
                                 distance_m=f'{distance:.4g}')
        elif self.diagnostics.level == WARN and 'from the path' in self.diagnostics.message:
            self.diagnostics.set(OK, 'tool back on the path')

    def _publish_row(self, row: int, stamp, engagement) -> None:
        s = self.schedule
        self.mass_pub.publish(mass_properties_msg(s, row, stamp, engagement))
        self.rows_published += 1
        self.diagnostics.values.update(row=str(row), pass_index=str(int(s.pass_index[row])),
                                       removed_fraction=f'{s.removed_fraction[row]:.5f}',
                                       mass_kg=f'{s.mass[row]:.4f}')

    # --- mesh --------------------------------------------------------------------------

    def publish_mesh(self) -> None:
        """Timer: the mesh of the part as cut so far, built in a worker thread (the booleans
        over a long path take seconds and must not hold up the executor)."""
        if self._mesh_thread is not None and self._mesh_thread.is_alive():
            return
        with self._lock:
            row, stamp, schedule = self.last_row, self.last_row_stamp, self.schedule
        if schedule is None or row is None or row == self._mesh_row:
            return
        self._mesh_thread = threading.Thread(target=self._build_mesh,
                                             args=(row, stamp, schedule), daemon=True)
        self._mesh_thread.start()

    def _build_mesh(self, row: int, stamp: int, schedule) -> None:
        """The part as cut to ``row``, in the ``workpiece`` frame (it moves with the
        predicted pose on /tf), stamped with the data time [ns] the tool reached the row."""
        with self._lock:
            if schedule is not self.schedule:
                return
            workpiece = self._workpiece
        solid = workpiece.cut_to(row)       # one mesh thread at a time (publish_mesh)
        with self._lock:
            if schedule is not self.schedule:      # a new path meanwhile
                return
        self._mesh_row = row
        mesh = solid.to_mesh()
        verts = np.asarray(mesh.vert_properties)[:, :3]
        tris = np.asarray(mesh.tri_verts)
        marker = Marker(ns='workpiece', id=0, type=Marker.TRIANGLE_LIST, action=Marker.ADD)
        marker.header.frame_id = WORKPIECE
        marker.header.stamp = ns_to_stamp(stamp)
        marker.pose.orientation.w = 1.0
        marker.scale.x = marker.scale.y = marker.scale.z = 1.0
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = 0.7, 0.75, 0.8, 1.0
        marker.points = [Point(x=float(v[0]), y=float(v[1]), z=float(v[2]))
                         for v in verts[tris.ravel()]]
        try:
            self.mesh_pub.publish(marker)
        except Exception:   # noqa: BLE001 - the node was destroyed while the mesh was built
            pass


main = GeometryNode.main


if __name__ == '__main__':
    main()

