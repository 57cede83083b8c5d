"""Workpiece structural compliance at the contacts by FE (thesis Section 5.4, MRE5): the
options, meshes, the FE unit-load solves, and levels along a tool path."""

from fixture_nodes.model.compliance.fe import (
    Compliance,
    restrained_stiffness,
)
from fixture_nodes.model.compliance.levels import (
    compliance_for_path,
    compliance_schedule,
    ComplianceSchedule,
    initial_compliance,
    level_rows,
    workpiece_compliance,
)
from fixture_nodes.model.compliance.mesh import (
    delaunay_flips,
    initial_mesh,
    MAX_VOLUME_ERROR,
    points_inside,
    refine_surface,
    remaining_mesh,
    size_field,
    TetMesh,
    tetra_mesh,
)
from fixture_nodes.model.compliance.options import (
    CACHE_VERSION,
    Cancelled,
    ComplianceError,
    FEOptions,
    geometry_key,
)

__all__ = [
    'CACHE_VERSION', 'Cancelled', 'Compliance', 'compliance_for_path', 'compliance_schedule',
    'ComplianceError', 'ComplianceSchedule', 'delaunay_flips', 'FEOptions', 'geometry_key',
    'initial_compliance', 'initial_mesh', 'level_rows', 'MAX_VOLUME_ERROR', 'points_inside',
    'refine_surface', 'remaining_mesh', 'restrained_stiffness', 'size_field', 'TetMesh',
    'tetra_mesh', 'workpiece_compliance',
]
