"""Ray-boundary search for the smallest stable clamp forces: along directions from the
origin, the boundary of the stable set by bisection, then SQP-like steps on it."""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy import optimize

from fixture_nodes.model.clamping.problem import ClampPlan, ClampProblem, Evaluation
from fixture_nodes.model.clamping.pso import particle_swarm


def _direction(angles: np.ndarray, n: int) -> np.ndarray:
    """Unit vector in the positive orthant from n-1 angles in [0, pi/2]."""
    a = np.clip(angles, 0.0, math.pi / 2)
    d = np.ones(n)
    for i, t in enumerate(a):
        d[i] *= math.cos(t)
        d[i + 1:] *= math.sin(t)
    return d


def _boundary(problem: ClampProblem, d: np.ndarray, guess: float | None = None,
              tolerance: float = 2e-3, origin: np.ndarray | None = None,
              ) -> tuple[float, Evaluation | None]:
    """Smallest stable scale s along the ray F = origin + s d (d >= 0; origin: the lower
    bounds by default) within the bounds, to the
    relative ``tolerance``, and the evaluation there; (inf, None) when even the largest
    scale is unstable. Bracketing: the far end first, then ``guess`` (the previous
    boundary): if stable, downwards in steps growing 3 % (or twice the tolerance), 6 %,
    12 % ...; then the Illinois
    variant of regula falsi on the worst normalised margin (superlinear where one contact
    limits)."""
    o = problem.lower if origin is None else np.asarray(origin, dtype=float)
    with np.errstate(divide='ignore', invalid='ignore'):
        s_hi = float(np.min(np.where(d > 0, (problem.upper - o) / d, np.inf)))
        s_lo = max(float(np.max(np.where(d > 0, (problem.lower - o) / d, 0.0))), 0.0)

    def margin(e: Evaluation) -> float:
        return e.margin if math.isfinite(e.margin) else 1e6

    # Monotone along the ray: if the far end is unstable, no scale is stable (one
    # evaluation settles the rays that never reach the stable set).
    top = problem.evaluate(o + s_hi * d)
    if not top.feasible:
        return math.inf, None
    a: float | None = None
    fa: float | None = None
    b, fb, eb = s_hi, margin(top), top
    if guess is not None and s_lo < guess < s_hi:
        e = problem.evaluate(o + guess * d)
        if e.feasible:
            b, fb, eb = guess, margin(e), e
            step = max(0.03, 2.0 * tolerance) * guess
            while a is None:
                s = max(b - step, s_lo)
                e = problem.evaluate(o + s * d)
                if e.feasible:
                    b, fb, eb = s, margin(e), e
                    if s <= s_lo:
                        return s, e
                    step *= 2.0
                else:
                    a, fa = s, margin(e)
        else:
            a, fa = guess, margin(e)
    if a is None:
        e = problem.evaluate(o + s_lo * d)
        if e.feasible:
            return s_lo, e
        a, fa = s_lo, margin(e)
    assert fa is not None                          # set with a
    side = 0
    while b - a > tolerance * b:
        if math.isfinite(fa) and fa > fb and fa < 1e6:
            s = b - fb * (b - a) / (fb - fa)       # regula falsi
            s = min(max(s, a + 0.05 * (b - a)), b - 0.05 * (b - a))
        else:
            s = 0.5 * (a + b)
        e = problem.evaluate(o + s * d)
        if e.feasible:
            b, fb, eb = s, margin(e), e
            if side == 1:
                fa *= 0.5                          # Illinois: the stale end counts less
            side = 1
        else:
            a, fa = s, margin(e)
            if side == -1:
                fb *= 0.5
            side = -1
    return b, eb


def _qp_step(x: np.ndarray, c: np.ndarray, jac: np.ndarray, lower: np.ndarray,
             upper: np.ndarray, radius: float) -> np.ndarray | None:
    """The step d minimising ||x + d||^2 subject to the linearised constraints
    c + J d <= 0, the bounds and |d_j| <= radius (a small QP, SLSQP in units of ||x||);
    None if it fails."""
    scale = float(np.linalg.norm(x))
    xs, js = x / scale, jac * scale
    lo = np.maximum(lower - x, -radius) / scale
    hi = np.minimum(upper - x, radius) / scale
    res = optimize.minimize(
        lambda u: float(np.dot(xs + u, xs + u)), np.zeros_like(x),
        jac=lambda u: 2.0 * (xs + u), method='SLSQP', bounds=list(zip(lo, hi, strict=True)),
        constraints=[{'type': 'ineq', 'fun': lambda u: -(c + js @ u),
                      'jac': lambda u: -js}], options={'maxiter': 100, 'ftol': 1e-12})
    if not res.success and res.status != 9:      # 9: iteration limit, still usable
        return None
    return np.clip(res.x, lo, hi) * scale


def ray_search(problem: ClampProblem, start: np.ndarray | None = None,
               tolerance: float = 2e-3, max_iterations: int = 15,
               coarse: float = 0.05) -> ClampPlan:
    """Minimum-norm stable forces by a boundary search; see the module docstring.

    1. The boundary along the ray of the clamps' nominal forces (``start``), else of the
       upper bounds (if that is unstable too, the pass is infeasible).
    2. Sequential quadratic programming on the boundary: at the current boundary point x
       the Jacobian of every contact's lift-off and slip values (normalised) by forward
       differences (one evaluation per clamp), the QP step to the smallest ||x + d|| under
       the linearised constraints, the bounds and a trust radius; then back onto the
       boundary along the ray through x + d (warm-started line search). A step is kept
       only if it lowers ||F||, so every iterate is a stable boundary point; the radius
       grows after a kept step and shrinks after a refused one.
    """
    n = problem.lower.size
    nominal = np.array([e.force for e in problem.config.clamps]) if start is None else \
        np.asarray(start, dtype=float)
    history: list[float] = []
    lower, span = problem.lower, problem.upper - problem.lower
    best_e, guess = None, None
    # Coarse boundary (5 %) on rays from the lower-bound corner: the nominal forces'
    # direction, each clamp alone and every subset of clamps together (two clamps: also
    # 1 : 4 and 4 : 1; more than three: the axes and the diagonal only), in units of
    # the bounds' span; the distance found is the next ray's guess.
    levels = (0.0, 0.25, 1.0) if n == 2 else (0.0, 1.0)
    subsets = [np.array(m) for m in itertools.product(levels, repeat=n)
               if max(m) == 1.0] if n <= 3 else \
        [np.eye(n)[j] for j in range(n)] + [np.ones(n)]
    directions = [m * span for m in subsets]
    own = np.maximum(nominal - lower, 0.0)
    if np.any(own > 0) and max(float(np.dot(own, d) / np.linalg.norm(own) / np.linalg.norm(d))
                               for d in directions) < 0.95:
        directions.insert(0, own)           # the nominal forces, unless close to another
    for candidate in directions:
        if not np.any(candidate > 0):
            continue
        d = candidate / np.linalg.norm(candidate)
        s, e = _boundary(problem, d, guess=guess, tolerance=coarse)
        if e is not None:
            guess = s
            if best_e is None or np.linalg.norm(e.forces) < np.linalg.norm(best_e.forces):
                best_e = e
        history.append(float(np.linalg.norm(best_e.forces)) if best_e is not None
                       else math.nan)       # nothing stable yet (a gap in the plot)
    note = ''
    if best_e is None:
        upper = problem.evaluate(problem.upper)
        note = (f'infeasible: even the upper bounds are unstable ({upper.kind} at '
                f'{upper.limiting})')
        return ClampPlan(problem.load.pass_index, 'ray', upper.forces,
                         float(np.linalg.norm(upper.forces)), False, upper,
                         problem.evaluations, history, note)
    loose = 4.0 * tolerance                    # line searches of the SQP; polished at the end
    x, ex = best_e.forces, best_e
    history.append(float(np.linalg.norm(x)))
    radius = 0.25 * float(np.linalg.norm(x))
    for _ in range(max_iterations):
        if ex.constraints is None or radius < tolerance * np.linalg.norm(x):
            break
        c = ex.constraints
        h = np.maximum(0.01 * x, 1e-3 * span)
        jac = np.empty((c.size, n))
        ok = True
        for j in range(n):
            # Forward difference; where the static model fails at that point (its SLSQP
            # occasionally stops on a line-search error), the other side or twice the step.
            for step in (h[j], -h[j], 2.0 * h[j], -2.0 * h[j]):
                xj = x.copy()
                xj[j] += step
                if not problem.lower[j] <= xj[j] <= problem.upper[j]:
                    continue
                ej = problem.evaluate(xj)
                if ej.constraints is not None:
                    jac[:, j] = (ej.constraints - c) / step
                    break
            else:
                ok = False
                break
        if not ok:
            break
        near = c > c.max() - 50.0             # constraints that can become active
        dstep = _qp_step(x, c[near], jac[near], problem.lower, problem.upper, radius)
        if dstep is None:
            break
        y = x + dstep
        if np.linalg.norm(y) >= np.linalg.norm(x) * (1.0 - 0.5 * tolerance):
            break                             # no descent predicted: a KKT point
        rel = y - lower
        if not np.any(rel > 1e-9):
            break
        s, ey = _boundary(problem, rel / np.linalg.norm(rel), guess=float(np.linalg.norm(rel)),
                          tolerance=loose)
        if ey is not None and np.linalg.norm(ey.forces) < np.linalg.norm(x):
            x, ex = ey.forces, ey
            radius = min(2.0 * radius, float(np.linalg.norm(span)))
        else:
            radius *= 0.3
        history.append(float(np.linalg.norm(x)))
    rel = x - lower
    if np.any(rel > 0):                       # polish: the boundary on the last ray, to tol.
        _, ep = _boundary(problem, rel / np.linalg.norm(rel), guess=float(np.linalg.norm(rel)),
                          tolerance=tolerance)
        if ep is not None and np.linalg.norm(ep.forces) <= np.linalg.norm(x):
            x = ep.forces
            history.append(float(np.linalg.norm(x)))
    best = problem.evaluate(x)
    if not best.feasible:
        plan = particle_swarm(problem)
        plan.method = 'ray->pso'
        plan.note = 'boundary search lost feasibility; PSO fallback'
        return plan
    return ClampPlan(problem.load.pass_index, 'ray', best.forces,
                     float(np.linalg.norm(best.forces)), True, best, problem.evaluations,
                     history, note)
