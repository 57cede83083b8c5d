"""Clamp planning: one entry point over the search methods, and the rule that a plan is
never worse than the best stable point the search evaluated."""

from __future__ import annotations

from collections.abc import Callable
import dataclasses

import numpy as np

from fixture_nodes.model.clamping.problem import ClampPlan, ClampProblem, Evaluation
from fixture_nodes.model.clamping.pso import particle_swarm
from fixture_nodes.model.clamping.ray import descend, ray_search
from fixture_nodes.model.clamping.safeguard import best_stable, refine_grid

POLISH_STARTS = 3     # lowest-norm stable points of the safeguard that SQP starts from
SAFEGUARD_POINTS = 64  # level-0 grid points of the safeguard (8 per clamp for two clamps)


def _norm(e: Evaluation) -> float:
    return e.norm


def _safeguarded(problem: ClampProblem, points: int,
                 first_plan: Callable[[ClampPlan], None] | None = None) -> ClampPlan:
    """The ray search, then the global safeguard (:func:`refine_grid` of about ``points``
    level-0 points), then SQP (:func:`descend`) from the lowest-norm stable points the
    safeguard found; the plan is the least-norm stable point of all of it. ``first_plan``
    gets the ray search's plan before the safeguard starts."""
    plan = ray_search(problem)
    if first_plan is not None and points > 0:
        first_plan(dataclasses.replace(
            plan, history=list(plan.history), note=plan.note or (
                'first plan: the boundary search alone, a local optimum; the safeguarded '
                'plan follows')))
    if points <= 0:
        plan.note = plan.note or ('boundary search alone (safeguard off): a local optimum, '
                                  'not checked over the bounds box')
        return plan
    ray_norm = plan.objective if plan.feasible else np.inf
    grid = refine_grid(problem, points=points)
    finest = float(np.max(grid.finest_spacing))
    stable = sorted((e for e in problem.cache.values() if e.feasible), key=_norm)
    starts: list[Evaluation] = []
    for e in stable:
        if len(starts) == POLISH_STARTS:
            break
        if all(np.max(np.abs(e.forces - s.forces)) > finest for s in starts):
            starts.append(e)                  # one start per neighbourhood
    for e in starts:
        descend(problem, e)
    best = best_stable(problem)
    history = plan.history
    if best is None:
        upper = problem.evaluate(problem.upper)
        note = (f'infeasible: no stable forces among {problem.evaluations} evaluated (the '
                f'boundary search and a {grid.points_per_clamp}-point-per-clamp grid of the '
                f'bounds refined to {finest:.0f} N); at the upper bounds {upper.kind} at '
                f'{upper.limiting}')
        return ClampPlan(problem.load.pass_index, 'ray', upper.forces, _norm(upper), False,
                         upper, problem.evaluations, history, note)
    # What is proven: no point evaluated is stable below the plan; the grid's resolution.
    note = (f'least-norm stable point of {problem.evaluations} evaluated (boundary search, '
            f'{grid.points_per_clamp}-point-per-clamp grid refined to {finest:.0f} N, SQP '
            f'from its {len(starts)} best)')
    if _norm(best) < ray_norm * (1.0 - 1e-3):
        note += ('; the boundary search alone ended at '
                 + (f'{ray_norm:.0f} N' if np.isfinite(ray_norm) else 'no stable point'))
    history.append(_norm(best))
    return ClampPlan(problem.load.pass_index, 'ray', best.forces, _norm(best), True, best,
                     problem.evaluations, history, note)


def optimize_clamps(problem: ClampProblem, method: str = 'ray', seed: int = 0,
                    safeguard_points: int = SAFEGUARD_POINTS,
                    first_plan: Callable[[ClampPlan], None] | None = None) -> ClampPlan:
    """Minimum-norm stable clamp forces for the problem's pass: 'ray' (the boundary search
    with the global safeguard of about ``safeguard_points`` level-0 grid points, the
    default; 0: the boundary search alone, local) or 'pso' (the thesis's swarm). Either
    way the plan is the least-norm stable point evaluated.

    Two stages ('ray' with the safeguard): ``first_plan`` is called with the boundary
    search's plan (a copy; its note says it is local) as soon as it is known, about a
    sixth of the evaluations, then the safeguard runs on the same evaluations and the
    returned plan is the same as without the callback. The first plan may be infeasible
    where the safeguard then finds stable forces; it is never below the final plan's
    norm when both are feasible."""
    if method == 'ray':
        return _safeguarded(problem, safeguard_points, first_plan)
    if method != 'pso':
        raise ValueError(f'method must be ray or pso, got {method!r}')
    plan = particle_swarm(problem, seed=seed)
    best = best_stable(problem)
    if best is not None and (not plan.feasible or _norm(best) < plan.objective):
        plan.forces, plan.objective, plan.feasible, plan.evaluation = (
            best.forces, _norm(best), True, best)
    if not plan.feasible:
        upper = problem.evaluate(problem.upper)
        plan.note = (f'infeasible: no stable forces found; limiting: {upper.kind} at '
                     f'{upper.limiting}')
    return plan
