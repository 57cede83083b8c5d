"""The clamp planning command of thesis Ch. 7: minimum clamp forces per pass (eq. 7.1) by
the ray search or PSO, on the force model or on a recorded wrench, along the thesis step
path or the passes of an NC program (``--gcode``)."""

from __future__ import annotations

import argparse
import json
import time

import numpy as np

from fixture_nodes.cli import options, tables
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import UsageError
from fixture_nodes.model.clamping import SAFEGUARD_POINTS
from fixture_nodes.model.config import load_config


def add_arguments(parser: argparse.ArgumentParser) -> None:
    options.add_model_options(parser)
    parser.add_argument('--passes', default='first,last', help='first, last or numbers')
    parser.add_argument('--method', choices=['ray', 'pso', 'both'], default='both')
    parser.add_argument('--seed', type=int, default=0, help='PSO seed')
    parser.add_argument('--safeguard-points', type=int, default=SAFEGUARD_POINTS,
                        action=options.NonNegative,
                        help="level-0 grid points of the ray method's global safeguard "
                        f'(default {SAFEGUARD_POINTS}; 0: the boundary search alone, local; '
                        'docs/clamping.md)')
    parser.add_argument('--lower', metavar='F1,F2,..', help='[N] (default: force_range)')
    parser.add_argument('--upper', metavar='F1,F2,..', help='[N] (default: rated force)')
    parser.add_argument('--liftoff-margin', type=float, default=0.0,
                        action=options.NonNegative, help='[m] safety margin')
    parser.add_argument('--slip-margin', type=float, default=0.0, action=options.NonNegative,
                        help='[N] safety margin')
    parser.add_argument('--mu-factor', type=float, default=1.0, action=options.Positive,
                        help='friction coefficient factor (e.g. 0.9: mu - 10 %%)')
    parser.add_argument('--step-width', type=float, default=0.254,
                        help='step of the operation for the later passes [m]')
    parser.add_argument('--step-depth', type=float, default=0.150, help='[m]')
    parser.add_argument('--recorded-bag', metavar='BAG',
                        help='plan --recorded-pass on the wrench recorded in this bag (e.g. '
                             'the same pass of a part cut before) instead of the force model')
    parser.add_argument('--recorded-pass', default='first',
                        help='the pass (as in --passes) that --recorded-bag recorded')
    parser.add_argument('--gcode', metavar='PROG.nc',
                        help="plan the passes of this NC program (its tool, each pass's S, F "
                             'and feed direction) instead of the step path (docs/gcode.md)')
    options.add_program_options(parser)


def _pass_loads(args, config, condition):
    """PassLoad of each requested pass: 'first' is the uncut part at the config's
    machining point; 'last' (or a number) comes from the step path's geometry schedule."""
    from fixture_nodes.model.clamping import pass_load
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError
    from fixture_nodes.model.machining.toolpath import step_milling
    wanted = [p.strip() for p in args.passes.split(',') if p.strip()]
    loads, schedule = [], None
    record = None
    if args.recorded_bag:
        from fixture_nodes.bag.io import read_recorded_force
        try:
            record = read_recorded_force(args.recorded_bag, config)
        except (OSError, ValueError) as exc:
            raise UsageError(f'--recorded-bag: {exc}') from None
        if args.recorded_pass not in wanted:
            raise UsageError(f'--recorded-pass {args.recorded_pass} is not in --passes '
                             f'{args.passes}')
    if args.gcode:
        loads, args.header_condition = _program_loads(args, config, condition, wanted, record)
        return loads
    for name in wanted:
        rec = record if name == args.recorded_pass else None
        info = f'recorded forces of {args.recorded_bag}' if rec is not None else ''
        if name in ('first', '1'):
            try:
                load = pass_load(config, condition, 1,
                                 machining_point=options.machining_point(args, config),
                                 record=rec)
            except ValueError as exc:
                raise UsageError(f'--passes {name}: {exc}') from None
            loads.append(('first', load, info))
            continue
        if schedule is None:
            t0 = time.perf_counter()
            try:
                path = step_milling(config, args.step_width, args.step_depth,
                                    condition.radial_depth, condition.axial_depth)
            except ValueError as exc:
                raise UsageError(f'step path for --passes {name}: {exc}') from None
            try:
                schedule = geo.build_schedule(config, path, increment=1.0)
            except GeometryError as exc:
                raise UsageError(f'step path for --passes {name}: {exc}') from None
            built = time.perf_counter() - t0
        last = int(schedule.pass_index.max())
        try:
            index = last if name == 'last' else int(name)
            load = pass_load(config, condition, index, schedule, record=rec)
        except ValueError as exc:
            raise UsageError(f'--passes {name}: {exc}') from None
        start = max(int(np.flatnonzero(schedule.pass_index == index)[0]) - 1, 0)
        loads.append((f'pass {index}', load,
                      (f'{info}; ' if info else '') + f'part {schedule.mass[start]:.2f} kg, '
                      f'{schedule.removed_fraction[start] * 100:.1f} % removed (step '
                      f'{args.step_width * 1e3:g} x {args.step_depth * 1e3:g} mm, geometry '
                      f'{built:.1f} s)'))
    return loads


def _program_loads(args, config, condition, wanted, record):
    """PassLoad of each requested pass of the NC program ``args.gcode``: the part of its
    geometry schedule at the start of the pass, the force of the config's engagement with
    the program's tool and the pass's spindle speed, feed and direction."""
    from fixture_nodes.model.clamping import pass_load
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError
    program = options.read_program(args.gcode, args, config)
    t0 = time.perf_counter()
    try:
        schedule = geo.build_schedule(config, program.toolpath, increment=1.0)
    except GeometryError as exc:
        raise UsageError(f'{args.gcode}: {exc}') from None
    built = time.perf_counter() - t0
    last = program.passes
    loads, first = [], None
    for name in wanted:
        rec = record if name == args.recorded_pass else None
        try:
            index = 1 if name == 'first' else last if name == 'last' else int(name)
            cond = program.condition(condition, index)
            load = pass_load(config, cond, index, schedule, record=rec)
        except ValueError as exc:
            raise UsageError(f'--passes {name}: {exc}') from None
        first = first or cond
        cut = program.pass_cut(index)
        start = max(int(np.flatnonzero(schedule.pass_index == index)[0]) - 1, 0)
        info = f'recorded forces of {args.recorded_bag}; ' if rec is not None else ''
        loads.append((f'pass {index}', load,
                      f'{info}{program.source} line {program.line[cut.move]}: '
                      f'{cond.spindle_speed * 30 / np.pi:.0f} rpm, '
                      f'{cut.feed_rate * 6e4:.0f} mm/min, feed direction '
                      f'{np.round(cut.direction, 3).tolist()}; part {schedule.mass[start]:.2f} '
                      f'kg, {schedule.removed_fraction[start] * 100:.1f} % removed (geometry '
                      f'{built:.1f} s)'))
    return loads, first


def run(args: argparse.Namespace) -> int:
    from fixture_nodes.model.clamping import ClampProblem, optimize_clamps
    config = load_config(args.config)
    condition = options.condition(args, config)
    if condition is None:
        raise UsageError('clamp planning needs an operation (config operation section)')
    n = len(config.clamps)
    lower = (options.floats(args.lower, n, '--lower') if args.lower
             else np.array([e.force_range[0] for e in config.clamps]))
    upper = (options.floats(args.upper, n, '--upper') if args.upper
             else np.array([e.force_range[1] for e in config.clamps]))
    methods = ['ray', 'pso'] if args.method == 'both' else [args.method]
    out, histories = [], []
    names = [e.name for e in config.clamps]
    for label, load, info in _pass_loads(args, config, condition):
        for method in methods:
            try:
                problem = ClampProblem(config, load, lower, upper, args.liftoff_margin,
                                       args.slip_margin, args.mu_factor,
                                       criterion=args.criterion,
                                       damping_ratio=args.damping_ratio)
            except ValueError as exc:
                raise UsageError(str(exc)) from None
            t0 = time.perf_counter()
            plan = optimize_clamps(problem, method, seed=args.seed,
                                   safeguard_points=args.safeguard_points)
            elapsed = time.perf_counter() - t0
            e = plan.evaluation
            out.append({'pass': label, 'pass_index': load.pass_index, 'method': plan.method,
                        'forces_N': dict(zip(names, plan.forces.tolist(), strict=True)),
                        'objective_N': plan.objective, 'feasible': plan.feasible,
                        'liftoff_m': e.liftoff, 'slip_N': e.slip, 'limiting': e.limiting,
                        'limiting_kind': e.kind, 'lowest_frequency_Hz': e.lowest_frequency,
                        'evaluations': plan.evaluations, 'seconds': elapsed,
                        'note': plan.note, 'part': info})
            histories.append((f'{label}, {plan.method}', plan.history))
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/clamps/1', 'config': config.name,
                          'plans': out}, indent=2))
    else:
        # With a program: the tool, speed and feed of its first planned pass.
        head = getattr(args, 'header_condition', None) or condition
        print('\n'.join(tables.clamp_plans(config, head, lower, upper,
                                           args.liftoff_margin, args.slip_margin,
                                           args.mu_factor, args.passes, out)))
    if args.plot:
        from fixture_nodes.plotting import clamp_search
        clamp_search(args.plot, config.name, histories)
        if not args.json:
            print(f'wrote {args.plot}')
    return 0


COMMANDS = (
    Command('clamps', 'minimum clamp forces per pass (thesis Ch. 7), PSO or ray search',
            'Smallest clamp forces (2-norm) that keep every contact from lifting off and '
            'slipping over a pass (eq. 7.1).', add_arguments, run),
)
