"""The planner's answer is the best one: over 20 random passes (tests/clampcases.py: light to
heavy cuts, Ch. 3 and Ch. 7, four spindle speeds, undamped or damped) the default method (ray
search and its global safeguard) is within 1 % of PSO with many particles and of a dense
grid of the bounds box. Undamped, the stable set is islands between resonance bands, where
the ray search alone was up to 2.9x the grid's optimum.

Two forms: the references recomputed (``slow``: 15 minutes on two cores, mostly PSO and the
grid; ``make test-slow``), and the plan against the references stored by
``python tests/clampcases.py`` (tests/data/clamp_references.json; in ``make test``): each
stored reference must still be stable under today's model, so they cannot go stale
unnoticed."""

import functools
import itertools
import json

import numpy as np
import pytest

from fixture_nodes.model.clamping import optimize_clamps, particle_swarm

from clampcases import random_cases, REFERENCES

COUNT = 20
GRID = {2: 41, 3: 21}         # dense grid points per clamp: 225 N (Ch. 3), 250 N (Ch. 7)


@functools.cache
def cases():
    return random_cases(COUNT)


def dense_grid_below(problem, limit):
    """The first stable point of the dense grid in order of increasing norm, if one is
    below ``limit`` [N] (None if none is): the least-norm stable grid point, at the cost of
    the points below it only."""
    n = problem.lower.size
    axes = [np.linspace(lo, hi, GRID[n]) for lo, hi in zip(problem.lower, problem.upper,
                                                          strict=True)]
    points = np.array(list(itertools.product(*axes)))
    norms = np.linalg.norm(points, axis=1)
    for j in np.argsort(norms):
        if norms[j] >= limit:
            return None
        if problem.evaluate(points[j]).feasible:
            return points[j]
    return None


@pytest.mark.slow
@pytest.mark.parametrize('index', range(COUNT), ids=[f'case{i:02d}' for i in range(COUNT)])
def test_the_plan_is_within_1_percent_of_pso_and_of_a_dense_grid(index):
    case = cases()[index]
    problem = case.problem()
    plan = optimize_clamps(problem, 'ray')
    assert plan.feasible == problem.evaluate(plan.forces).feasible
    # Within 1 %: no reference finds a stable point 1 % below the plan (or any, if the plan
    # says the pass is infeasible). The references share the plan's evaluation cache.
    limit = plan.objective / 1.01 if plan.feasible else np.inf
    point = dense_grid_below(problem, limit)
    assert point is None, (f'{case.label}: plan {plan.objective:.0f} N, a dense grid point '
                           f'{np.round(point)} N has |F| {np.linalg.norm(point):.0f} N')
    swarm = particle_swarm(problem, seed=index, particles=50, iterations=40, patience=10)
    assert not (swarm.feasible and swarm.objective < limit), (
        f'{case.label}: plan {plan.objective:.0f} N, PSO {swarm.objective:.0f} N')


@functools.cache
def stored():
    return json.loads(REFERENCES.read_text())


@pytest.mark.parametrize('index', range(COUNT), ids=[f'case{i:02d}' for i in range(COUNT)])
def test_the_plan_is_within_1_percent_of_the_stored_references(index):
    case, ref = cases()[index], stored()['cases'][index]
    assert ref['label'] == case.label, 'the cases changed: python tests/clampcases.py'
    assert stored()['grid_points_per_clamp'] == {str(k): v for k, v in GRID.items()}
    problem = case.problem()
    found = [r for r in (ref['grid'], ref['pso']) if r is not None]
    for r in found:     # still stable under today's model, else the references are stale
        assert problem.evaluate(r['forces']).feasible, (
            f'{case.label}: stored reference {r["forces"]} N is no longer stable: '
            f'python tests/clampcases.py')
    plan = optimize_clamps(problem, 'ray')
    assert plan.feasible == problem.evaluate(plan.forces).feasible
    if found:
        best = min(r['norm'] for r in found)
        assert plan.feasible and plan.objective <= 1.01 * best, (
            f'{case.label}: plan {plan.objective:.0f} N, reference {best:.0f} N')
