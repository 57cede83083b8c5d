"""Private ROS graphs for replays and tests: their own DDS domain, discovery on this host
only, so that they neither hear nor disturb another replay or a live cell.

Domain ids are taken from a pool with a lock file each (``fcntl.flock`` in the temp
directory): concurrent replays on one machine get different ids, and a lock is released
when its process ends, however it ends.
"""

from __future__ import annotations

from collections.abc import Iterator
import contextlib
import fcntl
import os
import pathlib
import tempfile

POOL = range(101, 233)       # FastDDS accepts domain ids 0..232; 0..100 are left to users
LOCK_DIR = pathlib.Path(tempfile.gettempdir()) / 'fixture-cell-domains'


class GraphError(RuntimeError):
    pass


def localhost_only() -> None:
    """Discovery on this host only (ROS 2 Jazzy's ROS_AUTOMATIC_DISCOVERY_RANGE; the older
    ROS_LOCALHOST_ONLY is deprecated there and overrides it, so it is removed)."""
    os.environ['ROS_AUTOMATIC_DISCOVERY_RANGE'] = 'LOCALHOST'
    os.environ.pop('ROS_LOCALHOST_ONLY', None)


@contextlib.contextmanager
def private_domain() -> Iterator[int]:
    """A DDS domain id that no other process of this machine holds, for the duration of
    the ``with`` block; also restricts discovery to this host."""
    LOCK_DIR.mkdir(parents=True, exist_ok=True)
    localhost_only()
    for domain in POOL:
        handle = open(LOCK_DIR / f'{domain}.lock', 'w')   # noqa: SIM115 - held below
        try:
            fcntl.flock(handle, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except OSError:
            handle.close()
            continue
        try:
            yield domain
        finally:
            fcntl.flock(handle, fcntl.LOCK_UN)
            handle.close()
        return
    raise GraphError(f'no free ROS domain id in {POOL.start}..{POOL.stop - 1} '
                     f'({LOCK_DIR}: every id is held by a running replay or test)')
