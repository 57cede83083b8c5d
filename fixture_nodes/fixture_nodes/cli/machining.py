"""The machining commands (thesis Ch. 3, 5-7): write the ``toolpath`` of a thesis
operation or of an NC program (G-code, docs/gcode.md), and the material removal
(``geometry``) along a tool path or a program."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from fixture_nodes.cli import options, tables
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import UsageError
from fixture_nodes.model.config import load_config


def add_toolpath_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('kind', nargs='?', choices=['step', 'slot', 'pocket'],
                        help='a thesis operation (or --gcode)')
    parser.add_argument('--gcode', metavar='PROG.nc', help='the tool path of this NC program '
                        'instead (with --tools; docs/gcode.md)')
    parser.add_argument('--config', required=True, help='fixture configuration YAML')
    parser.add_argument('--out', required=True, help='output file (.yaml/.yml or .json)')
    parser.add_argument('--feed-rate', type=float, help='[m/s] (default: from the config '
                        'operation feed per tooth and spindle speed)')
    parser.add_argument('--depth', type=float, default=0.150, help='total depth [m]')
    parser.add_argument('--level-depth', type=float, default=0.005,
                        help='depth per level [m]')
    parser.add_argument('--width', type=float, default=0.254, help='step: width [m]')
    parser.add_argument('--stepover', type=float, default=0.0127,
                        help='step/pocket: distance between passes [m]')
    parser.add_argument('--direction', type=float, choices=[-1.0, 1.0], default=-1.0,
                        help='step: feed along -Y (-1, down milling) or +Y (1)')
    parser.add_argument('--x', type=float, default=0.0, help='slot: position [m]')
    parser.add_argument('--center', default='0,0', help='pocket: centre X,Y [m]')
    parser.add_argument('--size', default='0.1,0.1', help='pocket: size X,Y [m]')
    options.add_program_options(parser)


def toolpath(args: argparse.Namespace) -> int:
    from fixture_nodes.model.machining import toolpath as tp
    config = load_config(args.config)
    if (args.kind is None) == (args.gcode is None):
        raise UsageError('give a thesis operation (step, slot, pocket) or --gcode PROG.nc')
    notes: list[str] = []
    try:
        if args.gcode:
            program = options.read_program(args.gcode, args, config)
            path = program.toolpath
            notes = options.program_summary(program)
        elif args.kind == 'step':
            path = tp.step_milling(config, args.width, args.depth, args.stepover,
                                   args.level_depth, args.feed_rate, args.direction)
        elif args.kind == 'slot':
            path = tp.slot_milling(config, args.x, args.depth, args.level_depth,
                                   args.feed_rate)
        else:
            path = tp.pocketing(config, options.floats(args.center, 2, '--center'),
                                options.floats(args.size, 2, '--size'), args.depth,
                                args.level_depth, args.stepover, args.feed_rate)
    except ValueError as exc:
        raise UsageError(str(exc)) from None
    path.save(args.out)
    cut = np.linalg.norm(np.diff(path.points, axis=0), axis=1)[path.cutting[1:]].sum()
    print(f'wrote {args.out}: {path.operation_id}, {len(path.x)} waypoints, '
          f'{int(path.pass_index.max())} passes, {cut:.3f} m cutting at '
          f'{path.feed_rate * 1e3:.1f} mm/s, {path.time_from_start[-1]:.1f} s')
    for line in notes:
        print(line)
    return 0


def add_geometry_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('config', metavar='CONFIG')
    parser.add_argument('path', metavar='PATH', help='tool path file (fixture-cell toolpath), '
                        'or an NC program (.nc, .ngc, .gcode, .tap, .cnc; with --tools)')
    parser.add_argument('--increment', type=float,
                        help='longest cut removed at once [m] (default: tool diameter)')
    parser.add_argument('--every', type=int, help='print every Nth pass (default: ~30 rows)')
    parser.add_argument('--stl', metavar='FILE.stl', help='export the final part')
    parser.add_argument('--json', action='store_true', help='every pass, machine-readable')
    parser.add_argument('--no-cache', action='store_true', help='recompute, do not cache')
    parser.add_argument('--cache-dir', help='schedule cache directory (default '
                        '$FIXTURE_CELL_CACHE or ~/.cache/fixture-cell)')
    options.add_program_options(parser)


def _row_json(schedule, i: int) -> dict:
    return {'time_s': float(schedule.time[i]), 'mass_kg': float(schedule.mass[i]),
            'volume_m3': float(schedule.volume[i]),
            'removed_fraction': float(schedule.removed_fraction[i]),
            'center_of_mass_m': schedule.center_of_mass[i].tolist(),
            'inertia_kg_m2': schedule.inertia[i].ravel().tolist(),
            'principal_axes_xyzw': schedule.principal_axes[i].tolist()}


def geometry(args: argparse.Namespace) -> int:
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError, to_trimesh
    config = load_config(args.config)
    path, program = options.path_or_program(args.path, args, config)
    solid = None
    try:
        if args.stl or args.no_cache:
            schedule, solid = geo.build_schedule(config, path, args.increment, keep_solid=True)
            cached = False
        else:
            schedule, cached = geo.cached_schedule(config, path, args.increment,
                                                   cache_dir=args.cache_dir)
    except GeometryError as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    rows = schedule.pass_rows()
    passes = [p for p in sorted(rows) if p > 0]
    every = args.every or max(1, len(passes) // 30)
    shown = [p for i, p in enumerate(passes) if i % every == 0 or p == passes[-1]]
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/geometry/1', 'config': config.name,
                          'operation_id': path.operation_id, 'rows': len(schedule),
                          'passes': [{'pass_index': p, **_row_json(schedule, rows[p])}
                                     for p in passes],
                          'warnings': list(schedule.warnings)
                          + (program.warnings if program is not None else [])}, indent=2))
    else:
        lines = tables.mass_schedule(config, path, schedule, shown, cached)
        if program is not None:
            lines = options.program_summary(program) + lines
        print('\n'.join(lines))
    if args.stl:
        to_trimesh(solid).export(args.stl)
        if not args.json:
            print(f'wrote {args.stl}')
    return 0


COMMANDS = (
    Command('toolpath', 'write the tool path of a thesis operation (YAML or JSON)',
            'Generate step milling (Ch. 3, 7), slot milling (Ch. 6) or pocketing (Ch. 5) on '
            "the config's box workpiece with its operation tool, or read an NC program "
            '(--gcode, docs/gcode.md). Lengths in m.',
            add_toolpath_arguments, toolpath),
    Command('geometry', 'material removal along a tool path: mass properties per pass',
            'Cut the tool path out of the workpiece (manifold3d) and print mass, removed '
            'fraction, CG and inertia per pass; cached by path and config.',
            add_geometry_arguments, geometry),
)
