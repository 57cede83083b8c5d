"""The fixture model commands (thesis Ch. 3): ``show`` a configuration, ``analyze`` its
static solution and the stability of an operation, the ``harmonic`` response over spindle
speeds."""

from __future__ import annotations

import argparse
import json
import math

import numpy as np

from fixture_nodes.cli import options, tables
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import UsageError
from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.system import harmonic_sweep, simulate_operation

ANALYZE_SCHEMA = 'fixture-cell/analyze/1'
HARMONIC_SCHEMA = 'fixture-cell/harmonic/1'


def add_show_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('config', metavar='CONFIG', help='fixture configuration YAML file')


def show(args: argparse.Namespace) -> int:
    print(tables.format_fixture(load_config(args.config)))
    return 0


def add_analyze_arguments(parser: argparse.ArgumentParser) -> None:
    options.add_model_options(parser)
    parser.add_argument('--revolutions', type=float, default=2.0,
                        help='tool revolutions to simulate (default 2, as thesis Fig. 3.14)')
    parser.add_argument('--static-only', action='store_true', help='skip the operation')
    start = parser.add_mutually_exclusive_group()
    start.add_argument('--from-rest', dest='steady_state', action='store_false', default=False,
                       help='maxima of the response from rest (default, as the thesis: the '
                       'start-up transient counts)')
    start.add_argument('--steady-state', dest='steady_state', action='store_true',
                       help='maxima of the periodic steady state instead (a long cut once '
                       'the transient has died out)')


def _static_json(model) -> dict:
    st = model.static
    contacts = []
    for e, p, q, d, k, fu, yu, pm in zip(model.config.elements, st.normal_force,
                                         st.tangential_force, st.contact_deformation,
                                         model.local_stiffness, st.friction_utilisation,
                                         st.yield_utilisation, model.mean_pressure_ratio,
                                         strict=True):
        contacts.append({
            'name': e.name, 'role': e.role, 'normal_force_N': float(p),
            'tangential_force_N': q.tolist(), 'deformation_m': d.tolist(),
            'stiffness_N_per_m': k.tolist(), 'friction_utilisation': float(fu),
            'yield_utilisation': float(yu), 'mean_pressure_ratio': float(pm),
            'peak_pressure_ratio': 1.5 * float(pm)})
    return {'residual_N': st.residual, 'relative_residual': st.relative_residual,
            'applied_load_N': st.applied_load, 'iterations': st.iterations,
            'complementary_energy_J': st.complementary_energy, 'contacts': contacts}


def analyze(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    model = options.model(args, config)
    condition = None if args.static_only else options.condition(args, config)
    out: dict = {'schema': ANALYZE_SCHEMA, 'config': config.name,
                 'clamp_forces_N': dict(zip([e.name for e in config.clamps],
                                            model.clamp_forces.tolist(), strict=True)),
                 'friction': model.friction, 'criterion': model.criterion,
                 'static_variant': model.static_variant,
                 'damping_ratio': model.damping_ratio, 'yield_limit': model.yield_limit,
                 'static': _static_json(model),
                 'natural_frequencies_Hz': model.natural_frequencies.tolist()}
    lines = [f'fixture: {config.name}', *tables.static_solution(model)]
    if condition is not None:
        point = options.machining_point(args, config)
        try:
            result = simulate_operation(model, condition, point, revolutions=args.revolutions,
                                        steady_state=args.steady_state)
        except np.linalg.LinAlgError:
            raise UsageError('--steady-state: a tooth-passing harmonic is on a natural '
                             'frequency of the undamped model; give --damping-ratio') from None
        m = result.margins
        values = np.concatenate((m.liftoff, m.slip))
        if not np.all(np.isfinite(values)):
            bad = [n for n, lv, sv in zip(model.names, m.liftoff, m.slip, strict=True)
                   if not (math.isfinite(lv) and math.isfinite(sv))]
            raise options.ResultError(f'the stability margins of {", ".join(bad)} are not '
                                      'finite (NaN/inf): no verdict')
        out['operation'] = {
            'spindle_speed_rad_s': condition.spindle_speed,
            'tooth_passing_frequency_Hz': condition.tooth_passing_frequency,
            'feed_per_tooth_m': condition.feed_per_tooth,
            'radial_depth_m': condition.radial_depth, 'axial_depth_m': condition.axial_depth,
            'milling_mode': condition.milling_mode,
            'feed_direction': list(map(float, condition.feed_direction)),
            'machining_point_m': list(map(float, point)),
            'coefficients': condition.coefficients.source,
            'start': 'steady-state' if args.steady_state else 'rest',
            'duration_s': float(result.time[-1]), 'samples': int(result.time.size),
            'peak_force_N': np.abs(result.force).max(axis=0).tolist()}
        out['margins'] = {'stable': m.stable, 'contacts': [
            {'name': name, 'liftoff_m': float(lv), 'slip_N': float(sv),
             'status': tables.STATUS_NAMES[int(stt)], 'liftoff_time_s': float(result.time[li]),
             'slip_time_s': float(result.time[si])}
            for name, lv, sv, stt, li, si in zip(model.names, m.liftoff, m.slip, m.status,
                                                 m.liftoff_index, m.slip_index, strict=True)]}
        lines += tables.operation_margins(model, condition, point, result, args.revolutions,
                                          args.steady_state)
        if args.plot:
            from fixture_nodes.plotting import margins_stem
            margins_stem(args.plot, model.names, m.liftoff, m.slip,
                         f'{config.name}: fixturing dynamic stability (> 0 unstable)')
            lines.append(f'wrote {args.plot}')
    if args.json:
        print(json.dumps(out, indent=2))
    else:
        print('\n'.join(lines))
    return 0


def add_harmonic_arguments(parser: argparse.ArgumentParser) -> None:
    options.add_model_options(parser)
    parser.add_argument('--rpm-range', default='500,15000,50', metavar='START,STOP,STEP',
                        help='spindle speeds [rev/min] (default 500,15000,50)')


def harmonic(args: argparse.Namespace) -> int:
    config = load_config(args.config)
    model = options.model(args, config)
    condition = options.condition(args, config)
    if condition is None:
        raise UsageError('harmonic analysis needs an operation (config operation section)')
    point = options.machining_point(args, config)
    lo, hi, step = options.floats(args.rpm_range, 3, '--rpm-range')
    if not 0 < lo < hi or step <= 0:
        raise UsageError('--rpm-range: expected 0 < start < stop and step > 0')
    rpm = np.arange(lo, hi + step / 2, step)
    amp = harmonic_sweep(model, condition, point, rpm * 2 * math.pi / 60)
    dofs = tables.DOF_NAMES
    if args.json:
        print(json.dumps({'schema': HARMONIC_SCHEMA, 'config': config.name,
                          'natural_frequencies_Hz': model.natural_frequencies.tolist(),
                          'flutes': condition.tool.flutes, 'rpm': rpm.tolist(),
                          'amplitude': {n: amp[:, j].tolist() for j, n in enumerate(dofs)},
                          'units': {'dx': 'm', 'dy': 'm', 'dz': 'm', 'rx': 'rad', 'ry': 'rad',
                                    'rz': 'rad'}}, indent=2))
    else:
        print('\n'.join(tables.harmonic_amplitudes(config, model, condition.tool.flutes, rpm,
                                                   amp)))
    if args.plot:
        from fixture_nodes.plotting import harmonic_amplitude
        harmonic_amplitude(args.plot, config.name, rpm, amp, dofs)
        if not args.json:
            print(f'wrote {args.plot}')
    return 0


COMMANDS = (
    Command('show', 'print a fixture configuration and its rank check',
            'Load and validate a fixture config (YAML) and print its elements, workpiece '
            'mass and the rank of [S].', add_show_arguments, show),
    Command('analyze', 'static solution, natural frequencies and stability of an operation',
            'Solve the static model (eq. 3.19), print contact forces, deformations, '
            'stiffnesses and natural frequencies; with an operation, simulate it from rest '
            "and print each contact's lift-off and slip values (eq. 3.1).",
            add_analyze_arguments, analyze),
    Command('harmonic', 'vibration amplitude versus spindle speed (thesis Fig. 3.10)',
            'Steady-state amplitude of each DOF for the periodic milling force, over a range '
            'of spindle speeds.', add_harmonic_arguments, harmonic),
)
