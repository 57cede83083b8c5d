"""Bag I/O helpers shared by the player, the recorder, the synthetic bag writer and tests.

rosbags does the reading and writing (MCAP and sqlite3, raw CDR); this module only knows
where the fixture_msgs definitions are and registers them in a rosbags typestore, so that
bags carry full type definitions and can be decoded without a ROS install.
"""

import functools
import os
import pathlib

from rosbags.typesys import get_types_from_msg, get_typestore, Stores
from rosbags.typesys.store import Typestore

from fixture_nodes.resources import ROOT, source_checkout

PACKAGE = 'fixture_msgs'


def fixture_msgs_share() -> pathlib.Path:
    """The share directory of fixture_msgs: ament index first, then the source tree."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        candidate = pathlib.Path(prefix, 'share', PACKAGE)
        if (candidate / 'msg').is_dir():
            return candidate
    source = ROOT / PACKAGE
    if source_checkout() and (source / 'msg').is_dir():
        return source
    raise FileNotFoundError(f'{PACKAGE} not found on AMENT_PREFIX_PATH nor beside the source')


def interface_definitions() -> dict[str, str]:
    """Map 'fixture_msgs/msg/Name' to the text of its .msg file (messages only)."""
    share = fixture_msgs_share()
    return {f'{PACKAGE}/msg/{p.stem}': p.read_text() for p in sorted(share.glob('msg/*.msg'))}


@functools.cache
def fixture_typestore() -> Typestore:
    """A ROS 2 Jazzy typestore with the fixture_msgs messages registered."""
    store = get_typestore(Stores.ROS2_JAZZY)
    types = {}
    for name, text in interface_definitions().items():
        types.update(get_types_from_msg(text, name))
    store.register(types)
    return store


def read_wrench(bag: str | os.PathLike, topic: str = '/cell/dynamometer/wrench_batch'):
    """All WrenchBatch samples of a bag, in order: (times [s] from the stamps, force (N, 3)
    [N], torque (N, 3) [N m] or None, frame_id). Raises ValueError when the bag has no
    batches on ``topic`` or mixes frames."""
    import numpy as np
    from rosbags.rosbag2 import Reader
    store = fixture_typestore()
    times, forces, torques, frames = [], [], [], set()
    with Reader(pathlib.Path(bag)) as reader:
        conns = [c for c in reader.connections if c.topic == topic]
        if not conns:
            raise ValueError(f'{bag}: no messages on {topic}')
        for conn, _, raw in reader.messages(connections=conns):
            msg = store.deserialize_cdr(raw, conn.msgtype)
            n = len(msg.force_x)
            t0 = msg.header.stamp.sec + 1e-9 * msg.header.stamp.nanosec
            times.append(t0 + np.arange(n) * msg.sample_period)
            forces.append(np.column_stack((msg.force_x, msg.force_y, msg.force_z)))
            torques.append(np.column_stack((msg.torque_x, msg.torque_y, msg.torque_z))
                           if len(msg.torque_x) == n else None)
            frames.add(msg.header.frame_id)
    if len(frames) != 1:
        raise ValueError(f'{bag}: wrench batches in several frames {sorted(frames)}')
    torque = None if any(t is None for t in torques) else np.vstack(torques)
    order = np.argsort(np.concatenate(times), kind='stable')
    t, f = np.concatenate(times)[order], np.vstack(forces)[order]
    return t, f, None if torque is None else torque[order], frames.pop()


def read_recorded_force(bag: str | os.PathLike, config):
    """The wrench of a bag as the clamp planner's RecordedForce, in the fixture frame (the
    dynamometer frame of ``config`` is rotated; another frame is refused, ValueError)."""
    from fixture_nodes.model.clamping import RecordedForce
    times, force, torque, frame = read_wrench(bag)
    sensor = config.sensors.get('dynamometer')
    if frame != 'fixture':
        if sensor is None or frame != sensor.frame_id:
            raise ValueError(f'{bag}: wrench in undeclared frame {frame!r}')
        force = force @ sensor.rotation.T
        torque = None if torque is None else torque @ sensor.rotation.T
    return RecordedForce(times, force, torque)
