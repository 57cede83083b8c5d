"""Thesis Table 5.5 / Fig. 5.7 beside ours: the material-removal levels MRE0..MRE5 on the
Chapter 5 pocket, RMS acceleration at the accelerometer, mean |error| over x, y, z per
point. The thesis compares with measurements; we compare with a simulated truth (the
nonlinear contact model with the part's FE compliance on a finer mesh), so our MRE5 error
is a consistency check, not a validation (docs/compliance.md).

Default: the first and the last of the thesis's points (passes 1 and 241 of our pocket),
about a minute with a cold FE cache; ``--full``: all five points of Table 5.4 (passes 1,
74, 121, 182, 241; a few minutes). The FE compliance is cached (FIXTURE_CELL_CACHE or
~/.cache/fixture-cell).
Run: ``python docs/examples/thesis_chapter5.py [--full]``.
"""

import sys

import numpy as np

from fixture_nodes.analysis import compare_levels
from fixture_nodes.model import FixtureModel, load_config
from fixture_nodes.model.config import STATIC_VARIANTS
from fixture_nodes.model.machining.toolpath import pocketing
from fixture_nodes.resources import config_dir

FULL = '--full' in sys.argv
# Table 5.5 mean |Diff| [%] over a_x, a_y, a_z per point (removed 1.31 .. 42.74 %).
THESIS = {
    1.31: [9.59, 8.91, 7.67, 7.67, 6.98, 3.29],
    13.64: [17.21, 14.43, 10.86, 10.86, 10.28, 7.35],
    22.02: [26.75, 17.95, 12.84, 12.84, 12.18, 6.88],
    32.46: [35.14, 23.42, 15.27, 15.27, 14.86, 7.69],
    42.74: [45.59, 27.19, 22.42, 22.42, 18.83, 8.79],
}
POINTS = [1, 74, 121, 182, 241] if FULL else [1, 241]

config = load_config(config_dir() / 'deng2006_ch5.yaml')
op = config.operation
path = pocketing(config, np.zeros(2), np.array([0.0889, 0.1143]), 0.0635, 0.00254,
                 0.0127)
table = compare_levels(config, path, POINTS)
ours = table.mean_abs_error * 100
print('mean |error| of the RMS acceleration [%], MRE0 .. MRE5')
print(f'   {"removed":>8}  {"thesis (vs measured)":<42}  ours (vs simulated truth)')
thesis_rows = list(THESIS.items())
picked = [thesis_rows[[1, 74, 121, 182, 241].index(p)] for p in POINTS]
for (removed, thesis), frac, row in zip(picked, table.removed_fraction, ours, strict=True):
    print(f'   {removed:6.2f} % ' + ' '.join(f'{x:6.2f}' for x in thesis)
          + f'  | {frac * 100:5.1f} % ' + ' '.join(f'{x:6.2f}' for x in row))
print('   mean     ' + ' '.join(f'{x:6.2f}' for x in np.mean([t for _, t in picked], axis=0))
      + '  |         ' + ' '.join(f'{x:6.2f}' for x in ours.mean(axis=0)))
# As in the thesis: MRE5 is the best level at every point, MRE3 = MRE2 (dM/dt negligible).
assert np.all(np.argmin(ours, axis=1) == 5)
np.testing.assert_allclose(ours[:, 3], ours[:, 2], atol=0.2)
# The thesis's own table: the levels improve monotonically at every point.
assert all(np.all(np.diff(t) <= 1e-9) for t in THESIS.values())

# The static variants change only the contact stiffness (MRE4): the uncut part's modes.
print('natural frequencies of the uncut part [Hz] per static variant (900 N clamps):')
for variant in STATIC_VARIANTS:
    f = FixtureModel(config, static_variant=variant).natural_frequencies
    print(f'   {variant:<13} ' + ' '.join(f'{x:7.1f}' for x in f))
