"""Parameter studies (thesis Ch. 6): spec checking, the case function, the slot schedule,
local and Dask execution, and the Table 6.5 trends."""

import json
import math

import numpy as np
import pytest

from fixture_nodes.cli import main
from fixture_nodes.model import studies as study
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.toolpath import slot_milling

from conftest import CONFIG_DIR

STUDIES = CONFIG_DIR / 'studies'
FACTORIAL = STUDIES / 'deng2006_ch6_factorial.yaml'
SENSITIVITY = STUDIES / 'deng2006_ch6_sensitivity.yaml'


def reduced(path=FACTORIAL, **operation):
    """The committed spec with a cheaper operation evaluation (every 8th pass)."""
    import yaml
    data = yaml.safe_load(path.read_text())
    data['operation'].update({'passes': {'every': 8}, **operation})
    return study.parse_spec(data, path)


@pytest.fixture(scope='module')
def factorial():
    return study.run_study(reduced(), workers=1)


def by_levels(result):
    return {tuple(sorted(r.case.items())): r for r in result.results}


def test_factorial_cases_are_table_6_5():
    spec = study.load_spec(FACTORIAL)
    assert len(spec.cases) == 16
    assert spec.factors == ('spindle_speed_rpm', 'friction', 'layout', 'clamp_force')
    # Table 6.5 numbering: case 1 = all variation-1 levels, 2 = mu 0.35, 3 = 5000 N,
    # 5 = layout 2, 9 = 15000 rpm, 14 = 15000 rpm, mu 0.35, layout 2, 3000 N.
    assert spec.cases[0] == {'spindle_speed_rpm': 12000.0, 'friction': 0.25, 'layout': 1,
                             'clamp_force': 3000.0}
    assert spec.cases[1]['friction'] == 0.35
    assert spec.cases[2]['clamp_force'] == 5000.0
    assert spec.cases[4]['layout'] == 2
    assert spec.cases[8]['spindle_speed_rpm'] == 15000.0
    assert spec.cases[13] == {'spindle_speed_rpm': 15000.0, 'friction': 0.35, 'layout': 2,
                              'clamp_force': 3000.0}


def test_sensitivity_cases_are_table_6_6():
    spec = study.load_spec(SENSITIVITY)
    assert [c['friction'] for c in spec.cases] == pytest.approx(
        [0.315, 0.3325, 0.35, 0.3675, 0.385])
    assert all(c['layout'] == 2 and c['clamp_force'] == 3000.0 for c in spec.cases)
    assert [d.get('friction', 0.0) for d in spec.deviations()] == pytest.approx(
        [-0.1, -0.05, 0.0, 0.05, 0.1])


def test_case_config_applies_every_factor():
    spec = study.load_spec(FACTORIAL)
    config, options = study.case_config(
        {'layout': 2, 'spindle_speed_rpm': 15000, 'friction': 0.3, 'clamp_force': 4000,
         'feed_per_tooth': 1e-4, 'config:elements.L6.position': [0.0, 0.15, -0.03],
         'damping_ratio': 0.05}, spec.settings())
    assert config.name == 'deng2006-ch6-layout2'
    assert config.operation.spindle_speed == pytest.approx(15000 * math.pi / 30)
    assert config.friction_static == 0.3
    assert [e.force for e in config.clamps] == [4000.0] * 4
    assert config.operation.feed_per_tooth == 1e-4
    assert config.elements[5].position[2] == pytest.approx(-0.03)
    assert options == {'damping_ratio': 0.05}


def test_slot_removes_the_thesis_volume_in_levels_and_passes():
    """Section 6.3.1: the slot is 26.58 % of the part; passes from the +X wall along -X,
    the first of a level full immersion, then the radial depth, the last at the wall."""
    spec = study.load_spec(FACTORIAL)
    config, _ = study.case_config(spec.cases[0], spec.settings())
    loads = study.pass_loadings(config, spec.operation)
    assert len(loads) == 120 and [p.pass_index for p in loads] == list(range(1, 121))
    radial = [p.condition.radial_depth for p in loads[:15]]
    assert radial[0] == pytest.approx(0.0254)
    assert radial[1:14] == pytest.approx([0.0127] * 13)
    assert radial[14] == pytest.approx(0.19935 - 0.0254 - 13 * 0.0127)
    # Mass falls pass by pass, ending near 26.58 % removed (before the last pass's chip).
    mass = np.array([p.mass_state.mass for p in loads])
    assert np.all(np.diff(mass) < 0)
    full = config.workpiece.mass
    last_chip = 0.3 * 0.005 * radial[14] * 2700.0
    assert 1 - (mass[-1] - last_chip) / full == pytest.approx(0.2658, abs=2e-4)
    # Machining points lie in the material the pass removes: inside the slot, at mid level.
    p = loads[1]
    assert np.all(np.abs(p.machining_points[:, 0]) < 0.19935 / 2)
    assert np.allclose(p.machining_points[:, 2], 0.04 - 0.005 / 2)
    assert p.machining_points[0, 1] * p.condition.feed_direction[1] < 0   # entry end


def test_slot_without_width_is_unchanged():
    config = load_config(CONFIG_DIR / 'deng2006_ch6_layout1.yaml')
    path = slot_milling(config, 0.0, 0.01, 0.005)
    assert int(path.pass_index.max()) == 2
    assert np.all(path.x == 0.0)


def test_clamp_force_raises_the_lift_off_margin(factorial):
    """Table 6.5: 5,000 N always lifts less than 3,000 N, all else equal (in the thesis by
    7-11 um, here by 1-9 um; the clamp preload presses every contact harder)."""
    cases = by_levels(factorial)
    pairs = 0
    for key, low in cases.items():
        if dict(key)['clamp_force'] != 3000.0:
            continue
        high = cases[tuple(sorted({**dict(key), 'clamp_force': 5000.0}.items()))]
        assert high.worst_liftoff < low.worst_liftoff - 0.5e-6, dict(key)
        pairs += 1
    assert pairs == 8


@pytest.mark.xfail(strict=True, reason=(
    'thesis Table 6.5 trend not reproduced with the undamped model (zeta = 0, as the '
    'thesis): the natural frequencies (858-1302 Hz) lie near the tooth-passing harmonics '
    '(600/1200 Hz at 12,000 rpm, 750/1500 Hz at 15,000 rpm) and the response from rest '
    'never decays, so dynamic slip of hundreds of N swamps the clamp force effect; the '
    'quasi-static response is stable in every case. See docs/studies.md.'))
def test_unstable_at_3000_N_is_stable_at_5000_N(factorial):
    """Thesis Table 6.5: every case unstable at Fc = 3,000 N is stable at 5,000 N."""
    cases = by_levels(factorial)
    for key, low in cases.items():
        if dict(key)['clamp_force'] == 3000.0 and not low.stable:
            high = cases[tuple(sorted({**dict(key), 'clamp_force': 5000.0}.items()))]
            assert high.stable, (dict(key), high.worst_slip, high.slip_contact)


def test_clamp_force_lowers_slip_with_damping():
    """With the measured level of damping (zeta 5 %, thesis Ch. 4-5) the clamp force
    effect of Table 6.5 is there: 5,000 N slips less than 3,000 N in every pair."""
    import yaml
    data = yaml.safe_load(FACTORIAL.read_text())
    data['factors'] = {'friction': [0.25, 0.35], 'layout': [1, 2],
                       'clamp_force': [3000, 5000], 'damping_ratio': [0.05]}
    data['case_order'] = ['layout', 'clamp_force', 'friction', 'damping_ratio']
    data['operation'].update({'passes': {'every': 8}})
    result = study.run_study(study.parse_spec(data, FACTORIAL))
    cases = by_levels(result)
    for key, low in cases.items():
        if dict(key)['clamp_force'] == 3000.0:
            high = cases[tuple(sorted({**dict(key), 'clamp_force': 5000.0}.items()))]
            assert high.worst_slip < low.worst_slip - 20.0, dict(key)


def test_processes_and_dask_give_the_serial_table():
    distributed = pytest.importorskip('dask.distributed')
    import yaml
    data = yaml.safe_load(FACTORIAL.read_text())
    data['factors'] = {'friction': [0.25, 0.35], 'clamp_force': [3000, 5000]}
    data.pop('case_order')
    data['operation'].update({'passes': 'first-last', 'positions': [0.5]})
    spec = study.parse_spec(data, FACTORIAL)
    serial = study.run_study(spec)
    local = study.run_study(spec, workers=2)
    # One thread in the process: threadpoolctl's BLAS limit is per process, and cases in
    # concurrent threads of one process race on it (differences of ~1e-7 relative).
    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        remote = study.run_study(spec, client=client)
    assert remote.executor.startswith('dask')
    for other in (local, remote):
        assert [r.case for r in other.results] == [r.case for r in serial.results]
        for a, b in zip(serial.results, other.results, strict=True):
            np.testing.assert_allclose(b.liftoff, a.liftoff, rtol=1e-12, atol=1e-15)
            np.testing.assert_allclose(b.slip, a.slip, rtol=1e-12, atol=1e-9)
    assert serial.results[0].worst_slip != serial.results[1].worst_slip   # cases differ


@pytest.mark.parametrize('change, message', [
    ({'factors': {'spindel_speed': [12000]}}, "unknown factor 'spindel_speed'"),
    ({'factors': {'friction': [0.25, -0.1]}}, 'factors.friction[1]: friction: must be >= 0'),
    ({'factors': {'friction': 0.25}}, 'factors.friction: expected a non-empty list'),
    ({'factors': {'layout': [1, 3]}}, 'factors.layout[1]: layout 3 is not in layouts'),
    ({'factors': {'clamp_force': [3000, 20000]}},
     'case 2 (clamp_force 20000.0): ' ),
    ({'factors': {'spindle_speed_rpm': ['fast']}}, "expected a number, got 'fast'"),
    ({'factors': {'friction': [0.25, 0.25]}}, 'levels repeat'),
    ({'factors': {'config:elements.L9.position': [[0, 0, 0]]}}, "no list item 'L9'"),
    ({'design': 'random'}, 'design: expected one of factorial, sensitivity'),
    ({'operation': {'passes': 'some'}}, 'operation.passes: expected all, first-last'),
    ({'operation': {'slot': {'width': -1}}}, 'operation.slot.width: expected a positive'),
    ({'operation': {'slot': {'depth': 0.0123}}}, 'not a whole number of levels'),
    ({'colour': 'red'}, 'colour: unknown key'),
])
def test_spec_errors_name_the_problem(change, message):
    import yaml
    data = yaml.safe_load(FACTORIAL.read_text())
    data.pop('case_order')
    data.update(change)
    with pytest.raises(study.StudyError) as err:
        study.parse_spec(data, FACTORIAL)
    assert message in str(err.value)
    if 'clamp_force 20000' in message:
        assert 'outside force_range' in str(err.value)


def test_sensitivity_spec_errors():
    import yaml
    data = yaml.safe_load(SENSITIVITY.read_text())
    data['sweep'] = {'layout': {'relative': [0.1]}}
    with pytest.raises(study.StudyError, match='relative deviations need a numeric base'):
        study.parse_spec(data, SENSITIVITY)
    data['sweep'] = {'clamp_force': {'levels': [3000]}, 'feed_per_tooth': {'levels': [1e-4]}}
    with pytest.raises(study.StudyError, match='feed_per_tooth needs a base value'):
        study.parse_spec(data, SENSITIVITY)


def test_cli_study_table_json_and_plots(tmp_path, capsys):
    import yaml
    data = yaml.safe_load(SENSITIVITY.read_text())
    data['layouts'] = {k: str(STUDIES / v) for k, v in data['layouts'].items()}
    data['operation'].update({'passes': 'first-last', 'positions': [0.5]})
    spec = tmp_path / 'spec.yaml'
    spec.write_text(yaml.safe_dump(data))
    plots = tmp_path / 'plots'
    assert main(['study', str(spec), '--plot-dir', str(plots)]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if line[3:8].strip().isdigit()]
    assert len(rows) == 5
    assert '0.315' in rows[0] and '0.385' in rows[4]
    assert all(line.startswith(' * ') == ('L' in line.split()[-1] or 'C' in line.split()[-1])
               for line in rows)
    for name in ('liftoff.png', 'slip.png', 'sensitivity.png'):
        assert (plots / name).stat().st_size > 1000
    assert main(['study', str(CONFIG_DIR / 'deng2006_ch6_layout2.yaml'), str(spec),
                 '--json']) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc['schema'] == study.SCHEMA and len(doc['cases']) == 5
    c = doc['cases'][2]
    assert c['case']['friction'] == 0.35 and len(c['contacts']) == 10
    assert c['stable'] == (c['worst_liftoff_m'] <= 0 and c['worst_slip_N'] <= 0)
    assert main(['study', str(tmp_path / 'missing.yaml')]) == 1
    assert 'cannot read study spec' in capsys.readouterr().err
