"""Clamp force planning (thesis Ch. 7): the problem of one pass, PSO and the ray-boundary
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
    'ClampPlan', 'ClampProblem', 'Evaluation', 'ForceSegmentCollector', 'LIFTOFF_SCALE',
    'MIN_SEGMENT_SAMPLES', 'optimize_clamps', 'particle_swarm', 'pass_load', 'PassEvents',
    'PassLoad', 'PassTracker', 'ray_search', 'RecordedForce', 'SEGMENT_TEETH', 'SLIP_SCALE',
    'STEADY_FRACTION', 'TRACK_DISTANCE',
]
