"""The criteria against the nonlinear truth model (evaluate: truth): a case agrees with the
truth and predictor run by hand, the summary's confusion matrices, lags and margins
follow their definitions, the committed summary is what its CSV gives, and the clamp
planner's default margins cover it."""

import json
import math
import pathlib

import numpy as np
import pytest
import yaml

from fixture_nodes.model import studies as study
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.model.truth import sampled_input, TruthModel, TruthSettings

from conftest import CONFIG_DIR

ROOT = pathlib.Path(__file__).resolve().parents[3]
SMALL = CONFIG_DIR / 'studies' / 'criterion_vs_truth_small.yaml'
COMMITTED = ROOT / 'docs' / 'data' / 'criterion-vs-truth'


@pytest.fixture(scope='module')
def small():
    return study.run_study(study.load_spec(SMALL))


def test_a_case_is_the_truth_and_the_predictor_run_by_hand(small):
    """Case 1 again, with the library's pieces called directly (optimum variant)."""
    result = small.results[0]
    case = result.case
    config = load_config(CONFIG_DIR / 'deng2006_ch3.yaml')
    assert case['layout'] == 'ch3'
    forces = list(case['clamp_forces'])
    op = config.operation
    condition = MillingCondition.from_operation(
        op, spindle_speed=case['spindle_speed_rpm'] * math.pi / 30,
        feed_per_tooth=case['feed_per_tooth'])
    dt = 1e-4
    n = int(round(2 * 2 * math.pi / condition.spindle_speed / dt)) + 1
    t = np.arange(n) * dt
    force, torque = milling_forces(condition, t)
    truth = TruthModel(config, forces, friction=case['friction'],
                       settings=TruthSettings(damping_ratio=0.04))
    run = truth.simulate(dt, n, sampled_input(dt, force, torque, op.machining_point))
    check = result.checks['optimum']
    first = run.first('slip')
    assert (first is None) == math.isnan(check.truth_slip_time)
    if first is not None:
        assert first.time == check.truth_slip_time and first.contact == check.truth_slip_contact
    model = FixtureModel(config, forces, friction=case['friction'], damping_ratio=0.04)
    q, _, _ = model.integrator(dt).step(model.generalized_force(force, torque,
                                                                op.machining_point))
    for form, pred in check.predictions.items():
        lift, slip = model.criteria(form).values(q)
        assert pred.liftoff == pytest.approx(lift.max(), rel=1e-9, abs=1e-15)
        assert pred.slip == pytest.approx(slip.max(), rel=1e-9, abs=1e-9)


def test_summary_follows_its_definitions(small):
    summaries = study.summarize(small.results)
    assert [(v.static, v.criterion) for v in summaries][:3] == [
        ('optimum', 'thesis'), ('optimum', 'force'), ('optimum', 'hertz')]
    some_unstable = False
    for v in summaries:
        checks = [r.checks[v.static] for r in small.results if not r.checks[v.static].error]
        preds = [c.predictions[v.criterion] for c in checks]
        for kind in study.KINDS:
            c = v.confusion[kind]
            assert c.total == v.cases == len(checks)
            assert c.tp + c.fn == sum(ch.truth(kind) for ch in checks)
        for kind in ('liftoff', 'slip'):
            truth = np.array([ch.truth(kind) for ch in checks])
            values = np.array([getattr(p, kind) for p in preds])
            m = v.margin[kind]
            assert np.all(values[truth] + m >= 0)          # misses none
            if m > 0:                                      # and is the smallest that does
                some_unstable = True
                assert np.any(values[truth] + 0.999 * m < 0)
        unstable = np.array([ch.truth('any') for ch in checks])
        lv = np.array([p.liftoff for p in preds])
        sv = np.array([p.slip for p in preds])
        vm = v.verdict_margin
        assert np.all((lv[unstable] + vm['liftoff'] >= 0) | (sv[unstable] + vm['slip'] >= 0))
        assert vm['false_alarms'] <= v.false_alarms_at_margin['any']
    assert some_unstable


def test_the_thesis_form_warns_of_slip_before_the_truth_slips(small):
    """The linear criterion fires as soon as |T| reaches the cone; the truth counts a
    macro-slip after 20 um of sliding, so the slip lag is negative (early warning)."""
    (v,) = [v for v in study.summarize(small.results)
            if (v.static, v.criterion) == ('optimum', 'thesis')]
    assert v.confusion['slip'].tp >= 3 and v.lag['slip']['50'] < 0


def test_summary_files_round_trip(small, tmp_path):
    paths = study.write_summary(small, tmp_path / 'small')
    assert [p.name for p in paths] == ['small.json', 'small.csv']
    again = study.summarize(study.read_summary_csv(paths[1]))
    for a, b in zip(study.summarize(small.results), again, strict=True):
        assert (a.static, a.criterion, a.confusion, a.margin) == (
            b.static, b.criterion, b.confusion, pytest.approx(b.margin, rel=1e-5))
    doc = json.loads(paths[0].read_text())
    assert doc['samples'] == 16 and 'cases' not in doc
    first = study.summarize(small.results)[0].to_json()
    assert doc['summary']['all'][0] == json.loads(json.dumps(first))
    assert set(doc['summary']['by_layout']) == {'ch3', 'ch6-1', 'ch6-2', 'ch7'}


def test_committed_summary_is_its_csv_and_the_planner_margins_cover_it():
    """docs/data/criterion-vs-truth.{json,csv}: the 300-case study. Its summary is what the
    CSV gives; the clamp planner's default margins (its parameter schema and the generated
    cell_params.yaml) are at
    least the margins of the default variant (optimum static model, thesis criterion)."""
    doc = json.loads(COMMITTED.with_suffix('.json').read_text())
    assert doc['samples'] == 300 and doc['seed'] == 2006
    recomputed = study.summarize(study.read_summary_csv(COMMITTED.with_suffix('.csv')))
    for stored, again in zip(doc['summary']['all'], recomputed, strict=True):
        assert stored['confusion'] == again.to_json()['confusion']
        assert stored['margin'] == pytest.approx(again.margin, rel=1e-5, abs=1e-12)
    default = next(v for v in recomputed if (v.static, v.criterion) == ('optimum', 'thesis'))
    params = yaml.safe_load((CONFIG_DIR / 'cell_params.yaml').read_text())
    planner = params['/**/clamp_planner_node']['ros__parameters']
    schema = yaml.safe_load((ROOT / 'fixture_nodes' / 'fixture_nodes' / 'nodes' /
                             'clamp_planner_node_parameters.yaml').read_text())
    defaults = {k: v['default_value'] for k, v in schema['clamp_planner_node'].items()}
    for key, kind in (('liftoff_margin', 'liftoff'), ('slip_margin', 'slip')):
        assert planner[key] == defaults[key] >= default.margin[kind] > 0, key
