"""``fixture-cell``: the command line of the fixture cell suite.

Every subcommand calls the model library (:mod:`fixture_nodes.model`); none of them
needs a running ROS graph unless it says so.
"""

import argparse
import sys

import numpy as np

from fixture_nodes import __version__
from fixture_nodes.model.config import ConfigError, FixtureConfig, load_config


def _vec(v: np.ndarray, scale: float = 1.0, fmt: str = '{:8.2f}') -> str:
    return ' '.join(fmt.format(x * scale) for x in v)


def format_fixture(config: FixtureConfig) -> str:
    """Human-readable summary of a fixture configuration (positions in mm)."""
    wp = config.workpiece
    lines = [f'fixture: {config.name}']
    if config.description:
        lines.append(f'  {config.description.strip()}')
    if config.source is not None:
        lines.append(f'  file: {config.source}')
    shape = wp.shape
    if hasattr(shape, 'size'):
        geometry = (f'box {_vec(shape.size, 1e3, "{:.1f}").replace(" ", " x ")} mm '
                    f'centred at [{_vec(shape.center, 1e3, "{:.1f}")}] mm')
    else:
        geometry = f'mesh {shape.path.name}'
    lines += [
        f'workpiece: {geometry}, {wp.material.name}',
        f'  volume {wp.volume * 1e6:.1f} cm^3, mass {wp.mass:.3f} kg, '
        f'weight {wp.mass * np.linalg.norm(config.gravity):.1f} N',
        f'friction: mu_s = {config.friction_static:g}',
        f'gravity: [{_vec(config.gravity, 1.0, "{:g}")}] m/s^2',
        '',
        f'elements ({len(config.locators)} locators, {len(config.clamps)} clamps; '
        'positions in mm, fixture frame; normal = inward workpiece normal):',
        f'  {"#":>2} {"name":<6} {"role":<8} {"type":<10} {"x":>8} {"y":>8} {"z":>8}   '
        f'{"normal":<20} {"force [N]":>10} {"range [N]":>18}',
    ]
    for e in config.elements:
        force = f'{e.force:10.1f}' if e.is_clamp else f'{"":>10}'
        rng = (f'{e.force_range[0]:8.0f} - {e.force_range[1]:<7.0f}' if e.is_clamp
               else f'{"":>18}')
        normal = '[' + ', '.join(f'{x:+.3f}' for x in e.normal) + ']'
        lines.append(f'  {e.index + 1:>2} {e.name:<6} {e.role:<8} {e.type.name:<10} '
                     f'{_vec(e.position, 1e3)}   {normal:<20} {force} {rng}')
    lines.append('')
    for name, t in config.element_types.items():
        lines.append(f'element type {name}: {t.material.name}, tip radius '
                     f'{t.tip_radius * 1e3:g} mm, {t.body.shape} body d = '
                     f'{t.body.diameter * 1e3:g} mm, l = {t.body.length * 1e3:g} mm')
    for kind, s in config.sensors.items():
        where = f' at [{_vec(s.position, 1e3, "{:.1f}")}] mm' if s.position is not None else ''
        lines.append(f'sensor {kind}: frame {s.frame_id!r}{where}, rpy '
                     f'[{_vec(s.rotation_rpy, 1.0, "{:g}")}] rad')
    s_matrix = config.configuration_matrix()
    sv = np.linalg.svd(s_matrix, compute_uv=False)
    rank = int(np.linalg.matrix_rank(s_matrix))
    lines += ['', f'configuration matrix [S]: 6 x {s_matrix.shape[1]}, rank {rank} '
              f'({"restrains all 6 DOF" if rank == 6 else "DOES NOT RESTRAIN"}), '
              f'singular values {sv.min():.3g} .. {sv.max():.3g}']
    return '\n'.join(lines)


def cmd_show(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    print(format_fixture(config))
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog='fixture-cell',
        description='Fixture-workpiece dynamic stability (Deng 2006) for instrumented '
                    'machining fixtures: configs, analysis, bags and the ROS 2 node suite.')
    parser.add_argument('--version', action='version', version=f'%(prog)s {__version__}')
    sub = parser.add_subparsers(dest='command', metavar='COMMAND', required=True)

    show = sub.add_parser('show', help='print a fixture configuration and its rank check',
                          description='Load and validate a fixture config (YAML) and print '
                                      'its elements, workpiece mass and the rank of [S].')
    show.add_argument('config', metavar='CONFIG', help='fixture configuration YAML file')
    show.set_defaults(func=cmd_show)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.func(args)
    except ConfigError as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1


if __name__ == '__main__':
    sys.exit(main())
