"""Where the package's data lives: bundled configs, parameter files, bags, viewer layouts and
the interface definitions, in a source checkout or the installed share directory (found
through the ament index). Every default path of the CLI comes from here.

A source checkout (the repository, or a ``colcon build --symlink-install`` of it) uses
its files in place; an install (``colcon build``, a binary package) uses
``share/fixture_nodes/{config,bags,layouts,launch}``, and writes what it generates (bags
synthesised on demand) to the user's cache, not into the install.
"""

from __future__ import annotations

import os
import pathlib

PACKAGE = 'fixture_nodes'
# fixture_nodes/ (the ament_python package directory) and the repository root of a source
# checkout; in an install they point into site-packages and hold no data.
PACKAGE_DIR = pathlib.Path(__file__).resolve().parents[1]
ROOT = PACKAGE_DIR.parent
# Where each kind of data is in a source checkout (relative to ROOT).
SOURCE = {'config': 'fixture_nodes/config', 'launch': 'fixture_nodes/launch',
          'layouts': 'fixture_nodes/layouts', 'bags': 'bags'}


def source_checkout() -> bool:
    """Running from the repository (or a symlink install of it)?"""
    return (PACKAGE_DIR / 'setup.py').is_file() and (ROOT / 'fixture_msgs').is_dir()


def share_dir(package: str = PACKAGE) -> pathlib.Path | None:
    """The installed share directory of ``package``, or None outside an ament install."""
    try:
        from ament_index_python.packages import get_package_share_directory
        return pathlib.Path(get_package_share_directory(package))
    except (ImportError, LookupError, ValueError, OSError):
        return None


def data_dir(kind: str) -> pathlib.Path:
    """The directory of the bundled ``kind`` (config, launch, layouts, bags)."""
    if kind not in SOURCE:
        raise ValueError(f'unknown kind of data {kind!r}: one of {", ".join(SOURCE)}')
    if source_checkout():
        return ROOT / SOURCE[kind]
    share = share_dir()
    if share is None or not (share / kind).is_dir():
        raise FileNotFoundError(f'the bundled {kind} are neither in a source checkout nor '
                                f'installed (share/{PACKAGE}/{kind} through the ament index: '
                                'source the install)')
    return share / kind


def config_dir() -> pathlib.Path:
    """The bundled fixture configs."""
    return data_dir('config')


def default_params() -> pathlib.Path:
    """cell_params.yaml, the parameters of every node at their defaults."""
    return config_dir() / 'cell_params.yaml'


def bags_dir() -> pathlib.Path:
    """The committed synthetic scenario bags."""
    return data_dir('bags')


def generated_bags_dir() -> pathlib.Path:
    """Where bags synthesised on demand go: bags/generated/ of a checkout, else the cache
    ($FIXTURE_CELL_CACHE or ~/.cache/fixture-cell)."""
    if source_checkout():
        return ROOT / 'bags' / 'generated'
    cache = os.environ.get('FIXTURE_CELL_CACHE') or pathlib.Path.home() / '.cache' / \
        'fixture-cell'
    return pathlib.Path(cache) / 'bags'


def layout(name: str) -> pathlib.Path:
    """A viewer layout: ``fixture_cell.foxglove.json`` (Foxglove), ``fixture_cell.rviz``."""
    return data_dir('layouts') / name
