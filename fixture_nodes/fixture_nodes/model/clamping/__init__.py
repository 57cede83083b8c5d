"""Clamp force planning (thesis Ch. 7): the problem of one pass, PSO and the ray-boundary
search."""

from fixture_nodes.model.clamping.plan import (
    optimize_clamps,
)
from fixture_nodes.model.clamping.problem import (
    ClampPlan,
    ClampProblem,
    Evaluation,
    LIFTOFF_SCALE,
    pass_load,
    PassLoad,
    RecordedForce,
    SLIP_SCALE,
)
from fixture_nodes.model.clamping.pso import (
    particle_swarm,
)
from fixture_nodes.model.clamping.ray import (
    ray_search,
)

__all__ = [
    'ClampPlan', 'ClampProblem', 'Evaluation', 'LIFTOFF_SCALE', 'optimize_clamps',
    'particle_swarm', 'pass_load', 'PassLoad', 'ray_search', 'RecordedForce', 'SLIP_SCALE',
]
