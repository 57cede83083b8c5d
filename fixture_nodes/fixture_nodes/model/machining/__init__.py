"""Machining: the milling force model, cutting-coefficient identification, the machining
point, tool paths (thesis generators and NC programs with their tool tables), the solids and
the material-removal schedule, fixture collisions and tool tracking."""

from fixture_nodes.model.machining.coefficient_fit import (
    CoefficientFit,
    estimate_tooth_shift,
    fit_coefficients,
    fit_measured_forces,
    ForceSegment,
    steady_cut,
)
from fixture_nodes.model.machining.collisions import (
    check_fixture_collisions,
    element_solids,
)
from fixture_nodes.model.machining.gcode import (
    ARC_RADIUS_TOLERANCE,
    assign_passes,
    CHORD_TOLERANCE,
    GCodeError,
    parse_program,
    PassCut,
    Program,
    PROGRAM_SUFFIXES,
    read_program,
    resolve_work_offset,
)
from fixture_nodes.model.machining.geometry import (
    build_schedule,
    cache_path,
    cache_root,
    CACHE_VERSION,
    cached_schedule,
    FIELDS,
    InProcessWorkpiece,
    Schedule,
)
from fixture_nodes.model.machining.machining_point import (
    MachiningPointTrack,
)
from fixture_nodes.model.machining.milling import (
    CuttingCoefficients,
    milling_forces,
    MillingCondition,
    PRESETS,
)
from fixture_nodes.model.machining.solids import (
    EMPTY_VOLUME,
    GeometryError,
    initial_solid,
    Moments,
    principal_axes,
    to_trimesh,
    tool_points,
    tool_sweep,
)
from fixture_nodes.model.machining.toolpath import (
    CLEARANCE,
    pocketing,
    RAPID_RATE,
    slot_milling,
    step_milling,
    ToolPath,
)
from fixture_nodes.model.machining.tooltable import (
    load_tool_table,
    parse_tool_table,
    ToolTable,
    ToolTableError,
)
from fixture_nodes.model.machining.tracking import (
    ScheduleTracker,
)

__all__ = [
    'ARC_RADIUS_TOLERANCE', 'assign_passes', 'build_schedule', 'cache_path', 'cache_root',
    'CACHE_VERSION', 'cached_schedule', 'check_fixture_collisions', 'CHORD_TOLERANCE',
    'CLEARANCE', 'CoefficientFit', 'CuttingCoefficients', 'element_solids', 'EMPTY_VOLUME',
    'estimate_tooth_shift', 'FIELDS', 'fit_coefficients', 'fit_measured_forces', 'ForceSegment',
    'GCodeError', 'GeometryError', 'initial_solid', 'InProcessWorkpiece', 'load_tool_table',
    'MachiningPointTrack', 'milling_forces', 'MillingCondition', 'Moments', 'parse_program',
    'parse_tool_table', 'PassCut', 'pocketing', 'PRESETS', 'principal_axes', 'Program',
    'PROGRAM_SUFFIXES', 'RAPID_RATE', 'read_program', 'resolve_work_offset', 'Schedule',
    'ScheduleTracker', 'slot_milling', 'steady_cut', 'step_milling', 'to_trimesh', 'tool_points',
    'tool_sweep', 'ToolPath', 'ToolTable', 'ToolTableError',
]
