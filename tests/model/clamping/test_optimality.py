"""The planner's answer is the best one: over 20 random passes (tests/clampcases.py: light to
heavy cuts, Ch. 3 and Ch. 7, four spindle speeds, undamped or damped) the default method (ray
search and its global safeguard) is within 1 % of PSO with many particles and of a dense
grid of the bounds box. Undamped, the stable set is islands between resonance bands, where
the ray search alone was up to 2.9x the grid's optimum. About 3-6 minutes on two shared
cores (mostly PSO); ``-m 'not slow'`` skips it."""

import functools
import itertools

import numpy as np
import pytest

from fixture_nodes.model.clamping import optimize_clamps, particle_swarm

from clampcases import random_cases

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
