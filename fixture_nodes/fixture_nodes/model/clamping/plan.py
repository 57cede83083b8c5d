"""Clamp planning: one entry point over the search methods."""

from __future__ import annotations

from fixture_nodes.model.clamping.problem import ClampPlan, ClampProblem
from fixture_nodes.model.clamping.pso import particle_swarm
from fixture_nodes.model.clamping.ray import ray_search


def optimize_clamps(problem: ClampProblem, method: str = 'ray', seed: int = 0) -> ClampPlan:
    """Minimum-norm stable clamp forces for the problem's pass ('ray' or 'pso')."""
    if method == 'pso':
        plan = particle_swarm(problem, seed=seed)
        if not plan.feasible:
            upper = problem.evaluate(problem.upper)
            plan.note = (f'infeasible: no stable forces found; limiting: {upper.kind} at '
                         f'{upper.limiting}')
        return plan
    if method == 'ray':
        return ray_search(problem)
    raise ValueError(f'method must be ray or pso, got {method!r}')
