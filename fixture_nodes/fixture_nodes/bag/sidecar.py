"""Scenario sidecars (``<bag>.yaml``): the ground truth of a synthetic bag."""

from __future__ import annotations

import pathlib

import yaml

from fixture_nodes.resources import config_dir


def find_sidecar(bag: pathlib.Path) -> pathlib.Path | None:
    for candidate in (bag.with_name(bag.name + '.yaml'), bag.with_suffix('.yaml'),
                      bag / 'sidecar.yaml'):
        if candidate.is_file():
            return candidate
    return None


def load_sidecar(path: pathlib.Path) -> dict:
    data = yaml.safe_load(path.read_text())
    if not isinstance(data, dict) or 'config' not in data:
        raise ValueError(f'{path}: not a scenario sidecar (no config key)')
    return data


def bag_config(bag: pathlib.Path) -> pathlib.Path:
    """The fixture config a bag's sidecar names (beside the sidecar, or bundled)."""
    sidecar = find_sidecar(pathlib.Path(bag))
    if sidecar is None:
        raise FileNotFoundError(f'{bag}: no sidecar ({pathlib.Path(bag).name}.yaml)')
    return resolve_config(load_sidecar(sidecar)['config'], sidecar.parent)


def resolve_config(name: str, base: pathlib.Path) -> pathlib.Path:
    """A config path from a sidecar: as given, beside the sidecar, or a bundled config."""
    for candidate in (pathlib.Path(name), base / name,
                      config_dir() / pathlib.Path(name).name):
        if candidate.is_file():
            return candidate
    raise FileNotFoundError(f'config {name!r} of the sidecar not found')
