"""Parameter effect and sensitivity studies of fixturing dynamic stability (thesis Ch. 6).

A study spec (YAML, schema in docs/studies.md) names the base config(s), the factors and
their levels, and the design: a full factorial (thesis Section 6.1, Table 6.5) or a
one-at-a-time sensitivity sweep around a base case (Section 6.2, Table 6.6). Every case
is a plain dict of factor values, and :func:`evaluate_case` turns one case into its
result: the config is rebuilt with the case's values, the operation's tool path is cut
out of the workpiece (geometry schedule, thesis Section 3.5), and at every evaluated pass
the fixture model at that pass's mass state is driven by the pass's milling force from
rest (eq. 3.8) and checked with the criteria (3.1). The case's degree of (in)stability is
the worst lift-off [m] and the worst macro-slip [N] over the contacts and the operation,
as the tallest bar of thesis Fig. 6.6 / 6.7.

:func:`run_study` maps :func:`evaluate_case` over the cases serially, on local processes
(``concurrent.futures.ProcessPoolExecutor``) or on a Dask cluster
(``dask.distributed.Client.map``); the results do not depend on where they ran.

Factors are looked up in :data:`FACTORS`: a factor either edits the raw config document
(``apply``) or is a keyword of :class:`FixtureModel` (``model_option``); a new model option
(e.g. a material-removal level) is one more entry there. Any other config value is a
factor as ``config:<path>``, e.g. ``config:operation.feed_per_tooth`` or
``config:elements.C1.force`` (list items by index or by their ``name``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
import concurrent.futures
import copy
import dataclasses
import functools
import itertools
import math
import pathlib
from typing import Any

import numpy as np
import yaml

from fixture_nodes.model import config as config_module
from fixture_nodes.model import geometry as geo
from fixture_nodes.model.config import BoxShape, ConfigError, FixtureConfig, parse_config
from fixture_nodes.model.milling import milling_forces, MillingCondition
from fixture_nodes.model.stability import CRITERIA
from fixture_nodes.model.statics import StaticModelError
from fixture_nodes.model.system import FixtureModel, MassState
from fixture_nodes.model.toolpath import slot_milling, ToolPath

SCHEMA = 'fixture-cell/study/1'
DESIGNS = ('factorial', 'sensitivity')
RPM = 2.0 * math.pi / 60.0           # [rad/s] per rev/min


class StudyError(ValueError):
    """A study spec or case that cannot be run; the message names what is wrong."""


# --- factors -----------------------------------------------------------------------------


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


FACTORS: dict[str, Factor] = {f.name: f for f in (
    Factor('layout', 'Layout', '{}', lambda v: v,
           doc="which config file (a key of the spec's layouts)"),
    Factor('spindle_speed_rpm', 'SS (rpm)', '{:.0f}', _number(0.0, strict_low=True),
           _set_operation('spindle_speed', RPM), doc='spindle speed [rev/min]'),
    Factor('friction', 'mu_s', '{:g}', _number(0.0), _set_friction,
           doc='static friction coefficient mu_s'),
    Factor('clamp_force', 'Fc (N)', '{:.0f}', _number(0.0), _set_clamp_force,
           doc='force of every clamp [N] (Table 6.3: all clamps equal)'),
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


# --- spec --------------------------------------------------------------------------------


@dataclasses.dataclass(frozen=True)
class OperationSpec:
    """How a case's operation is evaluated (spec ``operation`` section)."""

    path: str = 'slot'                   # 'slot' (thesis Ch. 6) or 'point' (config M only)
    slot_x: float = 0.0                  # [m] slot centre line
    slot_width: float | None = None      # [m] None: the tool's width
    slot_depth: float | None = None      # [m] None: one level of the axial depth
    passes: Any = 'all'                  # 'all', 'first-last', {'every': N} or [1, 5, ...]
    positions: tuple[float, ...] = (0.0, 0.5, 1.0)  # along each pass (0 entry, 1 exit)
    revolutions: float = 4.0             # tool revolutions from rest per evaluation
    samples_per_tooth: int = 32


@dataclasses.dataclass(frozen=True)
class StudySpec:
    name: str
    description: str
    design: str                          # 'factorial' or 'sensitivity'
    factors: tuple[str, ...]             # table columns, in order
    cases: tuple[dict, ...]              # factor name -> value, in case-number order
    base: dict                           # sensitivity: the base case (else {})
    layouts: dict                        # layout level -> config document (dict)
    layout_sources: dict                 # layout level -> path
    operation: OperationSpec
    source: pathlib.Path | None = None

    def settings(self) -> StudySettings:
        return StudySettings(self.layouts, self.layout_sources, self.operation)

    def deviations(self) -> list[dict]:
        """Sensitivity: each case's relative deviation from the base per factor."""
        out = []
        for case in self.cases:
            dev = {}
            for k, v in case.items():
                b = self.base.get(k)
                if isinstance(v, float) and isinstance(b, float) and b != 0 and v != b:
                    dev[k] = v / b - 1.0
            out.append(dev)
        return out


@dataclasses.dataclass(frozen=True)
class StudySettings:
    """Everything :func:`evaluate_case` needs besides the case (picklable, no files)."""

    layouts: dict                        # layout level -> raw config document
    layout_sources: dict                 # layout level -> path (for messages, mesh files)
    operation: OperationSpec


def _read_yaml(path: pathlib.Path, what: str) -> Any:
    """YAML as the config loader reads it (duplicate keys refused, YAML 1.2 floats)."""
    try:
        return yaml.load(path.read_text(), Loader=config_module._Loader)  # noqa: S506
    except OSError as exc:
        raise StudyError(f'{path}: cannot read {what}: {exc.strerror}') from None
    except ConfigError as exc:
        raise StudyError(f'{path}: {exc}') from None
    except yaml.YAMLError as exc:
        raise StudyError(f'{path}: invalid YAML: {exc}') from None


def _load_layout(path: pathlib.Path) -> dict:
    config_module.load_config(path)      # validates, with the config's own messages
    return _read_yaml(path, 'config')


def load_spec(path: str | pathlib.Path, config: str | pathlib.Path | None = None) -> StudySpec:
    """Read and check a study spec. ``config`` is the base config (overrides the spec's
    ``config`` key). Every case's config is built once here, so that an unknown factor or
    a bad level fails before anything runs."""
    path = pathlib.Path(path)
    data = _read_yaml(path, 'study spec')
    return parse_spec(data, path, config)


def parse_spec(data: Any, source: str | pathlib.Path = '<spec>',
               config: str | pathlib.Path | None = None) -> StudySpec:
    src = str(source)
    here = pathlib.Path(source).parent if src != '<spec>' else pathlib.Path('.')

    def fail(key: str, reason: str):
        raise StudyError(f'{src}: {key}: {reason}')

    if not isinstance(data, dict):
        raise StudyError(f'{src}: expected a mapping (name, design, factors, ...)')
    known = {'name', 'description', 'design', 'config', 'layouts', 'factors', 'case_order',
             'base', 'sweep', 'operation'}
    extra = sorted(set(data) - known)
    if extra:
        fail(extra[0], f'unknown key (known: {", ".join(sorted(known))})')
    design = data.get('design', 'factorial')
    if design not in DESIGNS:
        fail('design', f'expected one of {", ".join(DESIGNS)}, got {design!r}')

    # Configs: the layouts map, and the base config.
    layouts, sources = {}, {}
    raw_layouts = data.get('layouts') or {}
    if not isinstance(raw_layouts, dict):
        fail('layouts', 'expected a mapping of layout level -> config file')
    for level, file in raw_layouts.items():
        p = here / str(file)
        try:
            layouts[level], sources[level] = _load_layout(p), p
        except ConfigError as exc:
            fail(f'layouts.{level}', str(exc))
    base_file = config if config is not None else (
        here / str(data['config']) if data.get('config') else None)
    if base_file is not None:
        p = pathlib.Path(base_file)
        try:
            layouts[None], sources[None] = _load_layout(p), p
        except ConfigError as exc:
            fail('config', str(exc))
    elif layouts:
        first = next(iter(layouts))
        layouts[None], sources[None] = layouts[first], sources[first]
    else:
        fail('config', 'no config: give CONFIG, the spec key config or layouts')

    def levels_of(name: str, values: Any, key: str) -> list:
        f = factor(name)
        if not isinstance(values, list) or not values:
            fail(key, 'expected a non-empty list of levels')
        out = []
        for j, v in enumerate(values):
            if f.name == 'layout':
                if v not in raw_layouts:
                    fail(f'{key}[{j}]', f'layout {v!r} is not in layouts '
                         f'({", ".join(map(str, raw_layouts)) or "none given"})')
                out.append(v)
                continue
            try:
                out.append(f.check(v))
            except ValueError as exc:
                fail(f'{key}[{j}]', f'{f.name}: {exc}')
        if len(set(map(repr, out))) != len(out):
            fail(key, 'levels repeat')
        return out

    def canonical(name: str, key: str) -> str:
        try:
            return factor(name).name
        except StudyError as exc:
            fail(key, str(exc))

    base: dict = {}
    if design == 'factorial':
        raw = data.get('factors')
        if not isinstance(raw, dict) or not raw:
            fail('factors', 'expected a mapping of factor -> list of levels')
        factors = {canonical(k, f'factors.{k}'): levels_of(k, v, f'factors.{k}')
                   for k, v in raw.items()}
        order = data.get('case_order') or list(factors)
        order = [canonical(k, 'case_order') for k in order]
        if sorted(order) != sorted(factors):
            fail('case_order', f'must list each factor once: {", ".join(factors)}')
        cases = [dict(zip(order, combo, strict=True))
                 for combo in itertools.product(*(factors[k] for k in order))]
        cases = [{k: c[k] for k in factors} for c in cases]
        columns = tuple(factors)
        if data.get('sweep') or data.get('base'):
            fail('sweep' if data.get('sweep') else 'base', 'only for design: sensitivity')
    else:
        raw_base = data.get('base')
        if not isinstance(raw_base, dict) or not raw_base:
            fail('base', 'expected a mapping of factor -> value (the base case)')
        for k, v in raw_base.items():
            base[canonical(k, f'base.{k}')] = levels_of(k, [v], f'base.{k}')[0]
        sweep = data.get('sweep')
        if not isinstance(sweep, dict) or not sweep:
            fail('sweep', 'expected a mapping of factor -> {relative: [...]} or {levels: [...]}')
        cases = []
        for k, how in sweep.items():
            key = f'sweep.{k}'
            name = canonical(k, key)
            if name not in base:
                fail(key, f'{name} needs a base value (base.{name})')
            if not isinstance(how, dict) or len(how) != 1 or \
                    next(iter(how)) not in ('relative', 'levels'):
                fail(key, 'expected {relative: [fractions]} or {levels: [values]}')
            kind, values = next(iter(how.items()))
            if kind == 'relative':
                if not isinstance(base[name], float):
                    fail(key, f'relative deviations need a numeric base value, got '
                         f'{base[name]!r}')
                if not isinstance(values, list) or not values or not all(
                        isinstance(x, (int, float)) and not isinstance(x, bool)
                        for x in values):
                    fail(f'{key}.relative', 'expected a list of fractions, e.g. [-0.1, 0, 0.1]')
                values = [round(base[name] * (1.0 + float(x)), 12) for x in values]
            levels = levels_of(k, values, f'{key}.{kind}')
            cases += [{**base, name: v} for v in levels]
        columns = tuple(base)
        if data.get('factors') or data.get('case_order'):
            fail('factors', 'design: sensitivity uses base and sweep, not factors')

    operation = _parse_operation(data.get('operation') or {}, fail)
    spec = StudySpec(str(data.get('name') or pathlib.Path(src).stem),
                     str(data.get('description') or '').strip(), design, columns,
                     tuple(cases), base, layouts, sources, operation,
                     pathlib.Path(source) if src != '<spec>' else None)
    settings = spec.settings()
    for i, case in enumerate(spec.cases):
        try:
            config, _ = case_config(case, settings)
            if operation.path == 'slot':
                if config.operation is None or config.operation.axial_depth is None:
                    raise StudyError('operation.path slot needs the config operation '
                                     '(tool, axial and radial depth)')
                path = slot_path(config, operation)
                _passes_wanted(operation.passes, int(path.pass_index.max()))
        except (StudyError, ConfigError, ValueError) as exc:
            raise StudyError(f'{src}: case {i + 1} ({_describe(case)}): {exc}') from None
    return spec


def _parse_operation(node: Any, fail) -> OperationSpec:
    if not isinstance(node, dict):
        fail('operation', 'expected a mapping')
    known = {f.name for f in dataclasses.fields(OperationSpec)} - {'slot_x', 'slot_width',
                                                                    'slot_depth'}
    known |= {'slot'}
    extra = sorted(set(node) - known)
    if extra:
        fail(f'operation.{extra[0]}', f'unknown key (known: {", ".join(sorted(known))})')
    values: dict = {}
    path = node.get('path', 'slot')
    if path not in ('slot', 'point'):
        fail('operation.path', f'expected slot or point, got {path!r}')
    values['path'] = path
    slot = node.get('slot') or {}
    if not isinstance(slot, dict) or set(slot) - {'x', 'width', 'depth'}:
        fail('operation.slot', 'expected a mapping with x, width, depth [m]')
    for key in ('x', 'width', 'depth'):
        if slot.get(key) is not None:
            v = slot[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or (key != 'x' and v <= 0):
                fail(f'operation.slot.{key}', f'expected a {"" if key == "x" else "positive "}'
                     f'length [m], got {v!r}')
            values[f'slot_{key}'] = float(v)
    passes = node.get('passes', 'all')
    ok = (passes in ('all', 'first-last')
          or (isinstance(passes, dict) and set(passes) == {'every'}
              and isinstance(passes['every'], int) and passes['every'] >= 1)
          or (isinstance(passes, list) and passes and all(
              isinstance(p, int) and not isinstance(p, bool) and p >= 1 for p in passes)))
    if not ok:
        fail('operation.passes', f'expected all, first-last, {{every: N}} or a list of pass '
             f'numbers, got {passes!r}')
    values['passes'] = passes
    if 'positions' in node:
        pos = node['positions']
        if not isinstance(pos, list) or not pos or not all(
                isinstance(x, (int, float)) and 0.0 <= x <= 1.0 for x in pos):
            fail('operation.positions', 'expected a list of fractions in [0, 1] along a pass')
        values['positions'] = tuple(float(x) for x in pos)
    for key, low in (('revolutions', 0.0), ('samples_per_tooth', 4)):
        if key in node:
            v = node[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > low:
                fail(f'operation.{key}', f'expected a number > {low:g}, got {v!r}')
            values[key] = int(v) if key == 'samples_per_tooth' else float(v)
    return OperationSpec(**values)


def _describe(case: Mapping[str, Any]) -> str:
    return ', '.join(f'{k} {v}' for k, v in case.items())


# --- one case ----------------------------------------------------------------------------


def case_config(case: Mapping[str, Any], settings: StudySettings
                ) -> tuple[FixtureConfig, dict]:
    """The config of ``case`` and its FixtureModel options. StudyError / ConfigError name
    the factor or config key that is wrong."""
    level = case.get('layout')
    if level is not None and level not in settings.layouts:
        raise StudyError(f"layout {level!r} is not in the spec's layouts")
    doc = copy.deepcopy(settings.layouts[level])
    options = {}
    for name, value in case.items():
        f = factor(name)
        if f.name == 'layout':
            continue
        try:
            value = f.check(value)
        except ValueError as exc:
            raise StudyError(f'{f.name}: {exc}') from None
        if f.model_option:
            options[f.model_option] = value
        elif f.apply is not None:
            f.apply(doc, value)
    config = parse_config(doc, source=settings.layout_sources[level])
    return config, options


@dataclasses.dataclass(frozen=True)
class PassLoading:
    """One evaluation point of the operation: pass, mass state, condition, point M."""

    pass_index: int
    mass_state: MassState
    condition: MillingCondition
    machining_points: np.ndarray       # (k, 3) [m] along the pass


def _passes_wanted(spec: Any, last: int) -> list[int]:
    if spec == 'all':
        return list(range(1, last + 1))
    if spec == 'first-last':
        return sorted({1, last})
    if isinstance(spec, dict):
        n = spec['every']
        return sorted(set(range(1, last + 1, n)) | {last})
    bad = [p for p in spec if p > last]
    if bad:
        raise StudyError(f'operation.passes: pass {bad[0]} does not exist (the path has '
                         f'passes 1..{last})')
    return sorted(set(spec))


def slot_path(config: FixtureConfig, op: OperationSpec) -> ToolPath:
    """The slot of the spec on the config's box, in levels of the axial depth and passes
    of the radial depth (thesis Section 6.3.1, Table 6.2)."""
    o = config.operation
    level = o.axial_depth
    depth = op.slot_depth or level
    levels = depth / level
    if abs(levels - round(levels)) > 1e-6 or round(levels) < 1:
        raise StudyError(f'slot depth {depth * 1e3:g} mm is not a whole number of levels of '
                         f'the axial depth {level * 1e3:g} mm')
    return slot_milling(config, op.slot_x, depth, level, width=op.slot_width,
                        stepover=o.radial_depth if op.slot_width else None)


_SCHEDULES: dict[tuple[str, str], geo.Schedule] = {}     # per process


def _schedule(config_key: str, config: FixtureConfig, path: ToolPath) -> geo.Schedule:
    """The geometry schedule (one row per path segment), memoised in this process."""
    key = (config_key, path.digest())
    if key not in _SCHEDULES:
        if len(_SCHEDULES) > 16:
            _SCHEDULES.clear()
        _SCHEDULES[key] = geo.build_schedule(config, path, increment=1.0)
    return _SCHEDULES[key]


def pass_loadings(config: FixtureConfig, op: OperationSpec) -> list[PassLoading]:
    """Mass state, cutting condition and machining points of every evaluated pass."""
    cond0 = MillingCondition.from_operation(config.operation)
    if op.path == 'point':
        point = config.operation.machining_point
        if point is None:
            raise StudyError('operation.path point needs operation.machining_point in the '
                             'config')
        return [PassLoading(1, MassState.initial(config), cond0, np.atleast_2d(point))]
    if not isinstance(config.workpiece.shape, BoxShape):
        raise StudyError('operation.path slot needs a box workpiece')
    path = slot_path(config, op)
    shape = config.workpiece.shape
    key = repr((shape.size.tolist(), shape.center.tolist(), config.workpiece.material.density,
                [e.position.tolist() + e.normal.tolist() for e in config.elements]))
    try:
        schedule = _schedule(key, config, path)
    except geo.GeometryError as exc:
        raise StudyError(f'slot path: {exc}') from None
    tool = cond0.tool
    r = tool.diameter / 2.0
    pts = path.points
    cuts = np.flatnonzero(path.cutting)          # one cutting segment per pass
    lo, hi = shape.center - shape.size / 2.0, shape.center + shape.size / 2.0
    out = []
    last = int(path.pass_index[cuts[-1]])
    wanted = set(_passes_wanted(op.passes, last))
    centres: dict[float, list[float]] = {}       # level z -> tool x of earlier passes
    for seg in cuts:
        k = int(path.pass_index[seg])
        a, b = pts[seg - 1], pts[seg]
        z = round(float(a[2]), 9)
        earlier = centres.setdefault(z, [])
        x = float(a[0])
        feed = (b - a) / np.linalg.norm(b - a)
        if earlier:
            # Material is on the side away from the previous pass of this level.
            prev = earlier[-1]
            radial = min(abs(prev - x), tool.diameter)
            side = np.array([math.copysign(1.0, x - prev), 0.0, 0.0])
            cross = np.cross(cond0.tool_axis, feed)
            mode = 'up' if float(side @ cross) > 0 else 'down'
        else:
            radial, mode = tool.diameter, cond0.milling_mode
        earlier.append(x)
        if k not in wanted:
            continue
        cond = dataclasses.replace(cond0, feed_direction=feed, radial_depth=radial,
                                   milling_mode=mode)
        rows = np.flatnonzero(schedule.pass_index == k)
        cut_rows = rows[schedule.removed_volume[rows] > 0]
        if cut_rows.size == 0:
            raise StudyError(f'slot pass {k} removes no material')
        cut = int(cut_rows[0])
        start = cut - 1                          # the part before this pass's chip
        mass = MassState.from_schedule(schedule, start, rates_from=start)
        # Tool tip along the fully engaged stretch of the pass (entry 0 .. exit 1).
        corners = lo + (hi - lo) * np.array(list(itertools.product((0, 1), repeat=3)))
        s_min, s_max = float((corners @ feed).min()), float((corners @ feed).max())
        tips = [a + (s_min + r + f * (s_max - s_min - 2 * r) - a @ feed) * feed
                for f in op.positions]
        points = np.array(tips) + cond.machining_point_offset()
        out.append(PassLoading(k, mass, cond, points))
    return out


@dataclasses.dataclass
class CaseResult:
    """Worst values of one case over the operation, per contact (config order)."""

    case: dict
    names: list[str]
    liftoff: np.ndarray         # (n,) [m] worst lift-off value (> 0: lift-off)
    slip: np.ndarray            # (n,) [N] worst macro-slip value (> 0: slip)
    liftoff_pass: np.ndarray    # (n,) pass where the worst lift-off value occurs
    slip_pass: np.ndarray       # (n,) pass where the worst slip value occurs
    passes: np.ndarray          # (m,) evaluated passes
    pass_liftoff: np.ndarray    # (m,) worst lift-off over the contacts per pass [m]
    pass_slip: np.ndarray       # (m,) worst slip over the contacts per pass [N]
    lowest_frequency: float     # [Hz] first natural frequency at the first evaluated pass
    error: str = ''             # the static model's failure, if any

    @property
    def worst_liftoff(self) -> float:
        return float(self.liftoff.max()) if self.liftoff.size else math.inf

    @property
    def worst_slip(self) -> float:
        return float(self.slip.max()) if self.slip.size else math.inf

    @property
    def liftoff_contact(self) -> str:
        return self.names[int(np.argmax(self.liftoff))] if self.liftoff.size else ''

    @property
    def slip_contact(self) -> str:
        return self.names[int(np.argmax(self.slip))] if self.slip.size else ''

    @property
    def stable(self) -> bool:
        return not self.error and self.worst_liftoff <= 0 and self.worst_slip <= 0

    @property
    def unstable_contacts(self) -> list[str]:
        return [n for n, lv, sv in zip(self.names, self.liftoff, self.slip, strict=True)
                if lv > 0 or sv > 0]

    def to_json(self) -> dict:
        return {
            'case': self.case, 'stable': self.stable, 'error': self.error or None,
            'worst_liftoff_m': self.worst_liftoff, 'worst_slip_N': self.worst_slip,
            'liftoff_contact': self.liftoff_contact, 'slip_contact': self.slip_contact,
            'unstable_contacts': self.unstable_contacts,
            'lowest_frequency_Hz': self.lowest_frequency,
            'contacts': [{'name': n, 'liftoff_m': float(lv), 'slip_N': float(sv),
                          'liftoff_pass': int(lp), 'slip_pass': int(sp)}
                         for n, lv, sv, lp, sp in zip(self.names, self.liftoff, self.slip,
                                                      self.liftoff_pass, self.slip_pass,
                                                      strict=True)],
            'passes': self.passes.tolist(), 'pass_liftoff_m': self.pass_liftoff.tolist(),
            'pass_slip_N': self.pass_slip.tolist()}


def evaluate_case(case: Mapping[str, Any], settings: StudySettings) -> CaseResult:
    """Fixturing dynamic stability of one case over the operation (thesis Section 6.1
    step 3): at every evaluated pass, the model at the pass's mass state (3.19, 3.27,
    3.3) is driven from rest by the pass's milling force at each machining point
    (3.8) and checked with (3.1). A static model that fails makes the case unstable
    with the reason in ``error``.

    BLAS runs single-threaded here: the matrices are 6 x 6 and 6 x 3n, and a threaded
    BLAS in several worker processes on few cores is about 10 times slower."""
    from threadpoolctl import threadpool_limits
    with threadpool_limits(limits=1):
        return _evaluate_case(dict(case), settings)


def _evaluate_case(case: dict, settings: StudySettings) -> CaseResult:
    config, options = case_config(case, settings)
    names = [e.name for e in config.elements]
    n = len(names)
    liftoff, slip = np.full(n, -np.inf), np.full(n, -np.inf)
    lpass, spass = np.zeros(n, dtype=int), np.zeros(n, dtype=int)
    passes, p_lift, p_slip = [], [], []
    first_freq = math.nan
    warm = None
    op = settings.operation
    for loading in pass_loadings(config, op):
        try:
            model = FixtureModel(config, mass_state=loading.mass_state, warm_start=warm,
                                 **options)
        except StaticModelError as exc:
            return CaseResult(case, names, np.full(n, math.inf), np.full(n, math.inf), lpass,
                              spass, np.array(passes), np.array(p_lift), np.array(p_slip),
                              first_freq, f'pass {loading.pass_index}: {exc}')
        warm = model.static
        if math.isnan(first_freq):
            first_freq = float(model.natural_frequencies[0])
        cond = loading.condition
        dt = cond.tooth_period / op.samples_per_tooth
        steps = int(round(op.revolutions * cond.tool.flutes * op.samples_per_tooth)) + 1
        force, torque = milling_forces(cond, np.arange(steps) * dt, slices=8)
        criteria = model.criteria()
        worst_l, worst_s = np.full(n, -np.inf), np.full(n, -np.inf)
        for point in loading.machining_points:
            q, _, _ = model.integrator(dt).step(model.generalized_force(force, torque, point))
            m = criteria.evaluate(q)
            worst_l, worst_s = np.maximum(worst_l, m.liftoff), np.maximum(worst_s, m.slip)
        k = loading.pass_index
        lpass = np.where(worst_l > liftoff, k, lpass)
        spass = np.where(worst_s > slip, k, spass)
        liftoff, slip = np.maximum(liftoff, worst_l), np.maximum(slip, worst_s)
        passes.append(k)
        p_lift.append(float(worst_l.max()))
        p_slip.append(float(worst_s.max()))
    return CaseResult(case, names, liftoff, slip, lpass, spass, np.array(passes),
                      np.array(p_lift), np.array(p_slip), first_freq)


# --- running -----------------------------------------------------------------------------


@dataclasses.dataclass
class StudyResult:
    spec: StudySpec
    results: list[CaseResult]
    executor: str                         # 'serial', 'processes (N)', 'dask tcp://...'

    def to_json(self) -> dict:
        spec = self.spec
        return {'schema': SCHEMA, 'name': spec.name, 'design': spec.design,
                'factors': list(spec.factors), 'base': spec.base or None,
                'layouts': {str(k): str(v) for k, v in spec.layout_sources.items()
                            if k is not None},
                'operation': dataclasses.asdict(spec.operation), 'executor': self.executor,
                'cases': [{'number': i + 1, **r.to_json()}
                          for i, r in enumerate(self.results)]}


def run_study(spec: StudySpec, workers: int = 1, dask_address: str | None = None,
              client=None) -> StudyResult:
    """Evaluate every case of ``spec``: serially (``workers`` 1), on ``workers`` local
    processes, or on the Dask cluster at ``dask_address`` (or an existing ``client``)
    with the same case function. Results come back in case order."""
    func = functools.partial(evaluate_case, settings=spec.settings())
    cases = [dict(c) for c in spec.cases]
    if client is not None or dask_address:
        try:
            from dask.distributed import Client
        except ImportError as exc:
            raise StudyError(f'--dask needs dask.distributed: {exc}') from None
        own = client is None
        if own:
            try:
                client = Client(dask_address, timeout='10s')
            except (OSError, TimeoutError) as exc:
                raise StudyError(f'cannot reach the Dask scheduler {dask_address}: '
                                 f'{exc}') from None
        try:
            futures = client.map(func, cases, pure=False)
            results = client.gather(futures)
            where = f'dask {client.scheduler.address}'
        finally:
            if own:
                client.close()
        return StudyResult(spec, list(results), where)
    if workers < 1:
        raise StudyError(f'workers must be >= 1, got {workers}')
    if workers == 1 or len(cases) == 1:
        return StudyResult(spec, [func(c) for c in cases], 'serial')
    with concurrent.futures.ProcessPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(func, cases))
    return StudyResult(spec, results, f'processes ({workers})')


# --- summaries for tables and plots ------------------------------------------------------


def format_level(name: str, value: Any) -> str:
    f = factor(name)
    if value is None:
        return '-'
    v = value * TABLE_SCALE.get(f.name, 1.0) if isinstance(value, float) else value
    try:
        return f.fmt.format(v)
    except (ValueError, TypeError):
        return str(v)


def main_effects(result: StudyResult) -> dict[str, list[tuple[Any, float, float]]]:
    """Per factor: (level, mean worst lift-off [m], mean worst slip [N]) over the cases at
    that level (the main effect of a full factorial)."""
    out = {}
    for name in result.spec.factors:
        levels: list = []
        for r in result.results:
            if r.case[name] not in levels:
                levels.append(r.case[name])
        rows = []
        for level in levels:
            sel = [r for r in result.results if r.case[name] == level and not r.error]
            rows.append((level, float(np.mean([r.worst_liftoff for r in sel])) if sel
                         else math.nan,
                         float(np.mean([r.worst_slip for r in sel])) if sel else math.nan))
        out[name] = rows
    return out
