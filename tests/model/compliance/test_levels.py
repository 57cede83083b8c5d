"""FE compliance levels along a tool path (thesis Sections 5.4-5.5): k_w of the Ch. 5
pocket before and after cutting, its disk cache, and the level rows."""

import numpy as np
import pytest

from fixture_nodes.model import compliance
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry, toolpath
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

from conftest import CONFIG_DIR

# Coarser than the default mesh (12.7 instead of 9.5 mm elements, 2 instead of 1.25 mm on
# the 5 mm contact patches): 40 % of the time, and the k_w drops and frequency ratios
# asserted below move by at most 0.035 and 0.005 against the default mesh.
FE = compliance.FEOptions(mesh_size=0.0127, refine_size=0.002)


@pytest.fixture(scope='module')
def pocket(tmp_path_factory):
    """The Ch. 5 pocket: k_w of the uncut part and after the last pass."""
    cfg = load_config(CONFIG_DIR / 'deng2006_ch5.yaml')
    path = toolpath.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0635, 0.00254,
                              0.0127)
    # One cut of the path for the schedule and the solids (compliance_schedule would cut
    # it again without them; test_fe_results_are_cached_by_geometry lets it).
    schedule, final = geometry.build_schedule(cfg, path, keep_solid=True)
    cache = tmp_path_factory.mktemp('fe-cache')
    levels = compliance.compliance_schedule(
        cfg, path, schedule, [0, len(schedule) - 1], FE, cache_dir=cache,
        solids={0: geometry.initial_solid(cfg), len(schedule) - 1: final})
    return cfg, path, schedule, levels, cache


def test_fe_frequencies_below_rigid_and_more_so_after_removal(pocket):
    cfg, _, schedule, levels, _ = pocket
    ratios = []
    for row, k_w in zip(levels.rows, levels.stiffness, strict=True):
        state = MassState(schedule.mass[row], schedule.center_of_mass[row],
                          schedule.inertia[row])
        rigid = FixtureModel(cfg, mass_state=state)
        flexible = FixtureModel(cfg, mass_state=state, workpiece_stiffness=k_w)
        assert rigid.mre_level == 4 and flexible.mre_level == 5
        ratios.append(flexible.natural_frequencies / rigid.natural_frequencies)
    first, last = ratios
    assert np.all(first < 1.0) and np.all(last < 1.0)
    assert np.all(last < first)                    # thinner walls: more compliance (Table 3.3)
    # The walls that carry L6 and C2 thin from 63.5 to 19 mm: their normal k_w drops most.
    drop = levels.stiffness[-1] / levels.stiffness[0]
    assert np.all(drop < 1.0)
    names = [e.name for e in cfg.elements]
    assert drop[names.index('L6'), 2] < 0.7 and drop[names.index('L1'), 2] > 0.8


def test_fe_results_are_cached_by_geometry(pocket):
    cfg, path, schedule, levels, cache = pocket
    files = sorted(cache.glob('compliance-*.npz'))
    assert len(files) == 2
    again = compliance.compliance_schedule(cfg, path, schedule, [0, len(schedule) - 1], FE,
                                           cache_dir=cache)
    np.testing.assert_array_equal(again.stiffness, levels.stiffness)
    assert [r.key for r in again.results] == [r.key for r in levels.results]
    # Piecewise constant between levels.
    np.testing.assert_array_equal(levels.at(len(schedule) // 2), levels.stiffness[0])
    np.testing.assert_array_equal(levels.at(len(schedule) - 1), levels.stiffness[1])
    rows = compliance.level_rows(schedule, every_passes=50)
    assert rows[0] == 0 and rows[-1] == len(schedule) - 1 and len(rows) == 7
    rows = compliance.level_rows(schedule, removed_fraction_step=0.1)
    frac = schedule.removed_fraction[rows]
    assert len(rows) == 6 and np.all(np.diff(frac[:-1]) > 0.09)
