"""Study specs (thesis Ch. 6): the committed specs give Tables 6.5 and 6.6; every bad spec
is refused with a message that names the problem."""

import pytest

from fixture_nodes.model import studies as study

from conftest import CONFIG_DIR

STUDIES = CONFIG_DIR / 'studies'
FACTORIAL = STUDIES / 'deng2006_ch6_factorial.yaml'
SENSITIVITY = STUDIES / 'deng2006_ch6_sensitivity.yaml'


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
