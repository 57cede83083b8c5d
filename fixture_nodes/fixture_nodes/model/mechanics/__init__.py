"""The fixture-workpiece mechanics of thesis Ch. 3: contact frames and [S], Hertz/Mindlin
contacts, the static model, the dynamic model, the stability criteria, and the system that
ties them together."""

from fixture_nodes.model.kinematics import (
    configuration_matrix,
    contact_configuration_matrix,
    contact_frame,
)
from fixture_nodes.model.mechanics.contact import (
    composite_stiffness,
    contact_radius,
    ContactLaw,
    effective_modulus,
    element_stiffness,
    hertz_deformation,
    hertz_stiffness,
    mindlin_stiffness,
    relative_radius,
    tangential_compliance_factor,
    yield_force,
)
from fixture_nodes.model.mechanics.dynamics import (
    accelerometer_acceleration,
    box_inertia,
    generalized_force,
    harmonic_response,
    mass_matrix,
    mass_rate_matrix,
    modal_analysis,
    modal_damping,
    Modes,
    newmark,
    periodic_response,
    Prediction,
    StreamingIntegrator,
    system_stiffness,
)
from fixture_nodes.model.mechanics.stability import (
    CRITERIA,
    LIFTOFF,
    Margins,
    SLIP,
    StabilityCriteria,
    STICK,
)
from fixture_nodes.model.mechanics.statics import (
    complementary_energy,
    ENERGY_SCALE,
    FORCE_SCALE,
    RESIDUAL_TOLERANCE,
    solve_static,
    solve_static_kkt,
    STATIC_VARIANTS,
    StaticModelError,
    StaticProblem,
    StaticSolution,
)
from fixture_nodes.model.mechanics.system import (
    FixtureModel,
    harmonic_sweep,
    MassState,
    OperationResult,
    simulate_operation,
)

__all__ = [
    'accelerometer_acceleration', 'box_inertia', 'complementary_energy', 'composite_stiffness',
    'configuration_matrix', 'contact_configuration_matrix', 'contact_frame', 'contact_radius',
    'ContactLaw', 'CRITERIA', 'effective_modulus', 'element_stiffness', 'ENERGY_SCALE',
    'FixtureModel', 'FORCE_SCALE', 'generalized_force', 'harmonic_response', 'harmonic_sweep',
    'hertz_deformation', 'hertz_stiffness', 'LIFTOFF', 'Margins', 'mass_matrix',
    'mass_rate_matrix', 'MassState', 'mindlin_stiffness', 'modal_analysis', 'modal_damping',
    'Modes', 'newmark', 'OperationResult', 'periodic_response', 'Prediction',
    'relative_radius',
    'RESIDUAL_TOLERANCE', 'simulate_operation', 'SLIP', 'solve_static', 'solve_static_kkt',
    'StabilityCriteria', 'STATIC_VARIANTS', 'StaticModelError', 'StaticProblem',
    'StaticSolution', 'STICK',
    'StreamingIntegrator',
    'system_stiffness', 'tangential_compliance_factor', 'yield_force',
]
