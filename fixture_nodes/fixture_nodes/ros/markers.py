"""The 3D view as ROS messages: frames as tf2_msgs/TFMessage, the scene of
:mod:`fixture_nodes.analysis.scene` as visualization_msgs/MarkerArray. Nothing physical."""

from __future__ import annotations

import copy

from builtin_interfaces.msg import Duration, Time
from geometry_msgs.msg import Point, Pose, Quaternion, TransformStamped, Vector3
import numpy as np
from std_msgs.msg import ColorRGBA, Header
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from fixture_nodes.analysis.scene import colour, ContactView, STATES
from fixture_nodes.model.frames import FIXTURE, Transform

TOOL_COLOUR = (0.55, 0.55, 0.60, 0.9)
PATH_COLOUR = (0.20, 0.45, 0.95, 0.9)
TEXT_COLOUR = (1.0, 1.0, 1.0, 1.0)


def tf_message(transforms: list[Transform], stamp: Time) -> TFMessage:
    """The transforms, all stamped ``stamp``."""
    msg = TFMessage()
    for t in transforms:
        ts = TransformStamped(child_frame_id=t.child)
        ts.header.stamp, ts.header.frame_id = stamp, t.parent
        ts.transform.translation.x, ts.transform.translation.y, ts.transform.translation.z = (
            float(v) for v in t.translation)
        q = t.quaternion
        r = ts.transform.rotation
        r.x, r.y, r.z, r.w = (float(v) for v in q)
        msg.transforms.append(ts)
    return msg


# A Marker's constructor builds its dozen sub-messages one import and setter at a time
# (20 us; a scene has 25 markers, drawn 20 times per s of data): the scene keeps its markers
# between draws (:class:`SceneMarkers`), each built once from this template (a shallow copy,
# then new sub-messages for every field it sets); a draw sets only what changed. Texture and
# mesh_file, which no marker here uses, stay the template's (empty; never written).
_TEMPLATE = Marker(action=Marker.ADD, frame_locked=False)


def _marker(ns: str, marker_id: int, kind: int, rgba, frame: str = FIXTURE) -> Marker:
    m = copy.copy(_TEMPLATE)
    m.ns, m.id, m.type = ns, marker_id, kind
    m.header = Header(frame_id=frame)
    m.pose = Pose(orientation=Quaternion(w=1.0))
    m.scale = Vector3()
    m.color = _rgba(rgba)
    m.lifetime = Duration()
    m.points, m.colors, m.uv_coordinates = [], [], []
    return m


def _rgba(rgba) -> ColorRGBA:
    return ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]), a=float(rgba[3]))


def _point(p) -> Point:
    return Point(x=float(p[0]), y=float(p[1]), z=float(p[2]))


_STATE_COLOURS = {state: colour(state) for state in STATES}


class SceneMarkers:
    """The scene of one cell as a visualization_msgs/MarkerArray, kept between draws: every
    contact as a sphere coloured by its state with a label, its force as an arrow
    (``force_scale`` [m/N]), the tool as a cylinder above its tip, the rest of the path as
    a line and the clamp setpoints [N] beside the clamps.

    The markers are built once per contact (again when the contacts or ``contact_radius``
    [m], which sizes them, change) and each :meth:`draw` sets what changes (stamp, colours,
    texts, forces, tool, path): the array it returns is the same object each time, valid
    until the next draw (publish it before; rclpy serialises on publish), and its markers
    share sub-messages (one header per draw)."""

    def __init__(self, tool_length: float = 0.03):
        self.tool_length = tool_length      # [m]
        self.array = MarkerArray()
        self._contacts: list[tuple[Marker, Marker, Marker]] = []
        self._drawn: tuple[np.ndarray, float] | None = None    # positions, radius
        self._colours = {s: _rgba(c) for s, c in _STATE_COLOURS.items()}
        self._tool = _marker('tool', 0, Marker.CYLINDER, TOOL_COLOUR)
        self._path = _marker('tool_path', 0, Marker.LINE_STRIP, PATH_COLOUR)
        self._setpoints: list[Marker] = []

    def _contact_markers(self, contacts: list[ContactView], r: float) -> None:
        """(Re)build the contacts' markers when the contacts, their positions or the
        radius ``r`` [m] change."""
        positions = np.array([c.position for c in contacts], dtype=float).reshape(-1, 3)
        if self._drawn is not None and self._drawn[1] == r and \
                positions.shape == self._drawn[0].shape and \
                np.array_equal(positions, self._drawn[0]):
            return
        self._contacts = []
        for i, c in enumerate(contacts):
            sphere = _marker('contacts', i, Marker.SPHERE, colour('stick'))
            sphere.pose.position = _point(c.position)
            sphere.scale.x = sphere.scale.y = sphere.scale.z = 2 * r
            label = _marker('contact_labels', i, Marker.TEXT_VIEW_FACING, TEXT_COLOUR)
            label.pose.position = _point(c.position + np.array([0.0, 0.0, 2.5 * r]))
            label.scale.z = 1.2 * r
            # The force the element applies, drawn to end at the contact point.
            arrow = _marker('contact_forces', i, Marker.ARROW, colour('stick'))
            arrow.scale.x, arrow.scale.y, arrow.scale.z = 0.25 * r, 0.5 * r, 0.8 * r
            self._contacts.append((sphere, label, arrow))
        self._path.scale.x = 0.2 * r
        self._drawn = (positions, r)

    def draw(self, contacts: list[ContactView], stamp: Time, *, contact_radius: float,
             force_scale: float, tool_position=None, tool_diameter: float = 0.01,
             remaining_path=None,
             setpoints: dict[str, float] | None = None, setpoint_pass: int | None = None,
             provisional: bool = False) -> MarkerArray:
        """The array for ``contacts`` at ``stamp`` (``provisional``: the setpoints are the
        planner's first plan, its final plan follows)."""
        self._contact_markers(contacts, contact_radius)
        header = Header(stamp=stamp, frame_id=FIXTURE)
        markers = []
        for c, (sphere, label, arrow) in zip(contacts, self._contacts, strict=True):
            rgba = self._colours[c.state]
            sphere.header = label.header = arrow.header = header
            sphere.color = arrow.color = rgba
            label.text = c.text
            arrow.points = [_point(c.position - force_scale * c.force),
                            sphere.pose.position]
            markers += (sphere, label, arrow)
        if tool_position is not None:
            tool = self._tool
            tool.header = header
            tip = np.asarray(tool_position, dtype=float)
            tool.pose.position = _point(tip + np.array([0.0, 0.0, self.tool_length / 2]))
            tool.scale.x = tool.scale.y = float(tool_diameter)
            tool.scale.z = self.tool_length
            markers.append(tool)
        path = self._path
        path.header = header
        if remaining_path is not None and len(remaining_path) >= 2:
            path.action = Marker.ADD
            path.points = [_point(p) for p in remaining_path]
        else:
            path.action, path.points = Marker.DELETE, []
        markers.append(path)
        if setpoints:
            by_name = {c.name: c for c in contacts}
            tags = ([f'pass {setpoint_pass}'] if setpoint_pass is not None else []) + (
                ['first plan'] if provisional else [])
            where = f' ({", ".join(tags)})' if tags else ''
            for j, (name, force) in enumerate(setpoints.items()):
                if name not in by_name:
                    continue
                while len(self._setpoints) <= j:
                    self._setpoints.append(_marker('clamp_setpoints', len(self._setpoints),
                                                   Marker.TEXT_VIEW_FACING, PATH_COLOUR))
                text = self._setpoints[j]
                text.header = header
                text.pose.position = _point(by_name[name].position + np.array(
                    [0.0, 0.0, -2.5 * contact_radius]))
                text.scale.z = 1.2 * contact_radius
                text.text = f'{name} setpoint{where}: {force:.0f} N'
                markers.append(text)
        self.array.markers = markers
        return self.array


def scene_markers(contacts: list[ContactView], stamp: Time, *, contact_radius: float,
                  force_scale: float, tool_position=None, tool_diameter: float = 0.01,
                  tool_length: float = 0.03, remaining_path=None,
                  setpoints: dict[str, float] | None = None,
                  setpoint_pass: int | None = None, provisional: bool = False) -> MarkerArray:
    """One array of the scene (:class:`SceneMarkers`), not kept: a caller that draws the
    same contacts many times keeps a :class:`SceneMarkers`."""
    return SceneMarkers(tool_length).draw(
        contacts, stamp, contact_radius=contact_radius, force_scale=force_scale,
        tool_position=tool_position, tool_diameter=tool_diameter,
        remaining_path=remaining_path, setpoints=setpoints, setpoint_pass=setpoint_pass,
        provisional=provisional)
