"""The model library: the physics of H. Deng's 2006 thesis in pure Python (numpy, scipy,
trimesh, manifold3d, scikit-fem); it never imports rclpy and works from a notebook.

Subpackages, one concept each: :mod:`~fixture_nodes.model.config` (the fixture
configuration), :mod:`~fixture_nodes.model.mechanics` (Ch. 3: contacts, statics, dynamics,
stability criteria), :mod:`~fixture_nodes.model.machining` (milling forces, tool paths,
material removal), :mod:`~fixture_nodes.model.compliance` (FE workpiece compliance, Sec. 5.4),
:mod:`~fixture_nodes.model.clamping` (clamp planning, Ch. 7),
:mod:`~fixture_nodes.model.studies` (Ch. 6 studies); modules
:mod:`~fixture_nodes.model.mre` (MRE0..MRE5, Sec. 5.5) and
:mod:`~fixture_nodes.model.truth` (the nonlinear truth model of the synthetic bags).

The names below are the curated entry points::

    from fixture_nodes.model import load_config, FixtureModel, MillingCondition
    model = FixtureModel(load_config('deng2006_ch3.yaml'))
"""

from fixture_nodes.model.config import ConfigError, FixtureConfig, load_config, parse_config
from fixture_nodes.model.kinematics import configuration_matrix, contact_frame
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition, PRESETS
from fixture_nodes.model.machining.toolpath import ToolPath
from fixture_nodes.model.mechanics.stability import LIFTOFF, Margins, SLIP, STICK
from fixture_nodes.model.mechanics.statics import solve_static, StaticModelError, StaticSolution
from fixture_nodes.model.mechanics.system import (
    FixtureModel,
    harmonic_sweep,
    MassState,
    simulate_operation,
)

__all__ = [
    'ConfigError', 'configuration_matrix', 'contact_frame', 'FixtureConfig', 'FixtureModel',
    'harmonic_sweep', 'LIFTOFF', 'load_config', 'Margins', 'MassState', 'milling_forces',
    'MillingCondition', 'parse_config', 'PRESETS', 'simulate_operation', 'SLIP',
    'solve_static', 'StaticModelError', 'StaticSolution', 'STICK', 'ToolPath',
]
