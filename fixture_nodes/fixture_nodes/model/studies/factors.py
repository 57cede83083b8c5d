"""The factors a study can vary (thesis Ch. 6): named factors, aliases and any config value
as ``config:<key path>``; each edits the raw config document or is a FixtureModel option."""

from __future__ import annotations

from collections.abc import Callable, Sequence
import dataclasses
import functools
import math
from typing import Any

from fixture_nodes.model.config import CRITERIA, STATIC_VARIANTS
from fixture_nodes.model.studies.spec import RPM, StudyError


@dataclasses.dataclass(frozen=True)
class Factor:
    """One study variable. ``apply(doc, value)`` edits the raw config document in place;
    ``model_option`` is a :class:`FixtureModel` keyword instead. ``check(value)`` returns
    the value in canonical form or raises ValueError with the reason."""

    name: str
    label: str                           # table header (thesis Table 6.5 style)
    fmt: str                             # format of a level in tables
    check: Callable[[Any], Any]
    apply: Callable[[dict, Any], None] | None = None
    model_option: str | None = None
    doc: str = ''
    per_clamp: bool = False              # a list, one value per clamp (random: sampled each)


def _number(low: float | None = None, high: float | None = None, strict_low: bool = False):
    def check(value):
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ValueError(f'expected a number, got {value!r}')
        v = float(value)
        if not math.isfinite(v):
            raise ValueError(f'expected a finite number, got {value!r}')
        if low is not None and (v <= low if strict_low else v < low):
            raise ValueError(f'must be {">" if strict_low else ">="} {low:g}, got {v:g}')
        if high is not None and v > high:
            raise ValueError(f'must be <= {high:g}, got {v:g}')
        return v
    return check


def _choice(choices: Sequence[str]):
    def check(value):
        if value not in choices:
            raise ValueError(f'expected one of {", ".join(choices)}, got {value!r}')
        return value
    return check


def _set_operation(key: str, scale: float = 1.0):
    def apply(doc: dict, value) -> None:
        op = doc.get('operation')
        if not isinstance(op, dict):
            raise StudyError(f'factor needs the config operation section (sets operation.{key})')
        op[key] = float(value) * scale
    return apply


def _set_friction(doc: dict, value) -> None:
    doc.setdefault('friction', {})['static'] = float(value)


def _set_clamp_force(doc: dict, value) -> None:
    clamps = [e for e in doc.get('elements', []) if isinstance(e, dict)
              and e.get('role') == 'clamp']
    if not clamps:
        raise StudyError('clamp_force: the config has no clamps')
    for e in clamps:
        e['force'] = float(value)


def _forces(value):
    if isinstance(value, (str, bytes)) or not hasattr(value, '__iter__'):
        raise ValueError(f'expected a list of clamp forces [N], got {value!r}')
    check = _number(0.0)
    forces = tuple(check(v) for v in value)
    if not forces:
        raise ValueError('expected at least one clamp force')
    return forces


def _set_clamp_forces(doc: dict, value) -> None:
    clamps = [e for e in doc.get('elements', []) if isinstance(e, dict)
              and e.get('role') == 'clamp']
    if len(clamps) != len(value):
        raise StudyError(f'clamp_forces: {len(value)} forces for {len(clamps)} clamps')
    for e, force in zip(clamps, value, strict=True):
        e['force'] = float(force)


FACTORS: dict[str, Factor] = {f.name: f for f in (
    Factor('layout', 'Layout', '{}', lambda v: v,
           doc="which config file (a key of the spec's layouts)"),
    Factor('spindle_speed_rpm', 'SS (rpm)', '{:.0f}', _number(0.0, strict_low=True),
           _set_operation('spindle_speed', RPM), doc='spindle speed [rev/min]'),
    Factor('friction', 'mu_s', '{:g}', _number(0.0), _set_friction,
           doc='static friction coefficient mu_s'),
    Factor('clamp_force', 'Fc (N)', '{:.0f}', _number(0.0), _set_clamp_force,
           doc='force of every clamp [N] (Table 6.3: all clamps equal)'),
    Factor('clamp_forces', 'Fc (N)', '{}', _forces, _set_clamp_forces,
           doc='force of each clamp [N], config order (random design: each clamp sampled)',
           per_clamp=True),
    Factor('feed_per_tooth', 'f_t (mm)', '{:.4g}', _number(0.0, strict_low=True),
           _set_operation('feed_per_tooth'), doc='feed per tooth [m]'),
    Factor('axial_depth', 'a_p (mm)', '{:.4g}', _number(0.0, strict_low=True),
           _set_operation('axial_depth'), doc='axial depth [m] = depth per slot level'),
    Factor('radial_depth', 'a_e (mm)', '{:.4g}', _number(0.0, strict_low=True),
           _set_operation('radial_depth'), doc='radial depth [m] = slot stepover'),
    Factor('damping_ratio', 'zeta', '{:g}', _number(0.0, 1.0), model_option='damping_ratio',
           doc='modal damping ratio'),
    Factor('criterion', 'criterion', '{}', _choice(CRITERIA), model_option='criterion',
           doc='stability criterion form'),
    Factor('static', 'static', '{}', _choice(STATIC_VARIANTS), model_option='static_variant',
           doc='reading of the static model (3.19)'),
)}


ALIASES = {'mu': 'friction', 'mu_s': 'friction', 'spindle_speed': 'spindle_speed_rpm',
           'rpm': 'spindle_speed_rpm', 'fc': 'clamp_force'}


# Factors given in mm in tables although the spec is in m.
TABLE_SCALE = {'feed_per_tooth': 1e3, 'axial_depth': 1e3, 'radial_depth': 1e3}


def _config_path_factor(name: str) -> Factor:
    path = name[len('config:'):]
    if not path:
        raise ValueError('config: factor needs a key path, e.g. config:operation.feed_per_tooth')
    return Factor(name, path, '{}', lambda v: v, functools.partial(_set_path, path=path))


def _set_path(doc: dict, value, path: str) -> None:
    """Set ``doc[a][b]...`` for the dotted ``path``; a list item is found by its index or
    by the value of its ``name`` key."""
    keys = path.split('.')
    node: Any = doc
    for i, key in enumerate(keys):
        last = i == len(keys) - 1
        where = '.'.join(keys[:i + 1])
        if isinstance(node, list):
            item = None
            if key.lstrip('-').isdigit() and -len(node) <= int(key) < len(node):
                item = int(key)
            else:
                names = [j for j, e in enumerate(node) if isinstance(e, dict)
                         and str(e.get('name')) == key]
                item = names[0] if names else None
            if item is None:
                raise StudyError(f'config:{path}: no list item {key!r} at {where}')
            if last:
                node[item] = value
            else:
                node = node[item]
        elif isinstance(node, dict):
            if last:
                node[key] = value
            elif key not in node or node[key] is None:
                node[key] = {}
                node = node[key]
            else:
                node = node[key]
        else:
            raise StudyError(f'config:{path}: {where} is not a mapping or list')


def factor(name: str) -> Factor:
    """The factor called ``name`` (or an alias, or ``config:<path>``); StudyError if none."""
    key = ALIASES.get(name, name)
    if key in FACTORS:
        return FACTORS[key]
    if isinstance(name, str) and name.startswith('config:'):
        try:
            return _config_path_factor(name)
        except ValueError as exc:
            raise StudyError(str(exc)) from None
    raise StudyError(f'unknown factor {name!r} (known: {", ".join(FACTORS)}, or '
                     'config:<key path> for any config value)')
