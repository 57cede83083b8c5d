"""Where the package's data lives: bundled configs, parameter files and the interface
definitions, in the source tree or the installed share directory (ament index)."""

from __future__ import annotations

import pathlib

PACKAGE = 'fixture_nodes'
# fixture_nodes/ (the ament_python package directory) and the repository root of a source
# checkout; in an install they point into site-packages and hold no data.
PACKAGE_DIR = pathlib.Path(__file__).resolve().parents[1]
ROOT = PACKAGE_DIR.parent


def share_dir(package: str = PACKAGE) -> pathlib.Path | None:
    """The installed share directory of ``package``, or None outside an ament install."""
    try:
        from ament_index_python.packages import get_package_share_directory
        return pathlib.Path(get_package_share_directory(package))
    except (ImportError, LookupError, ValueError, OSError):
        return None


def config_dir() -> pathlib.Path:
    """The bundled configs: the source tree, else the installed share directory."""
    source = PACKAGE_DIR / 'config'
    if source.is_dir():
        return source
    share = share_dir()
    if share is None:
        raise FileNotFoundError('the bundled configs are neither in the source tree nor '
                                'installed (ament index)')
    return share / 'config'


def default_params() -> pathlib.Path:
    """cell_params.yaml from the installed share directory, else the source tree."""
    share = share_dir()
    if share is not None and (share / 'config' / 'cell_params.yaml').is_file():
        return share / 'config' / 'cell_params.yaml'
    return PACKAGE_DIR / 'config' / 'cell_params.yaml'
