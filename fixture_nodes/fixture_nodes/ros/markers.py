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

from fixture_nodes.analysis.scene import colour, ContactView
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
# (20 us; a scene has 25 markers, drawn at up to 100 Hz): a marker is a shallow copy of this
# one (3 us) with new sub-messages for every field it sets. Its texture and mesh_file, which
# no marker here uses, stay the template's (empty; never written).
_TEMPLATE = Marker(action=Marker.ADD, frame_locked=False)


def _marker(ns: str, marker_id: int, kind: int, stamp: Time, rgba, frame: str = FIXTURE,
            lifetime: float = 0.0) -> Marker:
    m = copy.copy(_TEMPLATE)
    m.ns, m.id, m.type = ns, marker_id, kind
    m.header = Header(stamp=stamp, frame_id=frame)
    m.pose = Pose(orientation=Quaternion(w=1.0))
    m.scale = Vector3()
    m.color = ColorRGBA(r=float(rgba[0]), g=float(rgba[1]), b=float(rgba[2]),
                        a=float(rgba[3]))
    m.lifetime = Duration(sec=int(lifetime), nanosec=int((lifetime % 1) * 1e9))
    m.points, m.colors, m.uv_coordinates = [], [], []
    return m


def _point(p) -> Point:
    return Point(x=float(p[0]), y=float(p[1]), z=float(p[2]))


def scene_markers(contacts: list[ContactView], stamp: Time, *, contact_radius: float,
                  force_scale: float, tool_position=None, tool_diameter: float = 0.01,
                  tool_length: float = 0.03, remaining_path=None,
                  setpoints: dict[str, float] | None = None,
                  setpoint_pass: int | None = None, provisional: bool = False) -> MarkerArray:
    """Every contact as a sphere coloured by its state with a label, its force as an arrow
    (``force_scale`` [m/N]), the tool as a cylinder above its tip, the rest of the path as
    a line and the clamp setpoints [N] beside the clamps (``provisional``: the planner's
    first plan, its final plan follows)."""
    out = MarkerArray()
    text_size = 1.2 * contact_radius
    for i, c in enumerate(contacts):
        sphere = _marker('contacts', i, Marker.SPHERE, stamp, colour(c.state))
        sphere.pose.position = _point(c.position)
        sphere.scale.x = sphere.scale.y = sphere.scale.z = 2 * contact_radius
        label = _marker('contact_labels', i, Marker.TEXT_VIEW_FACING, stamp, TEXT_COLOUR)
        label.pose.position = _point(c.position + np.array([0.0, 0.0, 2.5 * contact_radius]))
        label.scale.z = text_size
        label.text = c.text
        # The force the element applies, drawn to end at the contact point.
        arrow = _marker('contact_forces', i, Marker.ARROW, stamp, colour(c.state))
        arrow.points = [_point(c.position - force_scale * c.force), _point(c.position)]
        arrow.scale.x, arrow.scale.y, arrow.scale.z = (0.25 * contact_radius,
                                                       0.5 * contact_radius,
                                                       0.8 * contact_radius)
        out.markers.extend((sphere, label, arrow))
    if tool_position is not None:
        tool = _marker('tool', 0, Marker.CYLINDER, stamp, TOOL_COLOUR)
        tip = np.asarray(tool_position, dtype=float)
        tool.pose.position = _point(tip + np.array([0.0, 0.0, tool_length / 2]))
        tool.scale.x = tool.scale.y = tool_diameter
        tool.scale.z = tool_length
        out.markers.append(tool)
    path = _marker('tool_path', 0, Marker.LINE_STRIP, stamp, PATH_COLOUR)
    path.scale.x = 0.2 * contact_radius
    if remaining_path is not None and len(remaining_path) >= 2:
        path.points = [_point(p) for p in remaining_path]
    else:
        path.action = Marker.DELETE
    out.markers.append(path)
    if setpoints:
        by_name = {c.name: c for c in contacts}
        for j, (name, force) in enumerate(setpoints.items()):
            if name not in by_name:
                continue
            text = _marker('clamp_setpoints', j, Marker.TEXT_VIEW_FACING, stamp, PATH_COLOUR)
            text.pose.position = _point(by_name[name].position
                                        + np.array([0.0, 0.0, -2.5 * contact_radius]))
            text.scale.z = text_size
            tags = ([f'pass {setpoint_pass}'] if setpoint_pass is not None else []) + (
                ['first plan'] if provisional else [])
            where = f' ({", ".join(tags)})' if tags else ''
            text.text = f'{name} setpoint{where}: {force:.0f} N'
            out.markers.append(text)
    return out
