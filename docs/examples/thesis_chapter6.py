"""Thesis Chapter 6 beside our model: Table 6.5 (16 cases) and Table 6.6 (mu_s +-10 %)
under each static variant (eq. 3.19), and which variant the thesis's numbers support.

1. Lift-off at rest. The thesis's lift-off values hardly depend on the spindle speed
   (-19.87 um at 12,000 and at 15,000 rpm), so they are the static term: from rest
   Delta_z(0) = -delta_z, and max_t Delta_z >= -min_i delta_z. A model whose smallest
   static approach is below the thesis's |lift-off| cannot have produced the table.
2. The study itself (thesis criterion, from rest): the degree of (in)stability per case,
   the stable/unstable marks against the thesis's (cases 1, 5, 9, 13 unstable) and the
   trend "every case unstable at 3,000 N is stable at 5,000 N", undamped (as the thesis)
   and with 5 % modal damping (measured 3-9 % in Ch. 4-5).

Default: every 8th pass of the slot (1, 9, ..., 113, 120), about a minute on one core.
``--full``: all 120 passes (several minutes; the numbers of docs/thesis.md).
Run: ``python docs/examples/thesis_chapter6.py [--full]``.
"""

import sys

import numpy as np
from scipy.optimize import brentq
import yaml

from fixture_nodes.model import load_config
from fixture_nodes.model import studies as study
from fixture_nodes.model.config import STATIC_VARIANTS
from fixture_nodes.model.mechanics import ContactLaw, solve_static
from fixture_nodes.resources import config_dir

FULL = '--full' in sys.argv
STUDIES = config_dir() / 'studies'
# Thesis Table 6.5: (lift-off [um], macro-slip [N]) of cases 1..16; unstable: 1, 5, 9, 13.
TABLE_6_5 = [(-19.87, 90.83), (-21.02, -188.78), (-28.92, -298.67), (-31.13, -723.65),
             (-19.35, 164.30), (-20.38, -199.88), (-28.45, -250.06), (-30.01, -775.70),
             (-19.87, 91.22), (-21.02, -190.68), (-28.91, -298.78), (-31.12, -723.41),
             (-19.35, 167.32), (-20.39, -194.20), (-28.45, -250.87), (-30.00, -776.27)]
# Thesis Table 6.6 (case 14 with mu_s 0.315 .. 0.385): lift-off [um], slip [N].
TABLE_6_6 = [(0.315, -20.60, -2.81), (0.3325, -20.54, -166.33), (0.35, -20.39, -194.15),
             (0.3675, -20.34, -70.42), (0.385, -20.04, 58.36)]


def smallest_approach(layout: int, clamp: float, mu: float) -> dict:
    """min_i delta_z [um] of the uncut part per static variant, and the fraction s of the
    way from the frictionless to the optimum forces at which it equals the thesis's."""
    config = load_config(config_dir() / f'deng2006_ch6_layout{layout}.yaml')
    law = ContactLaw.from_config(config)
    s_matrix = config.configuration_matrix()
    mask = np.array([e.is_clamp for e in config.elements])
    weight = config.workpiece.mass * config.gravity
    sols = {v: solve_static(s_matrix, law, mask, np.full(mask.sum(), clamp), weight, mu,
                            yield_limit=False, variant=v) for v in STATIC_VARIANTS}
    return {v: float(law.normal_deformation(s.normal_force).min()) * 1e6
            for v, s in sols.items()}, sols, law


print('1. Smallest static approach min delta_z [um] (uncut part) against the thesis '
      '|lift-off|; a value below it contradicts the table')
print(f'   {"layout":>6} {"Fc":>5} {"mu_s":>6} {"thesis":>7} '
      + ' '.join(f'{v:>12}' for v in STATIC_VARIANTS) + '   s (frictionless -> optimum)')
rest = []
static_cases = [(1, 3000, 0.25, 0), (1, 3000, 0.35, 1), (1, 5000, 0.25, 2),
                (1, 5000, 0.35, 3), (2, 3000, 0.25, 4), (2, 3000, 0.35, 5),
                (2, 5000, 0.25, 6), (2, 5000, 0.35, 7)]
static_cases += [(2, 3000, mu, None, lift) for mu, lift, _ in TABLE_6_6 if mu != 0.35]
for row in static_cases:
    layout, clamp, mu, index = row[:4]
    thesis = -(TABLE_6_5[index][0] if index is not None else row[4])
    approach, sols, law = smallest_approach(layout, clamp, mu)

    def gap(s, sols=sols, law=law, thesis=thesis):
        p = (1 - s) * sols['frictionless'].normal_force + s * sols['optimum'].normal_force
        return float(law.normal_deformation(p).min()) * 1e6 - thesis
    s_match = brentq(gap, 0.0, 1.0)
    rest.append((layout, clamp, mu, thesis, approach, s_match))
    print(f'   {layout:>6} {clamp:5.0f} {mu:6.4g} {thesis:7.2f} '
          + ' '.join(f'{approach[v]:12.2f}' for v in STATIC_VARIANTS) + f'   {s_match:.2f}')
opt_bad = sum(r[4]['optimum'] < r[3] for r in rest)
cl_bad = sum(r[4]['clamp-loads'] < r[3] - 0.05 for r in rest)
print(f'   the exact optimum contradicts {opt_bad} of {len(rest)} thesis values; clamp-loads '
      f'{cl_bad} (it matches the mu 0.25, 3,000 N cases within '
      f'{max(abs(r[4]["clamp-loads"] - r[3]) for r in rest[:5:4]):.2f} um); frictionless '
      f'none, but it does not depend on mu_s and the thesis does; the thesis values lie '
      f'{min(r[5] for r in rest):.2f}-{max(r[5] for r in rest):.2f} of the way from the '
      'frictionless to the optimum forces')
assert opt_bad == len(rest)
assert abs(rest[0][4]['clamp-loads'] - rest[0][3]) < 0.1          # case 1: 19.89 vs 19.87
assert all(r[4]['frictionless'] >= r[3] for r in rest)
spread = [r[5] for r in rest]
assert 0.3 < min(spread) and max(spread) < 0.6


def load(path, **operation):
    data = yaml.safe_load(path.read_text())
    if not FULL:
        data['operation'].update({'passes': {'every': 8}})
    data['operation'].update(operation)
    return study.parse_spec(data, path)


print(f'\n2. Table 6.5 (thesis criterion, from rest; {"all" if FULL else "every 8th"} pass): '
      'worst lift-off [um] / slip [N] per case, * unstable')
factorial = load(STUDIES / 'deng2006_ch6_factorial.yaml')
thesis_marks = [s > 0 or lf > 0 for lf, s in TABLE_6_5]
print('   case   thesis          ' + ''.join(f'{f"{v} z={z:g}":>24}' for v in STATIC_VARIANTS
                                            for z in (0.0, 0.05)))
columns = {}
for variant in STATIC_VARIANTS:
    for zeta in (0.0, 0.05):
        spec = study.fix_factor(study.fix_factor(factorial, 'static', variant),
                                'damping_ratio', zeta)
        columns[variant, zeta] = study.run_study(spec).results
for i, (lift, slip) in enumerate(TABLE_6_5):
    cells = []
    for key in columns:
        r = columns[key][i]
        mark = ' ' if r.stable else '*'
        cells.append(f'{r.worst_liftoff * 1e6:8.2f} / {r.worst_slip:7.1f}{mark}')
    print(f'   {i + 1:>4} {lift:7.2f} / {slip:7.2f}{"*" if thesis_marks[i] else " "}'
          + ''.join(f'{c:>24}' for c in cells))
trend = {}
for key, results in columns.items():
    marks = [not r.stable for r in results]
    agree = sum(a == b for a, b in zip(marks, thesis_marks, strict=True))
    pairs = [(results[i], results[i + 2]) for i in range(16) if i % 4 in (0, 1)]
    unstable = [(lo, hi) for lo, hi in pairs if not lo.stable]
    trend[key] = bool(unstable) and all(hi.stable for _, hi in unstable)
    print(f'   {key[0]:>12} zeta {key[1]:<4g}: {agree:2d} of 16 marks as the thesis; '
          f'{sum(marks):2d} unstable; trend (3,000 N unstable -> 5,000 N stable): '
          f'{"holds" if trend[key] else "no"}')
assert trend['clamp-loads', 0.05] and trend['frictionless', 0.0]
assert not trend['optimum', 0.0] and not trend['optimum', 0.05]

print(f'\n3. Table 6.6 (case 14, mu_s -10 .. +10 %; thesis criterion, zeta 5 %, '
      f'{"all" if FULL else "every 8th"} pass)')
sensitivity = load(STUDIES / 'deng2006_ch6_sensitivity.yaml')
print('   mu_s    thesis            ' + ''.join(f'{v:>22}' for v in STATIC_VARIANTS))
sens = {v: study.run_study(study.fix_factor(study.fix_factor(sensitivity, 'static', v),
                                            'damping_ratio', 0.05)).results
        for v in STATIC_VARIANTS}
for i, (mu, lift, slip) in enumerate(TABLE_6_6):
    print(f'   {mu:6.4g} {lift:7.2f} / {slip:7.2f}  '
          + ''.join(f'{sens[v][i].worst_liftoff * 1e6:10.2f} / {sens[v][i].worst_slip:7.1f}'
                    f'{"*" if not sens[v][i].stable else " "}' for v in STATIC_VARIANTS))
# As in the thesis, lift-off hardly depends on mu_s under the exact optimum; slip does.
for v in ('optimum', 'clamp-loads'):
    lifts = [r.worst_liftoff for r in sens[v]]
    assert np.ptp(lifts) < 0.3 * abs(np.mean(lifts)), (v, lifts)
