"""Parameter declaration with descriptors and ranges, and on-set validation."""

from __future__ import annotations

from collections.abc import Callable
import math
import textwrap

from rcl_interfaces.msg import (
    FloatingPointRange,
    IntegerRange,
    ParameterDescriptor,
    SetParametersResult,
)
from rclpy.node import Node
from rclpy.parameter import Parameter


def declare(node: Node, name: str, default, description: str, *, low=None, high=None,
            read_only: bool = False):
    """Declare a parameter with a descriptor (and a range for numbers); return its value."""
    descriptor = ParameterDescriptor(description=description, read_only=read_only)
    if isinstance(default, bool):
        pass
    elif isinstance(default, float) and (low is not None or high is not None):
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=float(-math.inf if low is None else low),
            to_value=float(math.inf if high is None else high), step=0.0)]
    elif isinstance(default, int) and (low is not None or high is not None):
        descriptor.integer_range = [IntegerRange(
            from_value=int(-2 ** 31 if low is None else low),
            to_value=int(2 ** 31 - 1 if high is None else high), step=1)]
    return node.declare_parameter(name, default, descriptor).value


def on_set(node: Node, checks: dict[str, Callable[[object], str | None]]) -> None:
    """Install a validation callback: ``checks[name](value)`` returns a reason to refuse."""
    def callback(params: list[Parameter]) -> SetParametersResult:
        for p in params:
            check = checks.get(p.name)
            reason = check(p.value) if check else None
            if reason:
                return SetParametersResult(successful=False, reason=f'{p.name}: {reason}')
        return SetParametersResult(successful=True)
    node.add_on_set_parameters_callback(callback)


# --- parameter schemas -----------------------------------------------------------------
#
# Each node's parameters are described once, in a YAML file beside its module
# (``nodes/<node>_parameters.yaml``) in the format of generate_parameter_library
# (https://github.com/PickNikRobotics/generate_parameter_library): per parameter ``type``,
# ``default_value``, ``description``, ``read_only`` and ``validation`` (``bounds<>``,
# ``gt<>``, ``gt_eq<>``, ``lt<>``, ``lt_eq<>``, ``one_of<>``, ``not_empty<>``). That library
# generates C++/Python code at build time and has no wheel here, so this small reader
# applies the same files at run time: every parameter declared with its descriptor,
# validated before a set is accepted, applied after it (rclpy calls on-set callbacks
# newest first, so validation and application are separate callbacks), read-only ones
# refused. cell_params.yaml and the parameter tables of docs/nodes.md are generated from
# these files (``make params``, :func:`main`) and a test checks them.

TYPES = {'bool': bool, 'int': int, 'double': float, 'string': str,
         'string_array': list, 'double_array': list, 'int_array': list, 'bool_array': list}


class ParameterSpec:
    """One parameter of a schema."""

    def __init__(self, name: str, entry: dict, source: str):
        self.name = name
        self.type = entry.get('type')
        if self.type not in TYPES:
            raise ValueError(f'{source}: {name}: type {self.type!r} not one of {sorted(TYPES)}')
        self.default = entry.get('default_value')
        if self.type == 'double' and isinstance(self.default, int):
            self.default = float(self.default)
        self.description = str(entry.get('description', ''))
        self.read_only = bool(entry.get('read_only', False))
        self.validation = dict(entry.get('validation') or {})
        known = {'bounds<>', 'gt<>', 'gt_eq<>', 'lt<>', 'lt_eq<>', 'one_of<>', 'not_empty<>'}
        unknown = set(self.validation) - known
        if unknown:
            raise ValueError(f'{source}: {name}: unknown validation {sorted(unknown)}')
        for key, args in self.validation.items():
            if key in ('one_of<>', 'not_empty<>'):
                continue
            if not (isinstance(args, list) and all(
                    isinstance(a, (int, float)) and not isinstance(a, bool) for a in args)):
                raise ValueError(f'{source}: {name}: {key} {args!r} is not a list of numbers '
                                 '(YAML reads 1.0e5 as text: write 1.0e+5)')
        reason = self.check(self.default)
        if reason:
            raise ValueError(f'{source}: {name}: the default {self.default!r} {reason}')

    def check(self, value) -> str | None:
        """Why ``value`` is not acceptable, or None."""
        v = self.validation
        if self.type in ('double', 'int') and isinstance(value, (int, float)):
            if not math.isfinite(float(value)):
                return 'must be finite'
            lo, hi = v.get('bounds<>', (None, None))
            if lo is not None and not lo <= value <= hi:
                return f'must be in [{lo}, {hi}]'
            for key, ok, word in (('gt<>', lambda a, b: a > b, '>'),
                                  ('gt_eq<>', lambda a, b: a >= b, '>='),
                                  ('lt<>', lambda a, b: a < b, '<'),
                                  ('lt_eq<>', lambda a, b: a <= b, '<=')):
                if key in v and not ok(value, v[key][0]):
                    return f'must be {word} {v[key][0]}'
        if 'one_of<>' in v and value not in v['one_of<>'][0]:
            return f'must be one of {", ".join(repr(c) for c in v["one_of<>"][0])}'
        if 'not_empty<>' in v and not value:
            return 'must not be empty'
        return None

    def valid_text(self) -> str:
        """The validation in words, for the docs."""
        words = {'gt<>': '>', 'gt_eq<>': '>=', 'lt<>': '<', 'lt_eq<>': '<='}
        parts = []
        for key, value in self.validation.items():
            if key == 'bounds<>':
                parts.append(f'{value[0]} .. {value[1]}')
            elif key == 'one_of<>':
                parts.append(', '.join(f'`{v!r}`' for v in value[0]))
            elif key == 'not_empty<>':
                parts.append('not empty')
            else:
                parts.append(f'{words[key]} {value[0]}')
        return '; '.join(parts)

    def descriptor(self) -> ParameterDescriptor:
        d = ParameterDescriptor(description=self.description, read_only=self.read_only)
        lo, hi = self.validation.get('bounds<>', (None, None))
        if lo is not None and self.type == 'double':
            d.floating_point_range = [FloatingPointRange(from_value=float(lo),
                                                         to_value=float(hi), step=0.0)]
        elif lo is not None and self.type == 'int':
            d.integer_range = [IntegerRange(from_value=int(lo), to_value=int(hi), step=1)]
        return d


class ParameterSchema:
    """The parameters of one node, from its generate_parameter_library YAML file."""

    def __init__(self, node_name: str, specs: dict[str, ParameterSpec], path=None):
        self.node_name = node_name
        self.specs = specs
        self.path = path

    @classmethod
    def load(cls, path) -> ParameterSchema:
        import pathlib

        import yaml
        path = pathlib.Path(path)
        data = yaml.safe_load(path.read_text())
        if not isinstance(data, dict) or len(data) != 1:
            raise ValueError(f'{path}: expected one mapping: node name -> parameters')
        (node_name, params), = data.items()
        return cls(node_name, {name: ParameterSpec(name, entry, str(path))
                               for name, entry in params.items()}, path)

    @classmethod
    def of_module(cls, module_file: str) -> ParameterSchema:
        """The schema beside a node module: ``<module>_parameters.yaml``."""
        import pathlib
        p = pathlib.Path(module_file)
        return cls.load(p.with_name(f'{p.stem}_parameters.yaml'))

    def install(self, node: Node) -> None:
        """Declare every parameter on ``node`` (its value as attribute of the same name),
        validate sets before they are accepted and apply them after (then call
        ``node.on_parameters_changed(names)`` if the node has it)."""
        for name, spec in self.specs.items():
            default = spec.default
            if spec.type.endswith('_array') and not default:
                # rclpy cannot type an empty list (it infers a byte array): declared by
                # its type, the parameter is "not set" until given, and reads as [].
                ptype = {'string_array': Parameter.Type.STRING_ARRAY,
                         'double_array': Parameter.Type.DOUBLE_ARRAY,
                         'int_array': Parameter.Type.INTEGER_ARRAY,
                         'bool_array': Parameter.Type.BOOL_ARRAY}[spec.type]
                value = node.declare_parameter(name, ptype, spec.descriptor()).value
                value = [] if value is None else list(value)
            else:
                value = node.declare_parameter(name, default, spec.descriptor()).value
                if spec.type.endswith('_array'):
                    value = list(value)
            setattr(node, name, value)

        def validate(params: list[Parameter]) -> SetParametersResult:
            for p in params:
                spec = self.specs.get(p.name)
                reason = spec.check(p.value) if spec is not None else None
                if reason:
                    return SetParametersResult(successful=False,
                                               reason=f'{p.name}: {p.value!r} {reason}')
            return SetParametersResult(successful=True)

        def apply(params: list[Parameter]) -> None:
            names = set()
            for p in params:
                if p.name in self.specs:
                    value = p.value
                    setattr(node, p.name, list(value) if isinstance(value, (list, tuple))
                            or hasattr(value, 'tolist') else value)
                    names.add(p.name)
            hook = getattr(node, 'on_parameters_changed', None)
            if names and hook is not None:
                hook(names)

        node.add_on_set_parameters_callback(validate)
        node.add_post_set_parameters_callback(apply)

    # --- generated files ----------------------------------------------------------------

    def params_yaml(self) -> str:
        """This node's section of cell_params.yaml: every parameter at its default."""
        lines = [f'/**/{self.node_name}:', '  ros__parameters:']
        for name, spec in self.specs.items():
            lines.extend(f'    # {line}' for line in textwrap.wrap(spec.description, 85))
            if isinstance(spec.default, list) and not spec.default:
                # A params file cannot type an empty list: left to the schema's default.
                lines.append(f'    # {name}: []')
            else:
                lines.append(f'    {name}: {_yaml_value(spec.default)}')
        return '\n'.join(lines) + '\n'

    def markdown(self) -> str:
        """The parameter table of docs/nodes.md."""
        rows = ['| parameter | type | default | valid | meaning |', '|---|---|---|---|---|']
        for name, spec in self.specs.items():
            kind = spec.type + (' (read-only)' if spec.read_only else '')
            rows.append(f'| `{name}` | {kind} | `{_yaml_value(spec.default)}` '
                        f'| {spec.valid_text()} | {spec.description} |')
        return '\n'.join(rows) + '\n'


def _yaml_value(value) -> str:
    """A parameter value as YAML that every reader types the same (floats with a point)."""
    import json
    if isinstance(value, float):
        text = repr(value)
        if 'e' in text and '.' not in text:
            text = text.replace('e', '.0e')
        return text
    if isinstance(value, list):
        return '[' + ', '.join(_yaml_value(v) for v in value) + ']'
    return json.dumps(value)


# --- the generated files: cell_params.yaml and the tables of docs/nodes.md --------------

PARAMS_HEADER = """\
# Parameters of the fixture cell nodes (ROS 2 params file; `fixture-cell run` and
# launch/cell.launch.py load it), every one at its default. GENERATED from the schemas
# fixture_nodes/nodes/*_parameters.yaml by `make params`; edit the schemas, not this
# file (tests/ros/test_params.py checks that the two agree).
# fixture_config is given on the command line or as the launch argument. `/**/` matches
# the node in any namespace (`fixture-cell run --namespace`, `__ns:=`).
/**:
  ros__parameters:
    use_sim_time: false
"""


def schemas() -> list[ParameterSchema]:
    """The schemas of every node of the package, in pipeline order."""
    import pathlib
    order = ['geometry_node', 'dynamics_node', 'stability_node', 'accel_monitor_node',
             'view_node', 'clamp_planner_node']
    nodes = pathlib.Path(__file__).resolve().parents[1] / 'nodes'
    found = {p.name[:-len('_parameters.yaml')]: p
             for p in nodes.glob('*_parameters.yaml')}
    names = [n for n in order if n in found] + sorted(set(found) - set(order))
    return [ParameterSchema.load(found[n]) for n in names]


def cell_params_text() -> str:
    """The text of config/cell_params.yaml."""
    return PARAMS_HEADER + ''.join('\n' + s.params_yaml() for s in schemas())


def docs_tables(text: str) -> str:
    """``text`` (docs/nodes.md) with each ``<!-- parameters: NODE -->`` ...
    ``<!-- /parameters -->`` block replaced by the node's table."""
    import re
    for schema in schemas():
        pattern = re.compile(rf'(<!-- parameters: {schema.node_name} -->\n).*?'
                             r'(<!-- /parameters -->)', re.S)
        if not pattern.search(text):
            raise ValueError(f'no parameter block for {schema.node_name} in the docs')
        table = schema.markdown()
        text = pattern.sub(lambda m, t=table: m.group(1) + t + m.group(2), text)
    return text


def main(argv: list[str] | None = None) -> int:
    """Write config/cell_params.yaml and the tables of docs/nodes.md from the schemas
    (``--check``: only say whether they are up to date)."""
    import argparse
    import pathlib
    parser = argparse.ArgumentParser(prog='scripts/generate_params.py',
                                     description=main.__doc__)
    parser.add_argument('--check', action='store_true')
    args = parser.parse_args(argv)
    package = pathlib.Path(__file__).resolve().parents[2]
    targets = {package / 'config' / 'cell_params.yaml': lambda _: cell_params_text(),
               package.parent / 'docs' / 'nodes.md': docs_tables}
    stale = []
    for path, make in targets.items():
        old = path.read_text() if path.is_file() else ''
        new = make(old)
        if new != old:
            stale.append(str(path))
            if not args.check:
                path.write_text(new)
    if args.check and stale:
        print('out of date with the schemas: ' + ', '.join(stale))
        return 1
    return 0

