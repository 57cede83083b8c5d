"""Clamp force planning (thesis Ch. 7): the problem of one pass, PSO, the ray-boundary
search, and the passes of dynamic clamping (which pass is cut, its measured forces)."""

from fixture_nodes.model.clamping.passes import (
    ForceSegmentCollector,
    MIN_SEGMENT_SAMPLES,
    PassEvents,
    PassTracker,
    SEGMENT_TEETH,
    STEADY_FRACTION,
    TRACK_DISTANCE,
)
from fixture_nodes.model.clamping.plan import (
    optimize_clamps,
    SAFEGUARD_POINTS,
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
from fixture_nodes.model.clamping.safeguard import (
    best_stable,
    GridSearch,
    refine_grid,
)

__all__ = [
    'best_stable', 'ClampPlan', 'ClampProblem', 'Evaluation', 'ForceSegmentCollector',
    'GridSearch', 'LIFTOFF_SCALE', 'MIN_SEGMENT_SAMPLES', 'optimize_clamps', 'particle_swarm',
    'pass_load', 'PassEvents', 'PassLoad', 'PassTracker', 'ray_search', 'RecordedForce',
    'refine_grid', 'SAFEGUARD_POINTS', 'SEGMENT_TEETH', 'SLIP_SCALE', 'STEADY_FRACTION',
    'TRACK_DISTANCE',
]
