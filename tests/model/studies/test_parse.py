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
    ({'design': 'randomised'}, 'design: expected one of factorial, sensitivity, random'),
    ({'design': 'random'}, 'samples: expected a number of cases >= 1, got None'),
    ({'samples': 10}, 'samples: only for design: random'),
    ({'evaluate': 'truth'}, 'evaluate: truth needs path: point'),
    ({'truth': {'damping_ratio': 0.1}}, 'truth: only with evaluate: truth'),
    ({'factors': {'static': ['exact']}}, 'factors.static[0]: static: expected one of optimum'),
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


TRUTH = STUDIES / 'criterion_vs_truth.yaml'


def test_random_design_is_seeded_and_draws_every_clamp():
    """design: random: the same seed gives the same cases, a clamp force per clamp of the
    case's layout, every value inside its distribution; the first N of a larger draw are
    the draw of N."""
    spec = study.load_spec(TRUTH)
    assert len(spec.cases) == 300 and spec.evaluate == 'truth' and spec.seed == 2006
    assert spec.factors[0] == 'layout'
    clamps = {'ch3': 2, 'ch6-1': 4, 'ch6-2': 4, 'ch7': 3}
    assert {c['layout'] for c in spec.cases} == set(clamps)
    for c in spec.cases:
        assert len(c['clamp_forces']) == clamps[c['layout']]
        assert all(1000 <= f <= 6000 for f in c['clamp_forces'])
        assert 0.2 <= c['friction'] <= 0.45 and 1500 <= c['spindle_speed_rpm'] <= 15000
        assert 3e-5 <= c['feed_per_tooth'] <= 6e-4
    # log-uniform: as many feeds below the geometric mean as above it (within noise)
    below = sum(c['feed_per_tooth'] < (3e-5 * 6e-4) ** 0.5 for c in spec.cases)
    assert 120 < below < 180
    again = study.load_spec(TRUTH, samples=20)
    assert list(again.cases) == list(spec.cases[:20])
    assert spec.truth.static == ('optimum', 'clamp-loads', 'frictionless')
    assert spec.truth.criteria == ('thesis', 'force', 'hertz')


@pytest.mark.parametrize('change, message', [
    ({'factors': {'friction': {'uniform': [0.4, 0.2]}}}, 'factors.friction.uniform: expected'),
    ({'factors': {'friction': {'gauss': [0.3, 0.1]}}}, 'factors.friction: expected a list'),
    ({'factors': {'clamp_forces': {'uniform': [-10, 10]}}}, 'clamp_forces: must be >= 0'),
    ({'factors': {'clamp_forces': {'uniform': [1000, 20000]}}}, 'outside force_range'),
    ({'factors': {'feed_per_tooth': {'log_uniform': [0.0, 1e-4]}}}, 'and low > 0'),
    ({'truth': {'static': ['optimum', 'exact']}}, 'truth.static: expected a list of distinct'),
    ({'truth': {'sample_rate': 0}}, 'truth.sample_rate: expected a number'),
    ({'truth': {'wind': 1}}, 'truth.wind: unknown key'),
    ({'samples': 0}, 'samples: expected a number of cases >= 1'),
    ({'operation': {'path': 'slot'}}, 'evaluate: truth needs path: point'),
])
def test_truth_spec_errors_name_the_problem(change, message):
    import yaml
    data = yaml.safe_load(TRUTH.read_text())
    data['samples'] = 30
    for key, value in change.items():
        if isinstance(value, dict) and isinstance(data.get(key), dict):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    with pytest.raises(study.StudyError) as err:
        study.parse_spec(data, TRUTH)
    assert message in str(err.value)


def test_fix_factor_sets_a_level_or_the_compared_variants():
    spec = study.fix_factor(study.load_spec(FACTORIAL), 'static', 'clamp-loads')
    assert spec.factors[-1] == 'static' and all(c['static'] == 'clamp-loads'
                                                for c in spec.cases)
    with pytest.raises(study.StudyError, match='the spec varies static already'):
        study.fix_factor(spec, 'static', 'optimum')
    with pytest.raises(study.StudyError, match='static: expected one of'):
        study.fix_factor(spec, 'static', 'exact')
    truth = study.fix_factor(study.load_spec(TRUTH, samples=3), 'criterion', 'hertz')
    assert truth.truth.criteria == ('hertz',) and truth.factors == study.load_spec(
        TRUTH, samples=3).factors
