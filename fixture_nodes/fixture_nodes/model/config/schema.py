"""The fixture configuration as typed, frozen objects (the contract's schema plus the
optional ``operation`` and ``model`` sections). SI units throughout."""

from __future__ import annotations

import dataclasses
import functools
import math
import pathlib
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from fixture_nodes.model.kinematics import configuration_matrix

ROLES = ('locator', 'clamp')


MILLING_MODES = ('up', 'down')


# An element counts as on the surface within this distance [m] (table values are in mm).
SURFACE_TOLERANCE = 1.0e-5


# Largest angle [rad] between a given normal and the surface's inward normal.
NORMAL_TOLERANCE = math.radians(1.0)


UNIT_TOLERANCE = 1.0e-6


class ConfigError(ValueError):
    """An invalid fixture configuration; the message names the key and the reason."""


@dataclasses.dataclass(frozen=True)
class Range:
    """The admissible values of a physical quantity: finite, within [low, high] (``low``
    excluded when ``low_open``), in SI ``unit``. The ranges are wide (no real fixture is
    near their ends); they refuse what no model here can compute with (1e300 kg/m^3)."""

    low: float
    high: float
    unit: str = ''
    low_open: bool = False

    def problem(self, value: float) -> str | None:
        """Why ``value`` is not admissible (one phrase), or None."""
        unit = f' {self.unit}' if self.unit else ''
        if not math.isfinite(value):
            return f'not a finite number ({value})'
        if value < self.low or (self.low_open and value == self.low):
            return f'must be {">" if self.low_open else ">="} {self.low:g}{unit}, got {value:g}'
        if value > self.high:
            return f'must be <= {self.high:g}{unit}, got {value:g}'
        return None


# The one table of admissible values, used by the config loader and by the command line's
# options (cli/options.py), so that both refuse the same values.
RANGES: dict[str, Range] = {
    'youngs_modulus': Range(0.0, 1.0e13, 'Pa', low_open=True),      # diamond: 1.2e12
    'poisson_ratio': Range(-1.0, 0.5),
    'density': Range(0.0, 1.0e5, 'kg/m^3', low_open=True),          # osmium: 2.26e4
    'yield_strength': Range(0.0, 1.0e11, 'Pa', low_open=True),
    'length': Range(0.0, 100.0, 'm', low_open=True),                 # sizes, radii, depths
    'surface_radius': Range(0.0, 1.0e6, 'm', low_open=True),
    'coordinate': Range(-100.0, 100.0, 'm'),                         # positions [m]
    'gravity': Range(-1000.0, 1000.0, 'm/s^2'),
    'friction': Range(0.0, 10.0, low_open=True),                     # mu_s
    'force': Range(0.0, 1.0e7, 'N'),                                 # clamp forces
    'spindle_speed': Range(0.0, 1.0e4, 'rad/s', low_open=True),      # 95,000 rev/min
    'feed_per_tooth': Range(0.0, 0.01, 'm', low_open=True),
    'damping_ratio': Range(0.0, 1.0),
    'helix_angle': Range(0.0, math.pi / 2.0, 'rad'),
}


# Largest nesting of lists and mappings in a config file, most elements (the static model's
# cost grows faster than the square of the contacts: 64 take 4 s, 128 22 s, 2,000 hours;
# the thesis's fixtures have 8-10) and largest file.
MAX_DEPTH = 32
MAX_ELEMENTS = 64
MAX_BYTES = 16 * 2 ** 20


@dataclasses.dataclass(frozen=True)
class Material:
    name: str
    youngs_modulus: float            # [Pa]
    poisson_ratio: float             # [1]
    density: float | None = None     # [kg/m^3]
    yield_strength: float | None = None  # [Pa]

    @property
    def shear_modulus(self) -> float:
        """G = E / (2 (1 + nu)) [Pa]."""
        return self.youngs_modulus / (2.0 * (1.0 + self.poisson_ratio))


@dataclasses.dataclass(frozen=True)
class ElementBody:
    shape: str                       # 'cylinder'
    diameter: float                  # [m]
    length: float                    # [m]


@dataclasses.dataclass(frozen=True)
class ElementType:
    name: str
    material: Material
    tip_radius: float                # [m] spherical tip
    body: ElementBody


@dataclasses.dataclass(frozen=True)
class Element:
    """One locator or clamp; ``index`` is its 0-based contact index (config order)."""

    index: int
    name: str
    role: str
    type: ElementType
    position: np.ndarray             # [m] contact point, fixture frame
    normal: np.ndarray               # inward unit normal of the workpiece (z_i)
    surface_radius: float = math.inf  # [m] workpiece surface radius at the contact
    force: float | None = None       # [N] nominal clamp force (clamps only)
    force_range: tuple[float, float] | None = None  # [N] (min, rated max) (clamps only)

    @property
    def is_clamp(self) -> bool:
        return self.role == 'clamp'


@dataclasses.dataclass(frozen=True)
class BoxShape:
    size: np.ndarray                 # [m] edge lengths along fixture x, y, z
    center: np.ndarray               # [m]

    @property
    def volume(self) -> float:
        return float(np.prod(self.size))

    def surface_check(self, point: np.ndarray) -> tuple[float, list[np.ndarray]]:
        """Distance [m] from ``point`` to the box surface and the inward normals there."""
        local = np.asarray(point, dtype=float) - self.center
        half = self.size / 2.0
        outside = np.maximum(np.abs(local) - half, 0.0)
        if np.any(outside > 0):
            distance = float(np.linalg.norm(outside))
        else:
            distance = float(np.min(half - np.abs(local)))
        normals = []
        for axis in range(3):
            if abs(abs(local[axis]) - half[axis]) <= SURFACE_TOLERANCE:
                n = np.zeros(3)
                n[axis] = -math.copysign(1.0, local[axis])
                normals.append(n)
        return distance, normals


@dataclasses.dataclass(frozen=True)
class MeshShape:
    path: pathlib.Path
    mesh: Any = dataclasses.field(repr=False, compare=False)   # trimesh.Trimesh

    @property
    def volume(self) -> float:
        return float(self.mesh.volume)

    def surface_check(self, point: np.ndarray) -> tuple[float, list[np.ndarray]]:
        from trimesh.proximity import closest_point
        _, distance, face = closest_point(self.mesh, np.asarray([point], dtype=float))
        return float(distance[0]), [-np.asarray(self.mesh.face_normals[face[0]])]


@dataclasses.dataclass(frozen=True)
class Workpiece:
    material: Material
    shape: BoxShape | MeshShape

    @property
    def volume(self) -> float:
        """[m^3]"""
        return self.shape.volume

    @property
    def mass(self) -> float:
        """[kg]"""
        assert self.material.density is not None   # load_config: the workpiece has one
        return float(self.material.density) * self.volume


@dataclasses.dataclass(frozen=True)
class SensorMount:
    frame_id: str
    rotation_rpy: np.ndarray         # [rad] roll, pitch, yaw of the sensor frame in fixture
    position: np.ndarray | None = None  # [m] mounting point (accelerometer)

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """3x3 rotation taking sensor-frame vectors to the fixture frame (REP 103 RPY)."""
        return Rotation.from_euler('xyz', self.rotation_rpy).as_matrix()


@dataclasses.dataclass(frozen=True)
class Tool:
    id: str
    diameter: float                  # [m]
    flute_length: float              # [m]
    corner_radius: float             # [m] 0 flat, diameter/2 ball
    flutes: int
    helix_angle: float               # [rad]


@dataclasses.dataclass(frozen=True)
class Operation:
    tool: Tool | None = None
    spindle_speed: float | None = None       # [rad/s]
    feed_per_tooth: float | None = None      # [m]
    radial_depth: float | None = None        # [m]
    axial_depth: float | None = None         # [m]
    milling_mode: str | None = None          # 'up' or 'down'
    feed_direction: np.ndarray | None = None  # unit vector, fixture frame
    passes: int | None = None
    machining_point: np.ndarray | None = None   # [m] point M of the first pass (Fig. 3.5)
    material_preset: str | None = None          # cutting coefficient preset (milling.PRESETS)
    work_offset: np.ndarray | None = None       # [m] G54 program zero in the fixture frame
    clamp_forces_by_pass: dict[int, tuple[float, ...]] = dataclasses.field(default_factory=dict)


# Forms of the stability criteria (3.1) (mechanics.stability) and readings of the static
# model (3.19) (mechanics.statics); the config's vocabulary, defined here so that the
# config stays below the mechanics in the package graph.
CRITERIA = ('thesis', 'force', 'hertz')
STATIC_VARIANTS = ('optimum', 'clamp-loads', 'frictionless')


@dataclasses.dataclass(frozen=True)
class ModelOptions:
    """Choices of the physics model (optional ``model`` section of the config)."""

    # Enforce eq. 3.18 in the static model. Off by default: as printed (P <= S_y pi a^2) it
    # allows ~250 N per contact with the thesis's tips, whose own clamp forces give mean
    # contact pressures of 2.8-3.2 S_y, so the thesis cannot have enforced it.
    yield_limit: bool = False
    criterion: str = 'thesis'        # stability criterion form: 'thesis' (3.1), 'force', 'hertz'
    damping_ratio: float = 0.0       # modal damping ratio zeta (the thesis neglects damping)
    # Reading of the static model (3.19): 'optimum' (exact minimum of the complementary
    # energy), 'clamp-loads' (clamps as known normal loads, no tangential force at the
    # clamps) or 'frictionless' (no tangential preload anywhere); docs/mechanics.md.
    static: str = 'optimum'


@dataclasses.dataclass(frozen=True)
class FixtureConfig:
    name: str
    description: str
    gravity: np.ndarray              # [m/s^2]
    materials: dict[str, Material]
    workpiece: Workpiece
    friction_static: float           # mu_s
    element_types: dict[str, ElementType]
    elements: tuple[Element, ...]
    sensors: dict[str, SensorMount]
    operation: Operation | None = None
    model: ModelOptions = ModelOptions()
    source: pathlib.Path | None = None

    @property
    def locators(self) -> tuple[Element, ...]:
        return tuple(e for e in self.elements if e.role == 'locator')

    @property
    def clamps(self) -> tuple[Element, ...]:
        return tuple(e for e in self.elements if e.role == 'clamp')

    @property
    def positions(self) -> np.ndarray:
        """(L+C) x 3 contact points [m]."""
        return np.array([e.position for e in self.elements])

    @property
    def normals(self) -> np.ndarray:
        """(L+C) x 3 inward normals."""
        return np.array([e.normal for e in self.elements])

    def with_model(self, **changes) -> FixtureConfig:
        """This config with ``model`` options changed, e.g. ``with_model(static=...)``."""
        return dataclasses.replace(self, model=dataclasses.replace(self.model, **changes))

    def configuration_matrix(self, center_of_mass: np.ndarray | None = None) -> np.ndarray:
        """[S] (eq. 3.21) about ``center_of_mass`` [m] (default: the initial CG)."""
        cg = self.workpiece_center_of_mass() if center_of_mass is None else center_of_mass
        return configuration_matrix(self.positions, self.normals, cg)

    def workpiece_center_of_mass(self) -> np.ndarray:
        """CG of the initial (homogeneous) workpiece [m]."""
        shape = self.workpiece.shape
        if isinstance(shape, BoxShape):
            return shape.center.copy()
        return np.asarray(shape.mesh.center_mass, dtype=float)
