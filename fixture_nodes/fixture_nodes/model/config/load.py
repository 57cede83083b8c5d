"""Fixture configuration: the YAML schema of the interface contract as typed objects.

:func:`load_config` reads a file, checks every key and value, and returns a frozen
:class:`FixtureConfig`. Anything wrong raises :class:`ConfigError` with one line that names
the file, the key path and the reason, e.g.
``fx.yaml: elements[2].normal: not a unit vector (|n| = 1.41)``.

Units are SI throughout (m, kg, N, Pa, rad, rad/s). Positions and normals are in the
``fixture`` frame; ``normal`` is the inward normal of the workpiece surface (thesis z_i)."""

from __future__ import annotations

import math
import pathlib
import re
from typing import Any

import numpy as np
import yaml

from fixture_nodes.model.config.schema import (
    BoxShape,
    ConfigError,
    CRITERIA,
    Element,
    ElementBody,
    ElementType,
    FixtureConfig,
    Material,
    MAX_BYTES,
    MAX_DEPTH,
    MAX_ELEMENTS,
    MeshShape,
    MILLING_MODES,
    ModelOptions,
    NORMAL_TOLERANCE,
    Operation,
    RANGES,
    ROLES,
    SensorMount,
    STATIC_VARIANTS,
    SURFACE_TOLERANCE,
    Tool,
    UNIT_TOLERANCE,
    Workpiece,
)


class _Loader(yaml.SafeLoader):
    """SafeLoader that refuses duplicate keys instead of keeping the last one."""


def _construct_mapping(loader: _Loader, node: yaml.MappingNode, deep: bool = False) -> dict:
    seen = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=deep)
        if key in seen:
            raise ConfigError(f'line {key_node.start_mark.line + 1}: duplicate key {key!r}')
        seen.add(key)
    return yaml.SafeLoader.construct_mapping(loader, node, deep=deep)


_Loader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


# PyYAML follows YAML 1.1, where `70.3e9` (no exponent sign) is a string; accept the
# YAML 1.2 float forms that people write for moduli, as the contract's own example does.
_Loader.yaml_implicit_resolvers = {k: list(v) for k, v in
                                   yaml.SafeLoader.yaml_implicit_resolvers.items()}


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r"""^(?:[-+]?(?:[0-9][0-9_]*)\.[0-9_]*(?:[eE][-+]?[0-9]+)?
                   |[-+]?(?:[0-9][0-9_]*)(?:[eE][-+]?[0-9]+)
                   |\.[0-9_]+(?:[eE][-+]?[0-9]+)?
                   |[-+]?\.(?:inf|Inf|INF)
                   |\.(?:nan|NaN|NAN))$""", re.X),
    list('-+0123456789.'))


class _Reader:
    """Walks the parsed YAML and raises ConfigError naming the key path."""

    def __init__(self, source: str):
        self.source = source

    def fail(self, path: str, reason: str) -> None:
        raise ConfigError(f'{self.source}: {path or "top level"}: {reason}')

    def mapping(self, node: Any, path: str, required: tuple[str, ...],
                optional: tuple[str, ...] = ()) -> dict:
        if not isinstance(node, dict):
            self.fail(path, f'expected a mapping, got {type(node).__name__}')
        for key in node:
            if key not in required and key not in optional:
                allowed = ', '.join(required + optional)
                self.fail(_join(path, key), f'unknown key (allowed here: {allowed})')
        for key in required:
            if key not in node or node[key] is None:
                self.fail(_join(path, key), 'missing value')
        return node

    def table(self, node: Any, path: str) -> dict:
        """A mapping whose keys are user-chosen names (materials, element types)."""
        if not isinstance(node, dict) or not node:
            self.fail(path, 'expected a non-empty mapping of names to entries')
        return node

    def number(self, node: Any, path: str, low: float | None = None,
               high: float | None = None, low_open: bool = False) -> float:
        if isinstance(node, bool) or not isinstance(node, (int, float)):
            self.fail(path, f'expected a number, got {_short(node)}')
        value = float(node)
        if not math.isfinite(value):
            self.fail(path, f'not a finite number ({value})')
        if low is not None and (value < low or (low_open and value == low)):
            self.fail(path, f'must be {">" if low_open else ">="} {low:g}, got {value:g}')
        if high is not None and value > high:
            self.fail(path, f'must be <= {high:g}, got {value:g}')
        return value

    def ranged(self, node: Any, path: str, quantity: str) -> float:
        """A number within ``RANGES[quantity]`` (schema.py, shared with the CLI)."""
        value = self.number(node, path)
        problem = RANGES[quantity].problem(value)
        if problem is not None:
            self.fail(path, problem)
        return value

    def positive(self, node: Any, path: str) -> float:
        return self.number(node, path, low=0.0, low_open=True)

    def integer(self, node: Any, path: str, low: int = 0) -> int:
        if isinstance(node, bool) or not isinstance(node, int):
            self.fail(path, f'expected an integer, got {_short(node)}')
        if node < low:
            self.fail(path, f'must be >= {low}, got {node}')
        return int(node)

    def string(self, node: Any, path: str) -> str:
        if not isinstance(node, str) or not node:
            self.fail(path, f'expected a non-empty string, got {_short(node)}')
        return node

    def vector(self, node: Any, path: str, length: int = 3,
               quantity: str | None = None) -> np.ndarray:
        if not isinstance(node, (list, tuple)) or len(node) != length:
            self.fail(path, f'expected a list of {length} numbers, got {_short(node)}')
        if quantity is not None:
            return np.array([self.ranged(v, f'{path}[{i}]', quantity)
                             for i, v in enumerate(node)])
        return np.array([self.number(v, f'{path}[{i}]') for i, v in enumerate(node)])

    def unit_vector(self, node: Any, path: str) -> np.ndarray:
        v = self.vector(node, path)
        norm = float(np.linalg.norm(v))
        if abs(norm - 1.0) > UNIT_TOLERANCE:
            self.fail(path, f'not a unit vector (|n| = {norm:.6g})')
        return v

    def choice(self, node: Any, path: str, choices: tuple[str, ...]) -> str:
        if node not in choices:
            self.fail(path, f'must be one of {", ".join(choices)}, got {_short(node)}')
        return node


def _join(path: str, key: Any) -> str:
    return f'{path}.{key}' if path else str(key)


def load_config(path: str | pathlib.Path) -> FixtureConfig:
    """Load and validate a fixture configuration file (YAML, SI units)."""
    path = pathlib.Path(path)
    try:
        with path.open('rb') as f:
            raw = f.read(MAX_BYTES + 1)
    except OSError as exc:
        raise ConfigError(f'{path}: cannot read: {exc.strerror}') from None
    if len(raw) > MAX_BYTES:
        raise ConfigError(f'{path}: larger than {MAX_BYTES // 2 ** 20} MiB: not a fixture config')
    try:
        text = raw.decode('utf-8')
    except UnicodeDecodeError as exc:
        line = raw[:exc.start].count(b'\n') + 1
        raise ConfigError(f'{path}: line {line}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at '
                          f'offset {exc.start}): a fixture config is a YAML text file') from None
    try:
        _check_depth(text)
        data = yaml.load(text, Loader=_Loader)  # noqa: S506 (a SafeLoader subclass)
    except ConfigError as exc:
        raise ConfigError(f'{path}: {exc}') from None
    except yaml.YAMLError as exc:
        mark = getattr(exc, 'problem_mark', None)
        where = f'line {mark.line + 1}: ' if mark is not None else ''
        problem = getattr(exc, 'problem', None) or str(exc).splitlines()[0]
        if isinstance(exc, yaml.reader.ReaderError):   # a control character, a NUL byte
            where = f'line {text.count(chr(10), 0, exc.position) + 1}: '
        raise ConfigError(f'{path}: {where}invalid YAML: {problem}') from None
    return parse_config(data, source=path)


def _check_depth(text: str) -> None:
    """ConfigError if lists and mappings nest deeper than MAX_DEPTH (PyYAML builds the
    document recursively; its event parser, used here, does not)."""
    depth = 0
    for event in yaml.parse(text, Loader=_Loader):
        if isinstance(event, (yaml.SequenceStartEvent, yaml.MappingStartEvent)):
            depth += 1
            if depth > MAX_DEPTH:
                raise ConfigError(f'line {event.start_mark.line + 1}: lists and mappings '
                                  f'nested more than {MAX_DEPTH} deep: not a fixture config')
        elif isinstance(event, (yaml.SequenceEndEvent, yaml.MappingEndEvent)):
            depth -= 1


def parse_config(data: Any, source: str | pathlib.Path = '<config>') -> FixtureConfig:
    """Validate an already parsed YAML document (see :func:`load_config`)."""
    r = _Reader(str(source))
    top = r.mapping(data, '', required=(
        'name', 'gravity', 'materials', 'workpiece', 'friction', 'element_types', 'elements',
        'sensors'), optional=('description', 'operation', 'model'))

    materials = {}
    r.table(top['materials'], 'materials')
    for name, props in top['materials'].items():
        p = f'materials.{name}'
        props = r.mapping(props, p, required=('youngs_modulus', 'poisson_ratio'),
                          optional=('density', 'yield_strength'))
        materials[name] = Material(
            name=str(name),
            youngs_modulus=r.ranged(props['youngs_modulus'], f'{p}.youngs_modulus',
                                    'youngs_modulus'),
            poisson_ratio=r.ranged(props['poisson_ratio'], f'{p}.poisson_ratio',
                                   'poisson_ratio'),
            density=(r.ranged(props['density'], f'{p}.density', 'density')
                     if props.get('density') is not None else None),
            yield_strength=(r.ranged(props['yield_strength'], f'{p}.yield_strength',
                                     'yield_strength')
                            if props.get('yield_strength') is not None else None))

    def material(node: Any, path: str) -> Material:
        name = r.string(node, path)
        if name not in materials:
            r.fail(path, f'unknown material {name!r} (defined: {", ".join(materials)})')
        return materials[name]

    base = pathlib.Path(source).parent if source != '<config>' else pathlib.Path('.')
    wp = r.mapping(top['workpiece'], 'workpiece', required=('material', 'shape'))
    wp_material = material(wp['material'], 'workpiece.material')
    if wp_material.density is None:
        r.fail(f'materials.{wp_material.name}.density', 'missing value (needed for the workpiece)')
    shape_node = r.mapping(wp['shape'], 'workpiece.shape', required=(), optional=('box', 'mesh'))
    if len(shape_node) != 1:
        r.fail('workpiece.shape', 'give exactly one of box, mesh')
    if 'box' in shape_node:
        box = r.mapping(shape_node['box'], 'workpiece.shape.box', required=('size',),
                        optional=('center',))
        size = r.vector(box['size'], 'workpiece.shape.box.size', quantity='length')
        if np.any(size <= 0):
            r.fail('workpiece.shape.box.size', f'edge lengths must be > 0, got {size.tolist()}')
        center = (r.vector(box['center'], 'workpiece.shape.box.center', quantity='coordinate')
                  if box.get('center') is not None else np.zeros(3))
        shape: BoxShape | MeshShape = BoxShape(size=size, center=center)
    else:
        shape = _load_mesh(r, base / r.string(shape_node['mesh'], 'workpiece.shape.mesh'))
    workpiece = Workpiece(material=wp_material, shape=shape)

    friction = r.mapping(top['friction'], 'friction', required=('static',))
    mu = r.ranged(friction['static'], 'friction.static', 'friction')

    types = {}
    r.table(top['element_types'], 'element_types')
    for name, node in top['element_types'].items():
        p = f'element_types.{name}'
        node = r.mapping(node, p, required=('material', 'tip_radius', 'body'))
        body = r.mapping(node['body'], f'{p}.body', required=('shape', 'diameter', 'length'))
        types[name] = ElementType(
            name=str(name), material=material(node['material'], f'{p}.material'),
            tip_radius=r.ranged(node['tip_radius'], f'{p}.tip_radius', 'length'),
            body=ElementBody(
                shape=r.choice(body['shape'], f'{p}.body.shape', ('cylinder',)),
                diameter=r.ranged(body['diameter'], f'{p}.body.diameter', 'length'),
                length=r.ranged(body['length'], f'{p}.body.length', 'length')))

    if not isinstance(top['elements'], list) or not top['elements']:
        r.fail('elements', 'expected a non-empty list of locators and clamps')
    if len(top['elements']) > MAX_ELEMENTS:
        r.fail('elements', f'{len(top["elements"])} elements, more than the {MAX_ELEMENTS} '
               'the static model is built for (its cost grows as the cube of the contacts)')
    elements = []
    names: set[str] = set()
    for i, node in enumerate(top['elements']):
        p = f'elements[{i}]'
        if isinstance(node, dict) and isinstance(node.get('name'), str):
            p = f'{p} ({node["name"]})'
        node = r.mapping(node, p, required=('name', 'role', 'type', 'position', 'normal'),
                         optional=('surface_radius', 'force', 'force_range'))
        name = r.string(node['name'], f'{p}.name')
        if name in names:
            r.fail(f'{p}.name', f'duplicate element name {name!r}')
        names.add(name)
        role = r.choice(node['role'], f'{p}.role', ROLES)
        type_name = r.string(node['type'], f'{p}.type')
        if type_name not in types:
            r.fail(f'{p}.type', f'unknown element type {type_name!r} (defined: '
                   f'{", ".join(types) or "none"})')
        position = r.vector(node['position'], f'{p}.position', quantity='coordinate')
        normal = r.unit_vector(node['normal'], f'{p}.normal')
        radius = (r.ranged(node['surface_radius'], f'{p}.surface_radius', 'surface_radius')
                  if node.get('surface_radius') is not None else math.inf)
        force = force_range = None
        if role == 'clamp':
            for key in ('force', 'force_range'):
                if node.get(key) is None:
                    r.fail(f'{p}.{key}', 'missing value (required for a clamp)')
            force = r.ranged(node['force'], f'{p}.force', 'force')
            lo, hi = r.vector(node['force_range'], f'{p}.force_range', length=2,
                              quantity='force')
            if not 0.0 <= lo < hi:
                r.fail(f'{p}.force_range', f'expected 0 <= min < max, got [{lo:g}, {hi:g}]')
            if not lo <= force <= hi:
                r.fail(f'{p}.force', f'{force:g} N is outside force_range [{lo:g}, {hi:g}] N')
            force_range = (float(lo), float(hi))
        else:
            for key in ('force', 'force_range'):
                if key in node:
                    r.fail(f'{p}.{key}', 'only clamps take a force (this is a locator)')
        distance, surface_normals = shape.surface_check(position)
        if distance > SURFACE_TOLERANCE:
            r.fail(f'{p}.position', f'not on the workpiece surface ({distance * 1e3:.3f} mm '
                   f'away, tolerance {SURFACE_TOLERANCE * 1e3:g} mm)')
        if not any(float(np.dot(normal, n)) >= math.cos(NORMAL_TOLERANCE)
                   for n in surface_normals):
            inward = ' or '.join(_fmt(n) for n in surface_normals)
            r.fail(f'{p}.normal', f'{_fmt(normal)} is not the inward normal of the workpiece '
                   f'surface at the contact ({inward})')
        elements.append(Element(index=i, name=name, role=role, type=types[type_name],
                                position=position, normal=normal, surface_radius=radius,
                                force=force, force_range=force_range))

    sensors_node = r.mapping(top['sensors'], 'sensors', required=('dynamometer',),
                             optional=('accelerometer',))
    sensors = {}
    for kind, node in sensors_node.items():
        p = f'sensors.{kind}'
        needs_position = kind == 'accelerometer'
        node = r.mapping(node, p, required=('frame_id',) + (('position',) if needs_position
                                                            else ()),
                         optional=('rotation_rpy',))
        sensors[kind] = SensorMount(
            frame_id=r.string(node['frame_id'], f'{p}.frame_id'),
            rotation_rpy=(r.vector(node['rotation_rpy'], f'{p}.rotation_rpy')
                          if node.get('rotation_rpy') is not None else np.zeros(3)),
            position=r.vector(node['position'], f'{p}.position') if needs_position else None)

    operation = (_parse_operation(r, top['operation'], len([e for e in elements
                                                             if e.is_clamp]))
                 if top.get('operation') is not None else None)

    model = ModelOptions()
    if top.get('model') is not None:
        node = r.mapping(top['model'], 'model', required=(),
                         optional=('yield_limit', 'criterion', 'damping_ratio', 'static'))
        if 'yield_limit' in node and not isinstance(node['yield_limit'], bool):
            r.fail('model.yield_limit', f'expected true or false, got {node["yield_limit"]!r}')
        model = ModelOptions(
            yield_limit=node.get('yield_limit', False),
            criterion=r.choice(node.get('criterion', 'thesis'), 'model.criterion', CRITERIA),
            damping_ratio=r.ranged(node.get('damping_ratio', 0.0), 'model.damping_ratio',
                                   'damping_ratio'),
            static=r.choice(node.get('static', 'optimum'), 'model.static', STATIC_VARIANTS))

    config = FixtureConfig(
        name=r.string(top['name'], 'name'),
        description=str(top.get('description') or ''),
        gravity=r.vector(top['gravity'], 'gravity', quantity='gravity'), materials=materials,
        workpiece=workpiece,
        friction_static=mu, element_types=types, elements=tuple(elements), sensors=sensors,
        operation=operation, model=model,
        source=pathlib.Path(source) if source != '<config>' else None)

    rank = int(np.linalg.matrix_rank(config.configuration_matrix()))
    if rank < 6:
        r.fail('elements', f'the layout cannot restrain the workpiece: the configuration '
               f'matrix [S] (6 x {3 * len(elements)}) has rank {rank}, needs 6')
    return config


def _parse_operation(r: _Reader, node: Any, n_clamps: int) -> Operation:
    p = 'operation'
    node = r.mapping(node, p, required=(), optional=(
        'tool', 'spindle_speed', 'feed_per_tooth', 'radial_depth', 'axial_depth',
        'milling_mode', 'feed_direction', 'passes', 'clamp_forces_by_pass',
        'machining_point', 'material_preset', 'work_offset'))
    tool = None
    if node.get('tool') is not None:
        t = r.mapping(node['tool'], f'{p}.tool', required=(
            'diameter', 'flutes'), optional=('id', 'flute_length', 'corner_radius',
                                             'helix_angle'))
        diameter = r.ranged(t['diameter'], f'{p}.tool.diameter', 'length')
        tool = Tool(
            id=str(t.get('id', '')), diameter=diameter,
            flute_length=(r.ranged(t['flute_length'], f'{p}.tool.flute_length', 'length')
                          if t.get('flute_length') is not None else 2.0 * diameter),
            corner_radius=r.number(t.get('corner_radius', 0.0), f'{p}.tool.corner_radius',
                                   0.0, diameter / 2.0),
            flutes=r.integer(t['flutes'], f'{p}.tool.flutes', low=1),
            helix_angle=r.ranged(t.get('helix_angle', 0.0), f'{p}.tool.helix_angle',
                                 'helix_angle'))

    def opt_ranged(key: str, quantity: str) -> float | None:
        return r.ranged(node[key], f'{p}.{key}', quantity) if node.get(key) is not None \
            else None

    by_pass = {}
    if node.get('clamp_forces_by_pass') is not None:
        table = r.table(node['clamp_forces_by_pass'], f'{p}.clamp_forces_by_pass')
        for key, forces in table.items():
            kp = f'{p}.clamp_forces_by_pass.{key}'
            index = r.integer(key, kp, low=1)
            by_pass[index] = tuple(float(f) for f in r.vector(forces, kp, length=n_clamps,
                                                              quantity='force'))
    direction = None
    if node.get('feed_direction') is not None:
        direction = r.unit_vector(node['feed_direction'], f'{p}.feed_direction')
    return Operation(
        tool=tool, spindle_speed=opt_ranged('spindle_speed', 'spindle_speed'),
        feed_per_tooth=opt_ranged('feed_per_tooth', 'feed_per_tooth'),
        radial_depth=opt_ranged('radial_depth', 'length'),
        axial_depth=opt_ranged('axial_depth', 'length'),
        milling_mode=(r.choice(node['milling_mode'], f'{p}.milling_mode', MILLING_MODES)
                      if node.get('milling_mode') is not None else None),
        feed_direction=direction,
        passes=r.integer(node['passes'], f'{p}.passes', 1) if node.get('passes') else None,
        machining_point=(r.vector(node['machining_point'], f'{p}.machining_point',
                                  quantity='coordinate')
                         if node.get('machining_point') is not None else None),
        material_preset=(r.string(node['material_preset'], f'{p}.material_preset')
                         if node.get('material_preset') is not None else None),
        work_offset=(r.vector(node['work_offset'], f'{p}.work_offset', quantity='coordinate')
                     if node.get('work_offset') is not None else None),
        clamp_forces_by_pass=by_pass)


def _load_mesh(r: _Reader, path: pathlib.Path) -> MeshShape:
    import trimesh
    if not path.is_file():
        r.fail('workpiece.shape.mesh', f'file not found: {path}')
    try:
        mesh = trimesh.load_mesh(path)
    except Exception as exc:  # trimesh raises many kinds for bad files
        r.fail('workpiece.shape.mesh', f'cannot read {path.name}: {exc}')
    if not mesh.is_watertight or mesh.volume <= 0:
        r.fail('workpiece.shape.mesh', f'{path.name} is not a closed solid (watertight mesh '
               'with positive volume)')
    return MeshShape(path=path, mesh=mesh)


def _short(node: Any, width: int = 60) -> str:
    """repr of a YAML value, cut to ``width`` characters (one line)."""
    text = repr(node)
    return text if len(text) <= width else text[:width - 3] + '...'


def _fmt(v: np.ndarray) -> str:
    return '[' + ', '.join(f'{x:.4g}' for x in v) + ']'
