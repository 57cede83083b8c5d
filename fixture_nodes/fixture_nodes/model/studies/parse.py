"""Reading a study spec (YAML, schema in docs/studies.md): every key checked, every case's
config built once, errors naming the key."""

from __future__ import annotations

import dataclasses
import itertools
import math
import pathlib
from typing import Any, NoReturn

import numpy as np
import yaml

from fixture_nodes.model.config import ConfigError
from fixture_nodes.model.config import load as config_module
from fixture_nodes.model.studies.cases import _describe, case_config
from fixture_nodes.model.studies.factors import factor
from fixture_nodes.model.studies.loads import _passes_wanted, slot_path
from fixture_nodes.model.studies.spec import (
    DESIGNS,
    EVALUATIONS,
    OperationSpec,
    StudyError,
    StudySpec,
    TruthCheckSpec,
)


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


def load_spec(path: str | pathlib.Path, config: str | pathlib.Path | None = None,
              samples: int | None = None) -> StudySpec:
    """Read and check a study spec. ``config`` is the base config (overrides the spec's
    ``config`` key), ``samples`` the number of cases of a random design (overrides
    ``samples``: the first cases of the same draw). Every case's config is built once
    here, so that an unknown factor or a bad level fails before anything runs."""
    path = pathlib.Path(path)
    data = _read_yaml(path, 'study spec')
    if samples is not None:
        if not isinstance(data, dict) or data.get('design') != 'random':
            raise StudyError(f'{path}: samples: only for design: random')
        data['samples'] = samples
    return parse_spec(data, path, config)


def fix_factor(spec: StudySpec, name: str, value: Any) -> StudySpec:
    """``spec`` with factor ``name`` at ``value`` in every case (a column of one level).
    For a truth study, ``static`` and ``criterion`` choose the variants compared."""
    f = factor(name)
    try:
        value = f.check(value)
    except ValueError as exc:
        raise StudyError(f'{f.name}: {exc}') from None
    if spec.truth is not None and f.name == 'static':
        return dataclasses.replace(spec, truth=dataclasses.replace(spec.truth,
                                                                    static=(value,)))
    if spec.truth is not None and f.name == 'criterion':
        return dataclasses.replace(spec, truth=dataclasses.replace(spec.truth,
                                                                    criteria=(value,)))
    if f.name in spec.factors:
        raise StudyError(f'the spec varies {f.name} already (factor levels '
                         f'{sorted({repr(c[f.name]) for c in spec.cases})})')
    return dataclasses.replace(
        spec, cases=tuple({**c, f.name: value} for c in spec.cases),
        factors=spec.factors + (f.name,),
        base={**spec.base, f.name: value} if spec.base else spec.base)


def parse_spec(data: Any, source: str | pathlib.Path = '<spec>',
               config: str | pathlib.Path | None = None) -> StudySpec:
    src = str(source)
    here = pathlib.Path(source).parent if src != '<spec>' else pathlib.Path('.')

    def fail(key: str, reason: str) -> NoReturn:
        raise StudyError(f'{src}: {key}: {reason}')

    if not isinstance(data, dict):
        raise StudyError(f'{src}: expected a mapping (name, design, factors, ...)')
    known = {'name', 'description', 'design', 'config', 'layouts', 'factors', 'case_order',
             'base', 'sweep', 'operation', 'samples', 'seed', 'evaluate', 'truth'}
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
    elif design == 'random':
        cases, columns = _random_cases(data, raw_layouts, layouts, canonical, levels_of, fail)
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
    if design != 'random':
        for key in ('samples', 'seed'):
            if key in data:
                fail(key, 'only for design: random')

    operation = _parse_operation(data.get('operation') or {}, fail)
    evaluate = data.get('evaluate', 'criteria')
    if evaluate not in EVALUATIONS:
        fail('evaluate', f'expected one of {", ".join(EVALUATIONS)}, got {evaluate!r}')
    truth = None
    if evaluate == 'truth':
        truth = _parse_truth(data.get('truth') or {}, fail)
        if operation.path != 'point':
            fail('operation.path', 'evaluate: truth needs path: point (the config machining '
                 'point on the uncut part)')
    elif data.get('truth') is not None:
        fail('truth', 'only with evaluate: truth')
    spec = StudySpec(str(data.get('name') or pathlib.Path(src).stem),
                     str(data.get('description') or '').strip(), design, columns,
                     tuple(cases), base, layouts, sources, operation,
                     pathlib.Path(source) if src != '<spec>' else None, evaluate, truth,
                     data.get('seed') if design == 'random' else None)
    settings = spec.settings()
    for i, case in enumerate(spec.cases):
        try:
            case_cfg, _ = case_config(case, settings)
            if operation.path == 'point' and (case_cfg.operation is None
                                              or case_cfg.operation.machining_point is None):
                raise StudyError('operation.path point needs operation.machining_point in '
                                 'the config')
            if operation.path == 'slot':
                if case_cfg.operation is None or case_cfg.operation.axial_depth is None:
                    raise StudyError('operation.path slot needs the config operation '
                                     '(tool, axial and radial depth)')
                path = slot_path(case_cfg, operation)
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


def _random_cases(data: dict, raw_layouts: dict, layouts: dict, canonical, levels_of,
                  fail) -> tuple[list[dict], tuple[str, ...]]:
    """design: random: ``samples`` cases drawn with numpy's default generator from
    ``seed``; each factor is a list of levels (drawn with equal probability), {choice:
    [...]}, {uniform: [low, high]} or {log_uniform: [low, high]}; a per-clamp factor
    (clamp_forces) draws one value per clamp of the case's layout. Values are rounded to
    4 significant digits (readable tables; still continuous for the purpose)."""
    samples = data.get('samples')
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        fail('samples', f'expected a number of cases >= 1, got {samples!r}')
    seed = data.get('seed', 0)
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        fail('seed', f'expected an integer >= 0, got {seed!r}')
    raw = data.get('factors')
    if not isinstance(raw, dict) or not raw:
        fail('factors', 'expected a mapping of factor -> levels or {uniform: [low, high]}')
    assert isinstance(raw, dict) and isinstance(samples, int)   # fail() raises
    if data.get('case_order') or data.get('sweep') or data.get('base'):
        fail('case_order' if data.get('case_order') else
             'sweep' if data.get('sweep') else 'base', 'not for design: random')
    draws: dict[str, tuple[str, Any]] = {}
    for k, how in raw.items():
        key = f'factors.{k}'
        name = canonical(k, key)
        f = factor(name)
        if isinstance(how, list):
            how = {'choice': how}
        if not isinstance(how, dict) or len(how) != 1 or next(iter(how)) not in (
                'choice', 'uniform', 'log_uniform'):
            fail(key, 'expected a list of levels, {choice: [...]}, {uniform: [low, high]} or '
                 '{log_uniform: [low, high]}')
        kind, values = next(iter(how.items()))
        if kind == 'choice':
            draws[name] = (kind, levels_of(k, values, f'{key}.choice'))
            continue
        if f.name == 'layout' or not isinstance(values, list) or len(values) != 2 or not all(
                isinstance(x, (int, float)) and not isinstance(x, bool) for x in values) \
                or not values[0] < values[1] or (kind == 'log_uniform' and values[0] <= 0):
            fail(f'{key}.{kind}', 'expected [low, high] numbers with low < high'
                 + (' and low > 0' if kind == 'log_uniform' else ''))
        if f.per_clamp:
            try:
                f.check([float(values[0]), float(values[1])])
            except ValueError as exc:
                fail(f'{key}.{kind}', f'{f.name}: {exc}')
        else:
            levels_of(k, [float(values[0]), float(values[1])], f'{key}.{kind}')
        draws[name] = (kind, (float(values[0]), float(values[1])))
    rng = np.random.default_rng(seed)
    order = sorted(draws, key=lambda n: n != 'layout')      # the layout first
    base_level = next(iter(raw_layouts)) if raw_layouts else None

    def clamps_of(level) -> int:
        doc = layouts[level if level in layouts else None]
        return sum(1 for e in doc.get('elements', []) if isinstance(e, dict)
                   and e.get('role') == 'clamp')

    def draw(kind: str, values, size: int | None = None):
        if kind == 'choice':
            return values[int(rng.integers(len(values)))]
        lo, hi = values
        x = (rng.uniform(lo, hi, size) if kind == 'uniform'
             else np.exp(rng.uniform(math.log(lo), math.log(hi), size)))
        return (tuple(float(f'{v:.4g}') for v in x) if size is not None
                else float(f'{x:.4g}'))

    cases = []
    for _ in range(samples):
        case: dict = {}
        for name in order:
            kind, values = draws[name]
            if factor(name).per_clamp and kind != 'choice':
                case[name] = draw(kind, values, clamps_of(case.get('layout', base_level)))
            else:
                case[name] = draw(kind, values)
        cases.append({k: case[k] for k in draws})
    return cases, tuple(draws)


def _parse_truth(node: Any, fail) -> TruthCheckSpec:
    from fixture_nodes.model.config import CRITERIA, STATIC_VARIANTS
    from fixture_nodes.model.truth import CLAMP_MODELS
    if not isinstance(node, dict):
        fail('truth', 'expected a mapping')
    known = {f.name for f in dataclasses.fields(TruthCheckSpec)}
    extra = sorted(set(node) - known)
    if extra:
        fail(f'truth.{extra[0]}', f'unknown key (known: {", ".join(sorted(known))})')
    values: dict = {}
    for key, low, high in (('damping_ratio', 0.0, 1.0), ('slip_threshold', 0.0, None),
                           ('sample_rate', 0.0, None)):
        if key in node:
            v = node[key]
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v) \
                    or v < low or (high is not None and v >= high) \
                    or (key != 'damping_ratio' and v <= low):
                fail(f'truth.{key}', f'expected a number in the range of {key}, got {v!r}')
            values[key] = float(v)
    if 'substeps' in node:
        v = node['substeps']
        if isinstance(v, bool) or not isinstance(v, int) or v < 1:
            fail('truth.substeps', f'expected an integer >= 1, got {v!r}')
        values['substeps'] = v
    if 'clamp_model' in node:
        if node['clamp_model'] not in CLAMP_MODELS:
            fail('truth.clamp_model', f'expected one of {", ".join(CLAMP_MODELS)}, got '
                 f'{node["clamp_model"]!r}')
        values['clamp_model'] = node['clamp_model']
    for key, choices in (('static', STATIC_VARIANTS), ('criteria', CRITERIA)):
        if key in node:
            v = node[key]
            if not isinstance(v, list) or not v or any(x not in choices for x in v) \
                    or len(set(v)) != len(v):
                fail(f'truth.{key}', f'expected a list of distinct {", ".join(choices)}, got '
                     f'{v!r}')
            values[key] = tuple(v)
    return TruthCheckSpec(**values)
