"""Particle swarm optimisation of the clamp forces (thesis Section 7.3, Table 7.4)."""

from __future__ import annotations

import numpy as np

from fixture_nodes.model.clamping.problem import ClampPlan, ClampProblem


def particle_swarm(problem: ClampProblem, seed: int = 0, particles: int = 30,
                   iterations: int = 50, patience: int = 8, w=(0.9, 0.4), c1: float = 1.0,
                   c2: float = 1.0, tolerance: float = 1e-3) -> ClampPlan:
    """The thesis's PSO (Section 7.3, Table 7.4 defaults)."""
    rng = np.random.default_rng(seed)
    lo, hi = problem.lower, problem.upper
    x = lo + rng.random((particles, lo.size)) * (hi - lo)
    v = np.zeros_like(x)
    f = np.array([problem.penalised(p) for p in x])
    pbest, pbest_f = x.copy(), f.copy()
    g = int(np.argmin(f))
    history = [float(pbest_f[g])]
    stale = 0
    for it in range(iterations):
        inertia = w[0] + (w[1] - w[0]) * it / max(iterations - 1, 1)
        r1, r2 = rng.random(x.shape), rng.random(x.shape)
        v = inertia * v + c1 * r1 * (pbest - x) + c2 * r2 * (pbest[g] - x)
        v = np.clip(v, -(hi - lo), hi - lo)
        x = np.clip(x + v, lo, hi)
        f = np.array([problem.penalised(p) for p in x])
        better = f < pbest_f
        pbest[better], pbest_f[better] = x[better], f[better]
        new_g = int(np.argmin(pbest_f))
        improvement = history[-1] - pbest_f[new_g]
        g = new_g
        history.append(float(pbest_f[g]))
        stale = stale + 1 if improvement <= tolerance * history[-1] else 0
        if stale >= patience:
            break
    best = problem.evaluate(pbest[g])
    return ClampPlan(problem.load.pass_index, 'pso', best.forces, best.norm,
                     best.feasible, best, problem.evaluations, history)
