"""The clamp planner's global safeguard: a grid of the bounds box, refined where a lower
stable norm can still be, and the best stable point evaluated.

Why a safeguard: the boundary search (:mod:`.ray`) is local. Undamped (the thesis's model
and the bundled configs), the stable set of clamp forces is not one region but islands
between resonance bands: a natural frequency rises with the preload and crosses a
tooth-passing harmonic. On the Chapter 3 fixture with 0.02 mm/tooth the rays end on an
island at |F| = 10.3 kN while one at 3.8 kN exists. No black-box search proves a global
optimum; what the planner can prove is the least-norm stable point among those it
evaluated, at the resolution it searched, and this module makes that search global.

:func:`refine_grid`: level 0 is a grid of k points per clamp (k^n about ``points``) over
the box that can hold a point below the best stable norm known. On each level, of the
cells that can hold a stable point below the best norm found so far (their lowest corner is
below it: the norm grows along every axis in the positive orthant) and that have no stable
corner yet (from a stable corner the SQP polish searches), the ``keep`` cells whose corners
come closest to stability (lowest worst margin) are halved along every axis and their new
corners evaluated: the refinement looks for islands not found yet. Three levels take the
spacing to an eighth of the grid's. A narrow island that no corner of the grid comes close
to can still be missed: the resolution is in the plan's note. (Refining the cells closest
to stability including those with a stable corner spent the levels on the neighbourhood
of the best point: on one undamped Ch. 3 pass it ended at 5,410 N, with a stable point at
3,517 N that this rule finds.)
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np

from fixture_nodes.model.clamping.problem import ClampProblem, Evaluation, force_norm


@dataclasses.dataclass(frozen=True)
class GridSearch:
    """What :func:`refine_grid` searched: evaluations it asked for, points per clamp of
    the level-0 grid, and the finest spacing reached [N] (per clamp)."""

    evaluations: int
    points_per_clamp: int
    finest_spacing: np.ndarray


def best_stable(problem: ClampProblem) -> Evaluation | None:
    """The least-norm stable evaluation of ``problem`` so far (its cache), or None."""
    stable = [e for e in problem.cache.values() if e.feasible]
    return min(stable, key=lambda e: e.norm) if stable else None


def _margin(e: Evaluation) -> float:
    return e.margin if math.isfinite(e.margin) else 1e6


def refine_grid(problem: ClampProblem, points: int = 64, levels: int = 3,
                keep: int | None = None) -> GridSearch:
    """Evaluate the refined grid of the bounds box (see the module docstring); the
    results are in ``problem.cache``. ``keep`` cells per level (default: 4, fewer when a
    cell has many corners: about ``points`` new evaluations per level at most).

    A point whose norm is not below the best stable norm known when the grid starts (the
    boundary search's) cannot improve the plan: the grid spans only the box that holds the
    points below it (each clamp from its lower bound to where the norm reaches the bound,
    the others at theirs), and its points above the bound are not evaluated. So the better
    the boundary search, the finer and cheaper the grid; the whole bounds box when nothing
    stable is known. (Pruning at the grid's own best as it improves was tried: the
    refinement then lacks the margins that lead it to a narrow island, and on the Ch. 3
    light cut it ended at 4,359 N instead of 3,590 N.)"""
    n = problem.lower.size
    k = min(max(2, int(math.floor(points ** (1.0 / n) + 1e-9))), 17)
    new_corners = 3 ** n - 2 ** n
    if keep is None:
        keep = max(1, min(4, points // new_corners))
    before = problem.evaluations
    lower = problem.lower
    known = best_stable(problem)
    bound = math.inf if known is None else known.norm
    top = problem.upper
    if math.isfinite(bound):
        # The box that holds every point below the bound: along clamp j at most
        # sqrt(bound^2 - sum of the other clamps' lower bounds squared).
        others = float(np.dot(lower, lower)) - lower ** 2
        top = np.clip(np.sqrt(np.maximum(bound ** 2 - others, 0.0)), lower, problem.upper)
    spacing = (top - lower) / (k - 1)
    corners = np.array(list(itertools.product((0, 1), repeat=n)))

    def evaluate(level: int, index: np.ndarray) -> Evaluation | None:
        """The evaluation at a grid point, None where its norm is not below ``bound``."""
        x = lower + index * spacing / 2 ** level
        return None if force_norm(x) >= bound else problem.evaluate(x)

    for index in itertools.product(range(k), repeat=n):
        evaluate(0, np.array(index))
    cells = [np.array(c) for c in itertools.product(range(k - 1), repeat=n)]
    level = 0
    for level in range(levels):
        best = best_stable(problem)
        limit = math.inf if best is None else best.norm
        scored = []
        for cell in cells:
            if force_norm(lower + cell * spacing / 2 ** level) >= limit:
                continue                      # every point of the cell is above the best
            found = [e for e in (evaluate(level, cell + c) for c in corners) if e is not None]
            if found and not any(e.feasible for e in found):
                # Where a corner is stable, SQP from it searches; refine where stability is
                # near but not found yet (another island).
                scored.append((min(_margin(e) for e in found), tuple(cell)))
        if not scored:
            break
        scored.sort()
        cells = []
        for _, parent in scored[:keep]:
            for c in corners:
                child = 2 * np.array(parent) + c
                for corner in corners:
                    evaluate(level + 1, child + corner)
                cells.append(child)
    else:
        level = levels
    return GridSearch(problem.evaluations - before, k, spacing / 2 ** level)
