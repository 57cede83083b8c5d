"""The material-removal commands of thesis Ch. 5: the workpiece ``compliance`` at the
contacts by FE (Section 5.4, MRE5), and the ``mre`` comparison of MRE0..MRE5 against a truth
simulation or a recorded bag (Table 5.5, Fig. 5.7)."""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys

import numpy as np

from fixture_nodes.cli import options, tables
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import UsageError
from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.system import FixtureModel, MassState


def add_compliance_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('config', metavar='CONFIG')
    parser.add_argument('path', metavar='PATH', nargs='?',
                        help='tool path file (fixture-cell toolpath); omitted: the uncut part')
    parser.add_argument('--every-passes', type=int, help='a level every N passes')
    parser.add_argument('--removed-fraction-step', type=float, default=0.1,
                        help='a level every this fraction of removed volume (default 0.1)')
    options.add_fe_options(parser)
    parser.add_argument('--json', action='store_true', help='machine-readable output')


def compliance(args: argparse.Namespace) -> int:
    from fixture_nodes.model import compliance as fe
    from fixture_nodes.model.machining import geometry as geo
    from fixture_nodes.model.machining.solids import GeometryError
    config = load_config(args.config)
    fe_options = options.fe_options(args)
    try:
        if args.path:
            path = options.load_path(args.path)
            schedule, _ = geo.cached_schedule(config, path)
            rows = fe.level_rows(schedule, args.every_passes, args.removed_fraction_step)
            levels = fe.compliance_schedule(config, path, schedule, rows, fe_options)
        else:
            schedule, levels = None, fe.initial_compliance(config, fe_options)
    except (fe.ComplianceError, GeometryError) as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    names = [e.name for e in config.elements]
    out = {'schema': 'fixture-cell/compliance/1', 'config': config.name,
           'options': dataclasses.asdict(fe_options), 'levels': []}
    lines = tables.compliance_head(config, fe_options)
    for row, frac, k, res in zip(levels.rows, levels.removed_fraction, levels.stiffness,
                                 levels.results, strict=True):
        state = MassState.from_schedule(schedule, row) if schedule is not None else None
        rigid = FixtureModel(config, mass_state=state)
        flexible = FixtureModel(config, mass_state=state, workpiece_stiffness=k)
        out['levels'].append({
            'row': int(row), 'removed_fraction': float(frac), 'nodes': res.nodes,
            'elements': res.elements, 'k_w_N_per_m': dict(zip(names, k.tolist(), strict=True)),
            'natural_frequencies_rigid_Hz': rigid.natural_frequencies.tolist(),
            'natural_frequencies_fe_Hz': flexible.natural_frequencies.tolist()})
        contact = rigid.law.contact_stiffness(rigid.static.normal_force)
        lines += tables.compliance_level(row, frac, res, names, k, contact,
                                         rigid.natural_frequencies,
                                         flexible.natural_frequencies)
    print(json.dumps(out, indent=2) if args.json else '\n'.join(lines))
    return 0


def add_mre_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('config', metavar='CONFIG', nargs='?',
                        help='fixture config (with --bag: only if the bag has no sidecar)')
    parser.add_argument('path', metavar='PATH', nargs='?',
                        help='tool path file (fixture-cell toolpath)')
    parser.add_argument('--passes', help='pass numbers, e.g. 1,74,121,182,241')
    parser.add_argument('--bag', help='instead: replay this recorded bag through the nodes '
                        'at every level and compare with its measured accelerations')
    parser.add_argument('--duration', type=float, default=0.1, help='RMS window [s]')
    parser.add_argument('--damping-ratio', type=float, default=0.04,
                        help='modal damping of truth and predictor (default 0.04)')
    options.add_fe_options(parser)
    parser.add_argument('--plot', metavar='FILE.png', help='write the Fig. 5.7 plot')
    parser.add_argument('--json', action='store_true', help='machine-readable output')


def _mre_on_bag(args: argparse.Namespace) -> int:
    """Table 5.5 on recorded data: the bag replayed through the nodes at every level."""
    from fixture_nodes.cell.replay import replay
    rows = []
    for level in range(6):
        try:
            r = replay(args.bag, args.config, mre_level=level)
        except (OSError, ValueError) as exc:
            print(f'fixture-cell: error: {exc}', file=sys.stderr)
            return 1
        if r.rms_measured is None:
            print(f'fixture-cell: error: {args.bag}: no measured and predicted '
                  f'accelerometer batches to compare', file=sys.stderr)
            return 1
        rows.append(r)
    measured = rows[0].rms_measured
    predicted = np.array([r.rms_predicted for r in rows])
    err = (predicted / measured - 1.0) * 100
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/mre-bag/1', 'bag': str(args.bag),
                          'measured_rms_m_s2': measured.tolist(),
                          'predicted_rms_m_s2': predicted.tolist(),
                          'error_percent': err.tolist()}, indent=2))
        return 0
    print('\n'.join(tables.mre_bag(args.bag, measured, predicted, err)))
    return 0


def mre(args: argparse.Namespace) -> int:
    from fixture_nodes.analysis.mre_table import compare_levels
    from fixture_nodes.model import compliance as fe
    if args.bag:
        return _mre_on_bag(args)
    if not args.config or not args.path or not args.passes:
        raise UsageError('give CONFIG PATH --passes, or --bag BAG')
    config = load_config(args.config)
    if config.operation is None or 'accelerometer' not in config.sensors:
        raise UsageError('the MRE comparison needs an operation and an accelerometer in the '
                         'config')
    path = options.load_path(args.path)
    passes = [int(p) for p in options.floats(args.passes, None, '--passes')]
    fe_options = options.fe_options(args)
    try:
        table = compare_levels(config, path, passes, duration=args.duration,
                               options=fe_options, damping_ratio=args.damping_ratio)
    except (fe.ComplianceError, ValueError) as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    if args.json:
        print(json.dumps({'schema': 'fixture-cell/mre/1', 'config': config.name,
                          'passes': passes, 'rows': table.rows.tolist(),
                          'removed_fraction': table.removed_fraction.tolist(),
                          'truth_rms_m_s2': table.measured_rms.tolist(),
                          'predicted_rms_m_s2': table.predicted_rms.tolist(),
                          'mean_abs_error_percent': (table.mean_abs_error * 100).tolist()},
                         indent=2))
    else:
        print('\n'.join(tables.mre_levels(config, table)))
    if args.plot:
        from fixture_nodes.plotting import mre_errors
        mre_errors(args.plot, config.name, table)
        if not args.json:
            print(f'wrote {args.plot}')
    return 0


COMMANDS = (
    Command('compliance', 'workpiece compliance at the contacts by FE (thesis 5.4, MRE5)',
            'k_w of every contact and direction by FE unit loads (all contacts fixed but '
            'one), for the uncut part or at levels along a tool path, and the natural '
            'frequencies with and without it.', add_compliance_arguments, compliance),
    Command('mre', 'MRE0..MRE5 against a truth simulation along a tool path (Table 5.5)',
            'At the middle of each given pass, simulate the truth (nonlinear contacts, FE '
            'compliance on a finer mesh) and predict with every material-removal level; print '
            'the RMS accelerations in the form of thesis Table 5.5. With --bag: the same '
            'table on recorded data (the bag replayed through the node suite at each level).',
            add_mre_arguments, mre),
)
