"""The ``study`` command of thesis Ch. 6: every case of a parameter effect (full factorial)
or sensitivity spec, its degree of (in)stability (Tables 6.5, 6.6) and plots (Figs.
6.6-6.9), on local processes or a Dask cluster."""

from __future__ import annotations

import argparse
import json
import pathlib
import sys
import time

from fixture_nodes.cli import tables
from fixture_nodes.cli.command import Command
from fixture_nodes.cli.options import UsageError
from fixture_nodes.model.config import CRITERIA, STATIC_VARIANTS


def add_arguments(parser: argparse.ArgumentParser) -> None:
    parser.add_argument('paths', nargs='+', metavar='[CONFIG] SPEC',
                        help='base fixture config (optional when the spec names its '
                             'configs) and the study spec YAML')
    parser.add_argument('--workers', type=int, default=1,
                        help='local worker processes (default 1: serial)')
    parser.add_argument('--dask', metavar='tcp://HOST:8786',
                        help='run the cases on the Dask scheduler at this address')
    parser.add_argument('--plot-dir', metavar='DIR',
                        help='write liftoff.png, slip.png and main_effects.png or '
                             'sensitivity.png (thesis Fig. 6.6-6.9)')
    parser.add_argument('--static', choices=STATIC_VARIANTS,
                        help='static model variant of every case (a truth study: the only '
                        'variant compared); refused when the spec varies it')
    parser.add_argument('--criterion', choices=CRITERIA,
                        help='criterion form of every case (a truth study: the only form '
                        'compared)')
    parser.add_argument('--samples', type=int, metavar='N',
                        help='design random: the first N cases of the draw')
    parser.add_argument('--json', action='store_true', help='machine-readable output')
    parser.add_argument('--output', metavar='FILE.json',
                        help='also write the JSON result to this file')
    parser.add_argument('--summary', metavar='PREFIX',
                        help='a truth study: write PREFIX.json (the summary) and PREFIX.csv '
                        '(one row per case and static variant), small enough to commit')


def run(args: argparse.Namespace) -> int:
    from fixture_nodes.model import studies as study
    if len(args.paths) == 2:
        config, spec_path = args.paths
    elif len(args.paths) == 1:
        config, spec_path = None, args.paths[0]
    else:
        raise UsageError('expected [CONFIG] SPEC')
    if args.workers < 1:
        raise UsageError('--workers must be >= 1')
    if args.samples is not None and args.samples < 1:
        raise UsageError('--samples must be >= 1')
    try:
        spec = study.load_spec(spec_path, config, samples=args.samples)
        for name in ('static', 'criterion'):
            if getattr(args, name) is not None:
                spec = study.fix_factor(spec, name, getattr(args, name))
        if args.summary and spec.evaluate != 'truth':
            raise UsageError('--summary: only for a truth study (evaluate: truth)')
        if args.plot_dir and spec.evaluate == 'truth':
            raise UsageError('--plot-dir: a truth study has no plots (its summary is the '
                             'table)')
        t0 = time.perf_counter()
        result = study.run_study(spec, workers=args.workers, dask_address=args.dask)
        elapsed = time.perf_counter() - t0
    except study.StudyError as exc:
        print(f'fixture-cell: error: {exc}', file=sys.stderr)
        return 1
    plots = []
    if args.summary:
        plots += [str(p) for p in study.write_summary(result, args.summary)]
    if args.plot_dir:
        from fixture_nodes.plotting import study_plots
        plots = study_plots(result, args.plot_dir)
    if args.json or args.output:
        out = result.to_json()
        out['seconds'] = elapsed
        out['plots'] = plots
        text = json.dumps(out, indent=1)
        if args.output:
            pathlib.Path(args.output).write_text(text + '\n')
    if args.json:
        print(text)
    else:
        print('\n'.join(tables.format_truth_study(result) if spec.evaluate == 'truth'
                        else tables.format_study(result)))
        print(f'{len(result.results)} cases in {elapsed:.1f} s ({result.executor})')
        for p in plots + ([args.output] if args.output else []):
            print(f'wrote {p}')
    return 0


COMMANDS = (
    Command('study', 'parameter effect / sensitivity study over configs and levels '
                     '(thesis Ch. 6, Tables 6.5 and 6.6), or the criteria against the '
                     'nonlinear truth',
            'Run every case of a study spec (full factorial, sensitivity sweep or random '
            'draw, schema in docs/studies.md): worst lift-off and macro-slip over the '
            'operation per case, or (evaluate: truth) the criteria against the nonlinear '
            'truth model with confusion matrices, detection lags and safe margins; in '
            'parallel on local processes or a Dask cluster.', add_arguments, run),
)
