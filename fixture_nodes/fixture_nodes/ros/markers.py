"""The 3D view as ROS messages: frames as tf2_msgs/TFMessage, the scene of
:mod:`fixture_nodes.analysis.scene` as visualization_msgs/MarkerArray, or as the CDR bytes
of that array (what the view publishes). Nothing physical.

Why the view writes the array's CDR itself: rclpy's publish converts a message to C one
nested sub-message at a time (~1 us each; a scene of 28 markers has ~400 of them: 380 us
per array, the largest single cost of the fast replay); rosbags' serialize_cdr is no faster
(404 us) and no other Python serialiser of ROS 2 messages is kept. The markers' layout is
fixed, so :class:`SceneMarkers` writes little-endian XCDR1 as Fast DDS does (alignment
from the start of the payload, at most 8) with struct, the unchanging runs of each marker
cached, and rclpy's Publisher.publish sends bytes as they are (publish_raw). A test
asserts the bytes equal rclpy's serialize_message of the same array for every kind of
marker and change (but the padding, which Fast CDR leaves as the buffer was and this
writes as zeros) and that a subscriber receives the same array."""

from __future__ import annotations

import struct

from builtin_interfaces.msg import Time
from geometry_msgs.msg import Point, Pose, Quaternion, TransformStamped, Vector3
import numpy as np
from rclpy.serialization import deserialize_message
from std_msgs.msg import ColorRGBA, Header
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import Marker, MarkerArray

from fixture_nodes.analysis.scene import colour, ContactView, STATES
from fixture_nodes.model.frames import FIXTURE, Transform
from fixture_nodes.ros.convert import MessageTemplate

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


# The fields of a one-transform TFMessage written per pose (the frame names are constant).
POSE_FIELDS = {'transforms.0.header.stamp': 'time',
               **{f'transforms.0.transform.translation.{a}': 'float64' for a in 'xyz'},
               **{f'transforms.0.transform.rotation.{a}': 'float64' for a in 'xyzw'}}
_POSE_KEYS = [path.replace('.', '__') for path in POSE_FIELDS]


class TransformMessage:
    """A TFMessage of one transform, its CDR bytes kept and refilled for each pose
    (:class:`~fixture_nodes.ros.convert.MessageTemplate`): 4.2 us per pose warm, against
    17.3 us for the message filled and serialised by rclpy field by field. Returns what
    ``Publisher.publish`` takes; a new pair of frames makes a new template."""

    def __init__(self) -> None:
        self._frames: tuple[str, str] | None = None
        self._template: MessageTemplate | None = None

    def __call__(self, transform: Transform, stamp: int) -> bytes:
        """The serialised TFMessage of ``transform`` stamped ``stamp`` [ns]."""
        template = self._template
        if template is None or (transform.parent, transform.child) != self._frames:
            self._frames = (transform.parent, transform.child)
            msg = TFMessage(transforms=[TransformStamped(child_frame_id=transform.child)])
            msg.transforms[0].header.frame_id = transform.parent
            template = self._template = MessageTemplate(msg, POSE_FIELDS)
        values = [stamp, *np.asarray(transform.translation, dtype=float).tolist(),
                  *np.asarray(transform.quaternion, dtype=float).tolist()]
        return template.fill(**dict(zip(_POSE_KEYS, values, strict=True)))


def _rgba(rgba) -> tuple[float, float, float, float]:
    return (float(rgba[0]), float(rgba[1]), float(rgba[2]), float(rgba[3]))


_STATE_COLOURS = {state: _rgba(colour(state)) for state in STATES}
_TOOL, _PATH, _TEXT = _rgba(TOOL_COLOUR), _rgba(PATH_COLOUR), _rgba(TEXT_COLOUR)
_UP = np.array([0.0, 0.0, 1.0])
_ORIGIN = (0.0, 0.0, 0.0)

# One marker as drawn: ((ns, id, type, action, position (3,) [m], scale (3,), rgba (4,)),
# points ((3,) [m], ...), text). The orientation is the identity, the frame the fixture's.
Shape = tuple[tuple, tuple, str]


class SerialisedMarkers(bytes):
    """A visualization_msgs/MarkerArray as its CDR bytes (encapsulation header first):
    rclpy's Publisher.publish sends them as they are. Reads as the array where one is
    expected (:attr:`markers`, :meth:`message`: deserialised, for tests and tools)."""

    def message(self) -> MarkerArray:
        return deserialize_message(bytes(self), MarkerArray)

    @property
    def markers(self) -> list[Marker]:
        return self.message().markers


class _Cdr:
    """Little-endian XCDR1 into a list of byte strings: primitives aligned to their size
    (at most 8) from the start of the payload (after the 4-byte encapsulation header),
    the padding zeros; ``offset``: where the writer starts (mod 8 is what matters)."""

    __slots__ = ('parts', 'offset')

    def __init__(self, offset: int = 0):
        self.parts: list[bytes] = []
        self.offset = offset

    def put(self, data: bytes) -> None:
        self.parts.append(data)
        self.offset += len(data)

    def align(self, size: int) -> None:
        pad = -self.offset % size
        if pad:
            self.put(bytes(pad))

    def u32(self, value: int) -> None:
        self.align(4)
        self.put(_U32.pack(value))

    def string(self, text: str) -> None:
        data = text.encode()
        self.u32(len(data) + 1)
        self.put(data + b'\0')

    def bytes(self) -> bytes:
        return b''.join(self.parts)


_U32 = struct.Struct('<I')
_STAMP = struct.Struct('<iI')
_ENCAPSULATION = b'\x00\x01\x00\x00'    # CDR little-endian, options 0
_PADDING = [bytes(n) for n in range(8)]
_CACHED = 4096      # marker runs kept (those of the tool and the texts change)


def _head(head: tuple, phase: int) -> bytes:
    """A marker from header.frame_id to frame_locked, starting ``phase`` bytes off 8."""
    ns, marker_id, kind, action, position, scale, rgba = head
    w = _Cdr(phase)
    w.string(FIXTURE)
    w.string(ns)
    w.align(4)
    w.put(struct.pack('<iii', marker_id, kind, action))
    w.align(8)
    w.put(struct.pack('<7d3d4f', *position, 0.0, 0.0, 0.0, 1.0, *scale, *rgba))  # pose..
    w.put(_STAMP.pack(0, 0) + b'\0')                # lifetime, frame_locked
    return w.bytes()


def _tail(text: str, phase: int) -> bytes:
    """A marker from colors to its end (none drawn but the text), ``phase`` off 8."""
    w = _Cdr(phase)
    w.u32(0)                                        # colors
    w.string('')                                    # texture_resource
    w.put(_STAMP.pack(0, 0))                        # texture: sensor_msgs/CompressedImage
    w.string('')
    w.string('')
    w.u32(0)
    w.u32(0)                                        # uv_coordinates
    w.string(text)
    w.string('')                                    # mesh_resource
    w.string('')                                    # mesh_file
    w.u32(0)
    w.put(b'\0')                                    # mesh_use_embedded_materials
    return w.bytes()


def _cached(cache: dict, write, content, phase: int) -> bytes:
    """``write(content, phase)``, kept in ``cache`` by content and alignment phase."""
    key = (content, phase)
    run = cache.get(key)
    if run is None:
        run = cache[key] = write(content, phase)
    return run


def serialise_shapes(shapes: list[Shape], stamp: Time, cache: dict | None = None) -> bytes:
    """The MarkerArray of ``shapes`` at ``stamp`` as its CDR bytes; ``cache`` keeps the
    runs of each marker before and after its points (by content and alignment phase)
    between calls."""
    cache = {} if cache is None else cache
    if len(cache) > _CACHED:
        cache.clear()
    stamp_bytes = _STAMP.pack(stamp.sec, stamp.nanosec)
    parts = [_ENCAPSULATION, _U32.pack(len(shapes))]
    offset = 4
    for head, points, text in shapes:
        pad = -offset % 4
        parts += (_PADDING[pad], stamp_bytes)           # header.stamp
        offset += pad + 8
        run = _cached(cache, _head, head, offset % 8)
        parts.append(run)
        offset += len(run)
        pad = -offset % 4
        parts += (_PADDING[pad], _U32.pack(len(points)))
        offset += pad + 4
        if points:
            pad = -offset % 8
            data = struct.pack(f'<{3 * len(points)}d', *[v for p in points for v in p])
            parts += (_PADDING[pad], data)
            offset += pad + len(data)
        run = _cached(cache, _tail, text, offset % 8)
        parts.append(run)
        offset += len(run)
    return b''.join(parts)


def _message(shape: Shape, header: Header) -> Marker:
    (ns, marker_id, kind, action, position, scale, rgba), points, text = shape
    return Marker(header=header, ns=ns, id=marker_id, type=kind, action=action,
                  pose=Pose(position=Point(x=position[0], y=position[1], z=position[2]),
                            orientation=Quaternion(w=1.0)),
                  scale=Vector3(x=scale[0], y=scale[1], z=scale[2]),
                  color=ColorRGBA(r=rgba[0], g=rgba[1], b=rgba[2], a=rgba[3]),
                  points=[Point(x=p[0], y=p[1], z=p[2]) for p in points], text=text)


def _floats(p) -> tuple[float, float, float]:
    x, y, z = np.asarray(p, dtype=float).tolist()
    return (x, y, z)


class SceneMarkers:
    """The scene of one cell as a visualization_msgs/MarkerArray: every contact as a sphere
    coloured by its state with a label, its force as an arrow (``force_scale`` [m/N]), the
    tool as a cylinder above its tip, the rest of the path as a line and the clamp
    setpoints [N] beside the clamps.

    :meth:`shapes` is what is drawn; :meth:`serialised` writes it as the array's CDR bytes
    (what the view publishes), :meth:`draw` as the MarkerArray. Kept between draws: what
    depends only on the contacts and ``contact_radius`` [m] (built again when they change)
    and the CDR runs that never change."""

    def __init__(self, tool_length: float = 0.03):
        self.tool_length = tool_length      # [m]
        self._drawn: tuple[np.ndarray, float] | None = None    # positions, radius
        self._contacts: list[tuple] = []    # per contact: position, label position
        self._cdr: dict = {}

    def _contact_layout(self, contacts: list[ContactView], r: float) -> np.ndarray:
        """The contacts' positions (n, 3) [m]; their markers' layout again when they or
        the radius ``r`` [m] change."""
        positions = np.array([c.position for c in contacts], dtype=float).reshape(-1, 3)
        if self._drawn is not None and self._drawn[1] == r and \
                positions.shape == self._drawn[0].shape and \
                np.array_equal(positions, self._drawn[0]):
            return positions
        self._contacts = [(_floats(p), _floats(p + 2.5 * r * _UP)) for p in positions]
        self._drawn = (positions, r)
        return positions

    def shapes(self, contacts: list[ContactView], *, contact_radius: float,
               force_scale: float, tool_position=None, tool_diameter: float = 0.01,
               remaining_path=None, setpoints: dict[str, float] | None = None,
               setpoint_pass: int | None = None, provisional: bool = False) -> list[Shape]:
        """The markers drawn for ``contacts`` (``provisional``: the setpoints are the
        planner's first plan, its final plan follows)."""
        r = float(contact_radius)
        positions = self._contact_layout(contacts, r)
        sphere_scale, label_scale = (2 * r, 2 * r, 2 * r), (0.0, 0.0, 1.2 * r)
        arrow_scale = (0.25 * r, 0.5 * r, 0.8 * r)
        shapes: list[Shape] = []
        if contacts:
            # The force the element applies, drawn to end at the contact point.
            tails = (positions - force_scale * np.array([c.force for c in contacts],
                                                        dtype=float)).tolist()
            for i, (c, (at, label_at), tail) in enumerate(zip(contacts, self._contacts, tails,
                                                              strict=True)):
                rgba = _STATE_COLOURS[c.state]
                shapes += ((('contacts', i, Marker.SPHERE, Marker.ADD, at, sphere_scale,
                             rgba), (), ''),
                           (('contact_labels', i, Marker.TEXT_VIEW_FACING, Marker.ADD,
                             label_at, label_scale, _TEXT), (), c.text),
                           (('contact_forces', i, Marker.ARROW, Marker.ADD, _ORIGIN,
                             arrow_scale, rgba), (tuple(tail), at), ''))
        if tool_position is not None:
            d, length = float(tool_diameter), float(self.tool_length)
            shapes.append((('tool', 0, Marker.CYLINDER, Marker.ADD,
                            _floats(np.asarray(tool_position, dtype=float)
                                    + length / 2 * _UP), (d, d, length), _TOOL), (), ''))
        path_scale = (0.2 * r, 0.0, 0.0)
        if remaining_path is not None and len(remaining_path) >= 2:
            points = tuple(map(tuple, np.asarray(remaining_path, dtype=float).tolist()))
            shapes.append((('tool_path', 0, Marker.LINE_STRIP, Marker.ADD, _ORIGIN,
                            path_scale, _PATH), points, ''))
        else:
            shapes.append((('tool_path', 0, Marker.LINE_STRIP, Marker.DELETE, _ORIGIN,
                            path_scale, _PATH), (), ''))
        if setpoints:
            by_name = {c.name: i for i, c in enumerate(contacts)}
            tags = ([f'pass {setpoint_pass}'] if setpoint_pass is not None else []) + (
                ['first plan'] if provisional else [])
            where = f' ({", ".join(tags)})' if tags else ''
            for j, (name, force) in enumerate(setpoints.items()):
                if name not in by_name:
                    continue
                at = _floats(positions[by_name[name]] - 2.5 * r * _UP)
                shapes.append((('clamp_setpoints', j, Marker.TEXT_VIEW_FACING, Marker.ADD,
                                at, label_scale, _PATH), (),
                               f'{name} setpoint{where}: {force:.0f} N'))
        return shapes

    def serialised(self, contacts: list[ContactView], stamp: Time,
                   **options) -> SerialisedMarkers:
        """The array of :meth:`shapes` (same ``options``) at ``stamp``, as its CDR bytes."""
        return SerialisedMarkers(serialise_shapes(self.shapes(contacts, **options), stamp,
                                                  self._cdr))

    def draw(self, contacts: list[ContactView], stamp: Time, **options) -> MarkerArray:
        """The array of :meth:`shapes` (same ``options``) at ``stamp``."""
        header = Header(stamp=stamp, frame_id=FIXTURE)
        return MarkerArray(markers=[_message(s, header)
                                    for s in self.shapes(contacts, **options)])


def scene_markers(contacts: list[ContactView], stamp: Time, *, tool_length: float = 0.03,
                  **options) -> MarkerArray:
    """One array of the scene (:meth:`SceneMarkers.draw`), not kept: a caller that draws the
    same contacts many times keeps a :class:`SceneMarkers`."""
    return SceneMarkers(tool_length).draw(contacts, stamp, **options)
