"""Clamp force optimisation (thesis Chapter 7): the two methods, stability of the result,
and a dense grid search on a two-clamp fixture."""

import numpy as np
import pytest

from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, PassLoad
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.mechanics.system import MassState


@pytest.fixture(scope='module')
def plans(problem):
    return {m: optimize_clamps(problem, m, seed=1) for m in ('ray', 'pso')}


def test_result_is_stable_and_3_percent_less_is_not(problem, plans):
    plan = plans['ray']
    assert plan.feasible and problem.evaluate(plan.forces).feasible
    assert not problem.evaluate(plan.forces * 0.97).feasible


def test_the_two_methods_agree(plans):
    ray, pso = plans['ray'], plans['pso']
    assert pso.feasible
    assert abs(ray.objective - pso.objective) <= 0.01 * pso.objective
    assert ray.evaluations < pso.evaluations


def test_two_clamp_case_matches_a_dense_grid(problem, plans):
    grid = np.linspace(1000.0, 10000.0, 31)
    # Grid points by increasing norm: the first stable one is the least-norm stable point
    # of the grid (the min over all stable points, in half the evaluations).
    points = sorted(((a, b) for a in grid for b in grid), key=lambda p: np.hypot(*p))
    best = next((np.hypot(a, b) for a, b in points if problem.evaluate([a, b]).feasible),
                np.inf)
    spacing = grid[1] - grid[0]
    assert plans['ray'].objective <= best + 1e-6
    assert plans['ray'].objective >= best - np.sqrt(2) * spacing


def test_an_impossible_pass_is_reported_with_the_limiting_contact(problem):
    config = problem.config
    heavy = MillingCondition.from_operation(config.operation)      # 0.6 mm/tooth
    load = PassLoad.from_condition(1, MassState.initial(config), heavy,
                                   config.operation.machining_point)
    hard = ClampProblem(config, load, np.full(2, 1000.0), np.full(2, 3000.0),
                        damping_ratio=0.04)
    plan = optimize_clamps(hard, 'ray')
    assert not plan.feasible
    assert plan.note.startswith('infeasible') and plan.evaluation.limiting in (
        [e.name for e in config.elements])
    assert np.all(plan.forces <= 3000.0)


@pytest.fixture(scope='module')
def light_cut():
    """The issue's pass: the Ch. 3 config (undamped, as written) with 0.02 mm/tooth, over
    the clamps' ranges. Its stable set is islands between resonance bands."""
    from fixture_nodes.model.clamping import pass_load
    from fixture_nodes.model.config import load_config

    from conftest import CONFIG_DIR
    config = load_config(CONFIG_DIR / 'deng2006_ch3.yaml')
    cond = MillingCondition.from_operation(config.operation, feed_per_tooth=2e-5)
    lo = np.array([e.force_range[0] for e in config.clamps])
    hi = np.array([e.force_range[1] for e in config.clamps])
    problem = ClampProblem(config, pass_load(config, cond, 1), lo, hi)
    return problem, optimize_clamps(problem, 'ray')


def test_the_default_method_is_not_stuck_on_a_far_island(light_cut):
    # The boundary search alone ends at 9,771 / 3,193 N (|F| 10,280 N); PSO (seed 0, Table
    # 7.4) finds 3,936 / 1,892 N (|F| 4,368 N). The default method must be no worse.
    problem, plan = light_cut
    assert plan.feasible and problem.evaluate(plan.forces).feasible
    assert plan.objective <= 4368.0 * 1.01
    assert 'least-norm stable point of' in plan.note and 'grid refined to' in plan.note


def test_the_plan_is_the_best_stable_point_evaluated(light_cut):
    problem, plan = light_cut
    stable = [np.linalg.norm(e.forces) for e in problem.cache.values() if e.feasible]
    assert min(stable) == pytest.approx(plan.objective, rel=1e-12)
    assert np.all(plan.forces <= problem.upper) and np.all(plan.forces >= problem.lower)


def test_without_the_safeguard_the_plan_says_it_is_local(light_cut):
    problem, plan = light_cut
    alone = optimize_clamps(ClampProblem(problem.config, problem.load, problem.lower,
                                         problem.upper), 'ray', safeguard_points=0)
    assert alone.feasible and alone.objective > 2.0 * plan.objective   # the far island
    assert 'safeguard off' in alone.note


def test_the_first_plan_is_the_boundary_search_and_the_final_plan_is_unchanged(light_cut):
    """Two stages: the callback gets the boundary search's plan (the far island here)
    before the safeguard runs; the returned plan is the one computed without it."""
    problem, plan = light_cut
    first = []
    fresh = ClampProblem(problem.config, problem.load, problem.lower, problem.upper)
    final = optimize_clamps(fresh, 'ray', first_plan=first.append)
    alone = optimize_clamps(ClampProblem(problem.config, problem.load, problem.lower,
                                         problem.upper), 'ray', safeguard_points=0)
    assert len(first) == 1 and first[0].feasible
    assert np.array_equal(first[0].forces, alone.forces)
    assert first[0].evaluations == alone.evaluations < final.evaluations
    assert 'first plan' in first[0].note and 'safeguarded plan follows' in first[0].note
    assert np.array_equal(final.forces, plan.forces) and final.note == plan.note
    assert final.objective < 0.5 * first[0].objective     # the safeguard's island
    assert first[0].history != final.history              # a copy, not the final's list
