"""Ray-boundary search for the smallest stable clamp forces: along rays from the lower-bound
corner, the boundary of the stable set by regula falsi, then SQP steps on it.

The stable set is not always crossed once along a ray (undamped, a natural frequency moves
across a tooth-passing harmonic as the preload grows: the stable set is then islands
between resonance bands), so the search is local; :mod:`.safeguard` is the global check
that :func:`~fixture_nodes.model.clamping.plan.optimize_clamps` runs after it."""

from __future__ import annotations

import itertools
import math

import numpy as np
from scipy import optimize

from fixture_nodes.model.clamping.problem import (
    ClampPlan,
    ClampProblem,
    Evaluation,
    force_norm,
)


def _margin(e: Evaluation) -> float:
    """The worst normalised margin, capped where the static model failed."""
    return e.margin if math.isfinite(e.margin) else 1e6


def _ray_ends(problem: ClampProblem, d: np.ndarray, o: np.ndarray) -> tuple[float, float]:
    """The scales of F = o + s d where the ray enters and leaves the bounds box."""
    with np.errstate(divide='ignore', invalid='ignore'):
        s_hi = float(np.min(np.where(d > 0, (problem.upper - o) / d, np.inf)))
        s_lo = max(float(np.max(np.where(d > 0, (problem.lower - o) / d, 0.0))), 0.0)
    return s_lo, s_hi


def _bracketed(problem: ClampProblem, d: np.ndarray, o: np.ndarray, a: float, fa: float,
               b: float, fb: float, eb: Evaluation, tolerance: float,
               ) -> tuple[float, Evaluation]:
    """The boundary between an unstable scale ``a`` (margin fa) and a stable ``b`` > a (fb,
    evaluation eb) to the relative ``tolerance``: the Illinois variant of regula falsi on
    the worst normalised margin (superlinear where one contact limits)."""
    side = 0
    while b - a > tolerance * b:
        if math.isfinite(fa) and fa > fb and fa < 1e6:
            s = b - fb * (b - a) / (fb - fa)       # regula falsi
            s = min(max(s, a + 0.05 * (b - a)), b - 0.05 * (b - a))
        else:
            s = 0.5 * (a + b)
        e = problem.evaluate(o + s * d)
        if e.feasible:
            b, fb, eb = s, _margin(e), e
            if side == 1:
                fa *= 0.5                          # Illinois: the stale end counts less
            side = 1
        else:
            a, fa = s, _margin(e)
            if side == -1:
                fb *= 0.5
            side = -1
    return b, eb


def _boundary(problem: ClampProblem, d: np.ndarray, guess: float | None = None,
              tolerance: float = 2e-3, origin: np.ndarray | None = None,
              ) -> tuple[float, Evaluation | None]:
    """Smallest stable scale s along the ray F = origin + s d (d >= 0; origin: the lower
    bounds by default) within the bounds, to the relative ``tolerance``, and the
    evaluation there; (inf, None) when even the largest scale is unstable. Assumes one
    crossing (monotone margin along the ray): the far end first, then ``guess`` (the
    previous boundary): if stable, downwards in steps growing 3 % (or twice the
    tolerance), 6 %, 12 % ...; then :func:`_bracketed`."""
    o = problem.lower if origin is None else np.asarray(origin, dtype=float)
    s_lo, s_hi = _ray_ends(problem, d, o)
    # If the far end is unstable, no scale is taken to be stable (one evaluation settles
    # the rays that never reach the stable set; the safeguard looks between them).
    top = problem.evaluate(o + s_hi * d)
    if not top.feasible:
        return math.inf, None
    a: float | None = None
    fa: float | None = None
    b, fb, eb = s_hi, _margin(top), top
    if guess is not None and s_lo < guess < s_hi:
        e = problem.evaluate(o + guess * d)
        if e.feasible:
            b, fb, eb = guess, _margin(e), e
            step = max(0.03, 2.0 * tolerance) * guess
            while a is None:
                s = max(b - step, s_lo)
                e = problem.evaluate(o + s * d)
                if e.feasible:
                    b, fb, eb = s, _margin(e), e
                    if s <= s_lo:
                        return s, e
                    step *= 2.0
                else:
                    a, fa = s, _margin(e)
        else:
            a, fa = guess, _margin(e)
    if a is None:
        e = problem.evaluate(o + s_lo * d)
        if e.feasible:
            return s_lo, e
        a, fa = s_lo, _margin(e)
    assert fa is not None                          # set with a
    return _bracketed(problem, d, o, a, fa, b, fb, eb, tolerance)


def _local_boundary(problem: ClampProblem, d: np.ndarray, guess: float, tolerance: float,
                    s_max: float | None = None) -> tuple[float, Evaluation | None]:
    """The boundary along F = lower + s d nearest to ``guess``, without assuming one
    crossing: from ``guess``, if stable downwards, else upwards (to ``s_max`` at most), in
    steps growing 3 %, 6 %, 12 % ... until the stability changes, then
    :func:`_bracketed`. (s, stable evaluation) or (inf, None) when no stable scale is
    met."""
    o = problem.lower
    s_lo, s_hi = _ray_ends(problem, d, o)
    if s_max is not None:
        s_hi = min(s_hi, s_max)
    g = min(max(guess, s_lo), s_hi)
    e = problem.evaluate(o + g * d)
    step = max(0.03, 2.0 * tolerance) * max(g, 1e-9)
    if e.feasible:
        b, fb, eb = g, _margin(e), e
        while True:
            if b <= s_lo:
                return b, eb
            s = max(b - step, s_lo)
            e = problem.evaluate(o + s * d)
            if not e.feasible:
                return _bracketed(problem, d, o, s, _margin(e), b, fb, eb, tolerance)
            b, fb, eb = s, _margin(e), e
            step *= 2.0
    a, fa = g, _margin(e)
    while a < s_hi:
        s = min(a + step, s_hi)
        e = problem.evaluate(o + s * d)
        if e.feasible:
            return _bracketed(problem, d, o, a, fa, s, _margin(e), e, tolerance)
        a, fa = s, _margin(e)
        step *= 2.0
    return math.inf, None


def _qp_step(x: np.ndarray, c: np.ndarray, jac: np.ndarray, lower: np.ndarray,
             upper: np.ndarray, radius: float) -> np.ndarray | None:
    """The step d minimising ||x + d||^2 subject to the linearised constraints
    c + J d <= 0, the bounds and |d_j| <= radius (a small QP, SLSQP in units of ||x||);
    None if it fails."""
    scale = force_norm(x)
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




def _jacobian(problem: ClampProblem, e: Evaluation) -> np.ndarray | None:
    """Forward-difference Jacobian of every contact's normalised lift-off and slip value at
    ``e`` (one evaluation per clamp); where the static model fails at that point (its SLSQP
    occasionally stops on a line-search error), the other side or twice the step. None if
    no step gives a value."""
    x, c = e.forces, e.constraints
    assert c is not None
    n = x.size
    h = np.maximum(0.01 * x, 1e-3 * (problem.upper - problem.lower))
    jac = np.empty((c.size, n))
    for j in range(n):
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
            return None
    return jac


def descend(problem: ClampProblem, start: Evaluation, tolerance: float = 2e-3,
            max_iterations: int = 15, history: list | None = None) -> Evaluation:
    """From a stable evaluation, the least-norm stable boundary point that SQP reaches.

    First the boundary on the ray through ``start`` (towards the lower-bound corner). Then
    at the current boundary point x: the Jacobian (:func:`_jacobian`), the QP step to the
    smallest ||x + d|| under the linearised constraints, the bounds and a trust radius, and
    a line search back onto the boundary along the ray through x + d, near x + d
    (:func:`_local_boundary`, so that a neighbouring island or resonance band does not
    decide). A step is kept only if it lowers ||F||, so every iterate is a stable boundary
    point; the radius grows after a kept step and shrinks after a refused one. Stops at a
    KKT point (no predicted descent) or when the radius collapses; a last line search to
    ``tolerance``. ``history`` gets ||F|| after each iteration."""
    lower, span = problem.lower, problem.upper - problem.lower
    loose = 4.0 * tolerance                    # line searches of the SQP; polished at the end

    def on_ray(x: np.ndarray, tol: float, s_max: float | None = None) -> Evaluation | None:
        rel = x - lower
        if not np.any(rel > 1e-9):
            return None
        _, e = _local_boundary(problem, rel / force_norm(rel), force_norm(rel),
                               tol, s_max)
        return e

    ex = start
    e = on_ray(ex.forces, loose)
    if e is not None and e.norm <= ex.norm:
        ex = e
    x = ex.forces
    radius = 0.25 * force_norm(x)
    for _ in range(max_iterations):
        if ex.constraints is None or radius < tolerance * force_norm(x):
            break
        c = ex.constraints
        jac = _jacobian(problem, ex)
        if jac is None:
            break
        near = c > c.max() - 50.0             # constraints that can become active
        dstep = _qp_step(x, c[near], jac[near], problem.lower, problem.upper, radius)
        if dstep is None:
            break
        y = x + dstep
        if force_norm(y) >= force_norm(x) * (1.0 - 0.5 * tolerance):
            break                             # no descent predicted: a KKT point
        # Upwards at most to the norm of x: beyond, the step could not be kept.
        ey = on_ray(y, loose, s_max=force_norm(x - lower) * 1.5)
        if ey is not None and ey.norm < force_norm(x):
            x, ex = ey.forces, ey
            radius = min(2.0 * radius, force_norm(span))
        else:
            radius *= 0.3
        if history is not None:
            history.append(force_norm(x))
    ep = on_ray(x, tolerance)                 # polish: the boundary on the last ray, to tol.
    if ep is not None and ep.norm <= force_norm(x):
        ex = ep
        if history is not None:
            history.append(ex.norm)
    return ex


def ray_search(problem: ClampProblem, start: np.ndarray | None = None,
               tolerance: float = 2e-3, max_iterations: int = 15,
               coarse: float = 0.05) -> ClampPlan:
    """Minimum-norm stable forces by a boundary search; see the module docstring.

    1. A coarse (``coarse``, 5 %) boundary on rays from the lower-bound corner: the
       nominal forces' direction (``start``: default the config's), each clamp alone and
       every subset of clamps together (two clamps: also 1 : 4 and 4 : 1; more than
       three: the axes and the diagonal only), in units of the bounds' span; the scale
       found is the next ray's guess. A ray whose far end is unstable counts as having no
       stable point (:func:`_boundary`).
    2. From the best, :func:`descend` (SQP on the boundary).
    If no ray reaches a stable point the plan is infeasible (the safeguard then looks
    between the rays).
    """
    n = problem.lower.size
    nominal = np.array([e.force for e in problem.config.clamps]) if start is None else \
        np.asarray(start, dtype=float)
    history: list[float] = []
    lower, span = problem.lower, problem.upper - problem.lower
    best_e, guess = None, None
    levels = (0.0, 0.25, 1.0) if n == 2 else (0.0, 1.0)
    subsets = [np.array(m) for m in itertools.product(levels, repeat=n)
               if max(m) == 1.0] if n <= 3 else \
        [np.eye(n)[j] for j in range(n)] + [np.ones(n)]
    directions = [m * span for m in subsets]
    own = np.maximum(nominal - lower, 0.0)
    if np.any(own > 0) and max(float(np.dot(own, d) / force_norm(own) / force_norm(d))
                               for d in directions) < 0.95:
        directions.insert(0, own)           # the nominal forces, unless close to another
    for candidate in directions:
        if not np.any(candidate > 0):
            continue
        d = candidate / force_norm(candidate)
        s, e = _boundary(problem, d, guess=guess, tolerance=coarse)
        if e is not None:
            guess = s
            if best_e is None or e.norm < best_e.norm:
                best_e = e
        history.append(best_e.norm if best_e is not None
                       else math.nan)       # nothing stable yet (a gap in the plot)
    if best_e is None:
        upper = problem.evaluate(problem.upper)
        note = (f'infeasible: even the upper bounds are unstable ({upper.kind} at '
                f'{upper.limiting})')
        return ClampPlan(problem.load.pass_index, 'ray', upper.forces,
                         upper.norm, False, upper,
                         problem.evaluations, history, note)
    history.append(best_e.norm)
    best = descend(problem, best_e, tolerance, max_iterations, history)
    assert best.feasible                      # every iterate of descend is stable
    return ClampPlan(problem.load.pass_index, 'ray', best.forces,
                     best.norm, True, best, problem.evaluations,
                     history)
