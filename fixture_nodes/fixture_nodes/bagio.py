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

PACKAGE = 'fixture_msgs'


def fixture_msgs_share() -> pathlib.Path:
    """The share directory of fixture_msgs: ament index first, then the source tree."""
    for prefix in os.environ.get('AMENT_PREFIX_PATH', '').split(os.pathsep):
        candidate = pathlib.Path(prefix, 'share', PACKAGE)
        if (candidate / 'msg').is_dir():
            return candidate
    source = pathlib.Path(__file__).resolve().parents[2] / PACKAGE
    if (source / 'msg').is_dir():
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
