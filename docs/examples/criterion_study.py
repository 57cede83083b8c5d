"""How good is the criterion? The criteria (eq. 3.1) against the nonlinear truth model.

1. The committed 300-case study (``docs/data/criterion-vs-truth.csv``, made by
   ``fixture-cell study fixture_nodes/config/studies/criterion_vs_truth.yaml --workers 2
   --summary docs/data/criterion-vs-truth``, about 3 minutes on two free cores): its
   summary recomputed from the CSV and printed as the tables of docs/studies.md
   (confusion matrix per static variant and criterion form, detection lags, the margins
   that miss no truth instability).
2. The small spec (the first 16 cases of the same draw) run here, from scratch: the same
   cases give the same numbers as the committed CSV.

Run: ``python docs/examples/criterion_study.py`` (about 10 s).
"""

import math
import pathlib

import numpy as np

from fixture_nodes.model import studies as study
from fixture_nodes.resources import config_dir

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT / 'docs' / 'data' / 'criterion-vs-truth.csv'

committed = study.read_summary_csv(DATA)
print(f'1. {DATA.name}: {len(committed)} cases')
print('| static | criterion | cases | lift-off TP / FN / FP / TN | slip TP / FN / FP / TN | '
      'either TP / FN / FP / TN | lag lift-off p10 / p50 / p90 [ms] | lag slip [ms] | '
      'margin lift-off [µm] / slip [N] | false alarms at margin | verdict margin '
      '[µm] / [N]: false alarms |')
print('|---|---|---|---|---|---|---|---|---|---|---|')


def lag(v, kind):
    q = v.lag[kind]
    return '/'.join(f'{q[p] * 1e3:.1f}' for p in ('10', '50', '90')) if q else '-'


summary = study.summarize(committed)
for v in summary:
    cells = [' / '.join(str(getattr(v.confusion[k], a)) for a in ('tp', 'fn', 'fp', 'tn'))
             for k in study.KINDS]
    fa, vm = v.false_alarms_at_margin, v.verdict_margin
    print(f'| {v.static} | {v.criterion} | {v.cases} | ' + ' | '.join(cells)
          + f' | {lag(v, "liftoff")} | {lag(v, "slip")} | {v.margin["liftoff"] * 1e6:.2f} / '
          f'{v.margin["slip"]:.1f} | {fa["any"]} of {fa["stable_cases"]} | '
          f'{vm["liftoff"] * 1e6:.2f} / {vm["slip"]:.1f}: {vm["false_alarms"]} |')
print('\nper layout, thesis criterion: margin lift-off [µm] / slip [N] (cases)')
layouts = ['ch3', 'ch6-1', 'ch6-2', 'ch7']
print('| static | ' + ' | '.join(layouts) + ' |')
print('|---|' + '---|' * len(layouts))
for static in ('optimum', 'clamp-loads', 'frictionless'):
    row = []
    for layout in layouts:
        (v,) = [v for v in study.summarize(committed, [layout])
                if (v.static, v.criterion) == (static, 'thesis')] or [None]
        row.append('-' if v is None else
                   f'{v.margin["liftoff"] * 1e6:.2f} / {v.margin["slip"]:.1f} ({v.cases})')
    print(f'| {static} | ' + ' | '.join(row) + ' |')

# Every lift-off the thesis criterion misses (optimum variant) came after a predicted slip:
# the verdict "unstable" was given, only the kind differs.
late = []
for r in committed:
    ch = r.checks['optimum']
    p = ch.predictions['thesis']
    if ch.truth('liftoff') and p.liftoff < 0:
        late.append(ch.truth_liftoff_time - p.slip_time)
print(f'\nthesis criterion, optimum: {len(late)} truth lift-offs with a negative predicted '
      f'lift-off value; each was preceded by a predicted slip, '
      f'{min(late) * 1e3:.1f} to {max(late) * 1e3:.1f} ms before the truth lifted off')
assert late and min(late) > 0

default = next(v for v in summary if (v.static, v.criterion) == ('optimum', 'thesis'))
assert default.confusion['any'].fn <= 1 and default.margin['liftoff'] < 6e-6
assert default.margin['slip'] < 12.0

print('\n2. the small spec from scratch')
small = study.run_study(study.load_spec(config_dir() / 'studies' /
                                        'criterion_vs_truth_small.yaml'))
for i, (fresh, stored) in enumerate(zip(small.results, committed, strict=False)):
    for static, check in fresh.checks.items():
        old = stored.checks[static]
        for kind in ('liftoff', 'slip'):
            a, b = check.truth_time(kind), old.truth_time(kind)
            # One truth sample (10 us) of slack: the committed study's statics were solved by
            # SLSQP, today's by the conic solver (1e-6 apart), which can move an event that
            # starts at once (a contact unloaded at rest) by a sample.
            assert (math.isnan(a) and math.isnan(b)) or abs(a - b) < 1e-5 + 1e-9, \
                (i, static, kind, a, b)
        # The two static solvers agree to 1e-4 of the applied load (tests/model/mechanics/
        # test_statics.py), i.e. 10 nm of lift-off and 1 N of slip here.
        for form, p in check.predictions.items():
            q = old.predictions[form]
            np.testing.assert_allclose(p.liftoff, q.liftoff, rtol=1e-4, atol=1e-8)
            np.testing.assert_allclose(p.slip, q.slip, rtol=1e-4, atol=1.0)
for v in study.summarize(small.results):
    c = v.confusion['any']
    print(f'   {v.static:<13} {v.criterion:<7} either: TP {c.tp:2d} FN {c.fn:2d} FP {c.fp:2d} '
          f'TN {c.tn:2d}; margins {v.margin["liftoff"] * 1e6:.2f} um / {v.margin["slip"]:.1f} N')
print(f'   {len(small.results)} cases agree with the committed study')
