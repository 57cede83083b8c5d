"""FE workpiece compliance (thesis Section 5.4) and the MRE0..MRE5 levels (Section 5.5)."""

import dataclasses
import math
import pathlib

import numpy as np
import pytest
import trimesh

from fixture_nodes.model import compliance
from fixture_nodes.model.compliance import ComplianceError, FEOptions
from fixture_nodes.model.config import load_config, Material
from fixture_nodes.model.machining import geometry, toolpath
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

CONFIG = pathlib.Path(__file__).parents[3] / 'fixture_nodes' / 'config'
ALUMINIUM = Material('al', 70.0e9, 0.33)


def _cantilever(order: int, size: float) -> np.ndarray:
    """k_w of the free end of a 200 x 20 x 20 mm bar whose other end face is fixed."""
    length, h = 0.2, 0.02
    box = trimesh.creation.box((length, h, h))
    pos = np.array([[-length / 2, 0.0, 0.0], [length / 2, 0.0, 0.0]])
    nor = np.array([[1.0, 0.0, 0.0], [-1.0, 0.0, 0.0]])
    mesh = compliance.tetra_mesh(box.vertices, box.faces, pos, size, size, 0.0)
    # A patch radius that covers the whole end face: clamped root, uniform tip traction.
    k, residual = compliance.restrained_stiffness(mesh, ALUMINIUM, pos, nor, 0.015, order)
    assert residual < 1e-8
    return k[1]


def test_cantilever_bar_against_beam_formula():
    e, nu, length, h = 70.0e9, 0.33, 0.2, 0.02
    g = e / (2 * (1 + nu))
    # Timoshenko: tip deflection P L^3 / 3EI + P L / (kappa G A), kappa = 5/6.
    bending = 1.0 / (length ** 3 / (3 * e * h ** 4 / 12) + length / (5 / 6 * g * h * h))
    axial = e * h * h / length
    k = _cantilever(order=2, size=0.01)
    # The end-face frame of the tip contact: x, y transverse, z along the bar.
    assert k[0] == pytest.approx(bending, rel=0.03)
    assert k[1] == pytest.approx(bending, rel=0.03)
    assert k[2] == pytest.approx(axial, rel=0.01)
    # Linear tetrahedra are too stiff in bending and converge from above.
    coarse, fine = _cantilever(1, 0.005), _cantilever(1, 0.0025)
    assert coarse[0] > fine[0] > k[0]


@pytest.fixture(scope='module')
def pocket(tmp_path_factory):
    """The Ch. 5 pocket: k_w of the uncut part and after the last pass."""
    cfg = load_config(CONFIG / 'deng2006_ch5.yaml')
    path = toolpath.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0635, 0.00254,
                              0.0127)
    schedule = geometry.build_schedule(cfg, path)
    cache = tmp_path_factory.mktemp('fe-cache')
    levels = compliance.compliance_schedule(cfg, path, schedule, [0, len(schedule) - 1],
                                            cache_dir=cache)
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
    again = compliance.compliance_schedule(cfg, path, schedule, [0, len(schedule) - 1],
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


def test_fe_errors_name_the_cause():
    cfg = load_config(CONFIG / 'deng2006_ch5.yaml')
    with pytest.raises(ComplianceError, match='patch_radius'):
        FEOptions(patch_radius=-1.0)
    with pytest.raises(ComplianceError, match='order'):
        FEOptions(order=3)
    # A contact that is not on the (cut) solid: a part 10 mm smaller than the config's.
    small = geometry.initial_solid(cfg).scale([0.9, 0.9, 0.9])
    with pytest.raises(ComplianceError, match=r'L1: the contact is \d\.\d+ mm off the'):
        compliance.workpiece_compliance(cfg, small, FEOptions(mesh_size=0.03), cache_dir=False)


def test_mre_levels_add_one_effect_each():
    cfg = load_config(CONFIG / 'deng2006_ch5.yaml')
    initial = MassState.initial(cfg)
    # A cut part: 30 % lighter, C.G. lower and off-centre, rotated inertia, removing mass.
    rot = np.array([[math.cos(0.2), -math.sin(0.2), 0], [math.sin(0.2), math.cos(0.2), 0],
                    [0, 0, 1]])
    current = MassState(0.7 * initial.mass, np.array([0.004, -0.003, -0.008]),
                        0.6 * rot @ initial.inertia @ rot.T, mass_rate=-0.02,
                        inertia_rate=-1e-4 * np.eye(3))
    models = {level: FixtureModel(cfg, mass_state=current, mre_level=level,
                                  workpiece_stiffness=4e8 if level == 5 else math.inf)
              for level in range(6)}
    uncut = FixtureModel(cfg)
    np.testing.assert_allclose(models[0].natural_frequencies, uncut.natural_frequencies)
    m1, m2, m3, m4, m5 = (models[k] for k in range(1, 6))
    assert m1.mass_state.mass == pytest.approx(current.mass)
    np.testing.assert_array_equal(m1.mass_state.center_of_mass, initial.center_of_mass)
    np.testing.assert_allclose(np.linalg.eigvalsh(m1.mass_state.inertia),
                               np.linalg.eigvalsh(current.inertia))
    np.testing.assert_array_equal(m2.mass_state.center_of_mass, current.center_of_mass)
    np.testing.assert_array_equal(m2.mass_state.inertia, current.inertia)
    assert not np.any(m2.mass_rate_matrix) and np.any(m3.mass_rate_matrix)
    # Below MRE4 the contact forces are the uncut part's; MRE4 re-solves with the new weight.
    np.testing.assert_allclose(m3.static.normal_force, uncut.static.normal_force)
    assert not np.allclose(m4.static.normal_force, uncut.static.normal_force)
    assert np.all(m5.natural_frequencies < m4.natural_frequencies)
    with pytest.raises(ValueError, match='MRE5 needs'):
        FixtureModel(cfg, mass_state=current, mre_level=5)
    with pytest.raises(ValueError, match='0..5'):
        FixtureModel(cfg, mre_level=6)
    assert dataclasses.replace(current).mass == current.mass


def test_mre_levels_ordered_as_table_5_5_against_a_truth(tmp_path):
    """Thesis Table 5.5 / Fig. 5.7 trend on the Ch. 5 pocket: the more material-removal
    effects the predictor includes, the smaller its error; MRE0's error grows with the
    removed volume; MRE3 (dM/dt) adds nothing at this removal rate (thesis: 0 %)."""
    from fixture_nodes.analysis.mre_table import compare_levels
    cfg = load_config(CONFIG / 'deng2006_ch5.yaml')
    path = toolpath.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0635, 0.00254,
                              0.0127)
    # Table 5.4's first, middle and last points: levels 1, 13 and 25, first straight pass.
    # A coarser FE than the default (8 mm patches), the same for the truth, keeps the test
    # near a minute; the truth then differs from MRE5 only by its nonlinear contacts.
    fe = FEOptions(patch_radius=0.008)
    table = compare_levels(cfg, path, [1, 121, 241], duration=0.05, settle=0.03,
                               options=fe, truth_options=fe, cache_dir=tmp_path)
    assert table.removed_fraction[0] < 0.01 and table.removed_fraction[-1] > 0.4
    mean = table.mean_abs_error.mean(axis=0)           # over the points, per level
    assert np.all(np.diff(mean) <= 1e-3), mean           # non-increasing MRE0 -> MRE5
    assert mean[0] > 1.5 * mean[4] and mean[5] < 0.5 * mean[4]
    assert abs(mean[3] - mean[2]) < 1e-3
    err = table.mean_abs_error
    assert np.all(err[:, 5] == err.min(axis=1))           # MRE5 best at every point
    assert err[-1, 0] > 2 * err[0, 0]                     # MRE0 worse as material goes


def test_compliance_and_mre_cli(tmp_path, capsys, monkeypatch):
    import json

    from fixture_nodes.cli import main
    monkeypatch.setenv('FIXTURE_CELL_CACHE', str(tmp_path / 'cache'))
    ch5 = str(CONFIG / 'deng2006_ch5.yaml')
    assert main(['compliance', ch5, '--json', '--patch-radius', '0.008']) == 0
    out = json.loads(capsys.readouterr().out)
    (level,) = out['levels']
    assert level['removed_fraction'] == 0.0 and set(level['k_w_N_per_m']) >= {'L1', 'C2'}
    assert all(fe < rigid for fe, rigid in zip(level['natural_frequencies_fe_Hz'],
                                               level['natural_frequencies_rigid_Hz'],
                                               strict=True))
    path = tmp_path / 'pocket.yaml'
    assert main(['toolpath', 'pocket', '--config', ch5, '--out', str(path), '--size',
                 '0.0889,0.1143', '--depth', '0.00508', '--level-depth', '0.00254']) == 0
    capsys.readouterr()
    assert main(['mre', ch5, str(path), '--passes', '999']) == 1
    assert 'pass 999 removes no material' in capsys.readouterr().err
    assert main(['compliance', ch5, '--patch-radius', '-1']) == 2


def test_points_inside_agrees_with_the_winding_number():
    """The element-deletion inside test (ray parity on a grid) against the generalised
    winding number (solid angles) on a machined part."""
    cfg = load_config(CONFIG / 'deng2006_ch5.yaml')
    path = toolpath.pocketing(cfg, np.zeros(2), np.array([0.0889, 0.1143]), 0.0127, 0.00254,
                              0.0127)
    schedule, solid = geometry.build_schedule(cfg, path, keep_solid=True)
    mesh = solid.to_mesh64()
    v, f = np.asarray(mesh.vert_properties)[:, :3], np.asarray(mesh.tri_verts)
    rng = np.random.default_rng(1)
    pts = rng.uniform(v.min(axis=0) - 0.005, v.max(axis=0) + 0.005, size=(2000, 3))
    r = v[f][None, :, :, :] - pts[:, None, None, :]            # (P, T, 3, 3)
    length = np.linalg.norm(r, axis=3)
    num = np.einsum('ptj,ptj->pt', r[:, :, 0], np.cross(r[:, :, 1], r[:, :, 2]))
    den = (length[..., 0] * length[..., 1] * length[..., 2]
           + np.einsum('ptj,ptj->pt', r[:, :, 0], r[:, :, 1]) * length[..., 2]
           + np.einsum('ptj,ptj->pt', r[:, :, 1], r[:, :, 2]) * length[..., 0]
           + np.einsum('ptj,ptj->pt', r[:, :, 2], r[:, :, 0]) * length[..., 1])
    winding = 2 * np.arctan2(num, den).sum(axis=1) / (4 * np.pi)
    inside = compliance.points_inside(pts, v, f)
    np.testing.assert_array_equal(inside, winding > 0.5)
    assert 0.2 < inside.mean() < 0.9 and schedule.removed_fraction[-1] > 0.05
