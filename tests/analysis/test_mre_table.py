"""Thesis Table 5.5 on the Ch. 5 pocket: the MRE levels against a truth simulation."""

import numpy as np

from fixture_nodes.model.compliance import FEOptions
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import toolpath

from conftest import CONFIG_DIR


def test_mre_levels_ordered_as_table_5_5_against_a_truth():
    """Thesis Table 5.5 / Fig. 5.7 trend on the Ch. 5 pocket: the more material-removal
    effects the predictor includes, the smaller its error; MRE0's error grows with the
    removed volume; MRE3 (dM/dt) adds nothing at this removal rate (thesis: 0 %)."""
    from fixture_nodes.analysis.mre_table import compare_levels
    cfg = load_config(CONFIG_DIR / 'deng2006_ch5.yaml')
    path = toolpath.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0635, 0.00254,
                              0.0127)
    # Table 5.4's first, middle and last points: levels 1, 13 and 25, first straight pass.
    # A coarse FE (8 mm patches, 4 mm elements on them, 20 mm inside), the same for the
    # truth: the truth then differs from MRE5 only by its nonlinear contacts, and the mean
    # errors per level are within 4 % of those with the default element sizes (a quarter of
    # the time). Its compliances come from the suite's disk cache (tests/data/cache, seeded
    # in conftest): the FE solver is tested in tests/model/compliance, this is the levels.
    fe = FEOptions(patch_radius=0.008, mesh_size=0.02, refine_size=0.004)
    table = compare_levels(cfg, path, [1, 121, 241], duration=0.05, settle=0.03,
                           options=fe, truth_options=fe)
    assert table.removed_fraction[0] < 0.01 and table.removed_fraction[-1] > 0.4
    mean = table.mean_abs_error.mean(axis=0)           # over the points, per level
    assert np.all(np.diff(mean) <= 1e-3), mean           # non-increasing MRE0 -> MRE5
    assert mean[0] > 1.5 * mean[4] and mean[5] < 0.5 * mean[4]
    assert abs(mean[3] - mean[2]) < 1e-3
    err = table.mean_abs_error
    assert np.all(err[:, 5] == err.min(axis=1))           # MRE5 best at every point
    assert err[-1, 0] > 2 * err[0, 0]                     # MRE0 worse as material goes
