"""Solids of the geometric model (manifold3d): the workpiece, the tool and its swept volume,
and their mass moments (thesis Section 3.5)."""

from __future__ import annotations

import dataclasses
import math

import manifold3d as m3
import numpy as np
from scipy.spatial.transform import Rotation
import trimesh

from fixture_nodes.model.config import BoxShape, FixtureConfig, Tool

EMPTY_VOLUME = 1e-15        # [m^3] below this a boolean result counts as empty


class GeometryError(ValueError):
    """A tool path that cannot be cut as given (e.g. it would hit a fixture element)."""


def _circle_count(radius: float, tolerance: float) -> int:
    if radius <= 0:
        return 4
    n = math.pi / math.acos(max(-1.0, 1.0 - tolerance / radius))
    return max(8, 4 * int(math.ceil(n / 4)))


def tool_points(tool: Tool, facet_tolerance: float = 5e-5) -> np.ndarray:
    """Points whose convex hull is the tool body [m], tip (bottom centre) at the origin,
    axis +Z, up to the flute length."""
    r, rc, length = tool.diameter / 2, min(tool.corner_radius, tool.diameter / 2), \
        tool.flute_length
    n = _circle_count(r, facet_tolerance)
    ang = 2 * np.pi * np.arange(n) / n
    ring = np.column_stack((np.cos(ang), np.sin(ang), np.zeros(n)))
    pts = [ring * [r, r, 0] + [0, 0, length]]
    if rc <= 0:
        pts.append(ring * [r, r, 0])
    else:
        # Corner (torus) section: rings at heights rc (1 - cos t), radius r - rc + rc sin t.
        m = max(2, _circle_count(rc, facet_tolerance) // 4)
        for t in np.linspace(0, np.pi / 2, m + 1):
            rad = r - rc + rc * math.sin(t)
            pts.append(ring * [rad, rad, 0] + [0, 0, rc * (1 - math.cos(t))])
        if r - rc <= 1e-12:
            pts.append(np.zeros((1, 3)))
    return np.vstack(pts)


def tool_sweep(points: np.ndarray, start: np.ndarray, end: np.ndarray) -> m3.Manifold:
    """Swept volume of the (convex) tool moving from ``start`` to ``end`` (tip positions)."""
    return m3.Manifold.hull_points(np.vstack((points + start, points + end)))


def initial_solid(config: FixtureConfig) -> m3.Manifold:
    shape = config.workpiece.shape
    if isinstance(shape, BoxShape):
        return m3.Manifold.cube(shape.size.tolist(), True).translate(shape.center.tolist())
    mesh = shape.mesh
    return m3.Manifold(m3.Mesh(np.asarray(mesh.vertices, dtype=np.float32),
                               np.asarray(mesh.faces, dtype=np.uint32)))


def to_trimesh(solid: m3.Manifold) -> trimesh.Trimesh:
    mesh = solid.to_mesh64()
    return trimesh.Trimesh(np.asarray(mesh.vert_properties)[:, :3],
                           np.asarray(mesh.tri_verts), process=False)


@dataclasses.dataclass(frozen=True)
class Moments:
    """Additive mass moments of a homogeneous solid: volume [m^3], first moment [m^4] and
    inertia tensor about the fixture origin per unit density [m^5]."""

    volume: float
    first: np.ndarray
    inertia_origin: np.ndarray

    @classmethod
    def of(cls, solid: m3.Manifold) -> Moments:
        if solid.is_empty():
            return cls(0.0, np.zeros(3), np.zeros((3, 3)))
        mesh = to_trimesh(solid)
        props = trimesh.triangles.mass_properties(mesh.triangles, density=1.0,
                                                  skip_inertia=False)
        v = float(props['volume'])
        c = np.asarray(props['center_mass'], dtype=float)
        i_cm = np.asarray(props['inertia'], dtype=float)
        return cls(v, v * c, i_cm + v * (np.dot(c, c) * np.eye(3) - np.outer(c, c)))

    def __sub__(self, other: Moments) -> Moments:
        return Moments(self.volume - other.volume, self.first - other.first,
                       self.inertia_origin - other.inertia_origin)

    @property
    def center(self) -> np.ndarray:
        return self.first / self.volume

    def inertia_about_center(self, density: float) -> np.ndarray:
        """[kg m^2] about the CG, fixture axes."""
        c = self.center
        i = self.inertia_origin - self.volume * (np.dot(c, c) * np.eye(3) - np.outer(c, c))
        return density * 0.5 * (i + i.T)


def principal_axes(inertia: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Principal moments (ascending) and the quaternion (x, y, z, w) of the rotation from
    fixture axes to principal axes (columns of the rotation = principal directions).
    Works on one (3, 3) tensor or a stack (n, 3, 3)."""
    values, vectors = np.linalg.eigh(inertia)
    vectors = np.array(vectors)
    # Deterministic signs: the largest component of each axis positive, right-handed.
    idx = np.argmax(np.abs(vectors), axis=-2)[..., None, :]
    sign = np.sign(np.take_along_axis(vectors, idx, axis=-2))
    vectors = vectors * np.where(sign == 0, 1.0, sign)
    flip = np.linalg.det(vectors) < 0
    vectors[..., 2] *= np.where(flip, -1.0, 1.0)[..., None]
    return values, Rotation.from_matrix(vectors).as_quat()


def _overlaps(box, a: np.ndarray, b: np.ndarray, reach: float) -> bool:
    lo, hi = box
    return bool(np.all(np.minimum(a, b) - reach <= hi) and np.all(np.maximum(a, b) + reach >= lo))


def _bounds(solid: m3.Manifold) -> tuple[np.ndarray, np.ndarray]:
    box = np.asarray(solid.bounding_box(), dtype=float)
    return box[:3], box[3:]
