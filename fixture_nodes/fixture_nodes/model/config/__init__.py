"""The fixture configuration: schema (typed, frozen objects) and loader (YAML, validated)."""

from fixture_nodes.model.config.load import (
    load_config,
    parse_config,
)
from fixture_nodes.model.config.schema import (
    BoxShape,
    ConfigError,
    CRITERIA,
    Element,
    ElementBody,
    ElementType,
    FixtureConfig,
    Material,
    MAX_BYTES,
    MAX_DEPTH,
    MAX_ELEMENTS,
    MeshShape,
    MILLING_MODES,
    ModelOptions,
    NORMAL_TOLERANCE,
    Operation,
    Range,
    RANGES,
    ROLES,
    SensorMount,
    STATIC_VARIANTS,
    SURFACE_TOLERANCE,
    Tool,
    UNIT_TOLERANCE,
    Workpiece,
)

__all__ = [
    'BoxShape', 'ConfigError', 'CRITERIA', 'Element', 'ElementBody', 'ElementType',
    'FixtureConfig', 'load_config', 'Material', 'MAX_BYTES', 'MAX_DEPTH', 'MAX_ELEMENTS',
    'MeshShape', 'MILLING_MODES', 'ModelOptions', 'NORMAL_TOLERANCE', 'Operation',
    'parse_config', 'Range', 'RANGES', 'ROLES', 'SensorMount', 'STATIC_VARIANTS',
    'SURFACE_TOLERANCE', 'Tool', 'UNIT_TOLERANCE', 'Workpiece',
]
