"""What an FE compliance computation depends on: its options, the hash that keys its cache,
and its errors."""

from __future__ import annotations

import dataclasses
import hashlib
import math

import numpy as np

from fixture_nodes.model.config.schema import FixtureConfig


class ComplianceError(ValueError):
    """The FE compliance cannot be computed (no mesh, an unrestrained part, ...)."""


class Cancelled(Exception):
    """A compliance schedule given up because its ``cancel`` callback said so."""


@dataclasses.dataclass(frozen=True)
class FEOptions:
    """Mesh and discretisation of the FE compliance.

    ``mesh_size`` [m]: largest element size (default: an eighth of the part's smallest
    bounding-box edge); ``refine_size`` [m]: element size on the contact patches (default:
    a quarter of the patch radius); ``patch_radius`` [m]: radius of a contact's load/support patch;
    ``order``: 1 (linear) or 2 (quadratic) tetrahedra.
    """

    mesh_size: float | None = None
    refine_size: float | None = None
    patch_radius: float = 0.005
    order: int = 1

    def __post_init__(self):
        for name in ('mesh_size', 'refine_size'):
            value = getattr(self, name)
            if value is not None and not (math.isfinite(value) and value > 0):
                raise ComplianceError(f'FE option {name} must be > 0 [m], got {value}')
        if not (math.isfinite(self.patch_radius) and self.patch_radius > 0):
            raise ComplianceError(f'FE option patch_radius must be > 0 [m], '
                                  f'got {self.patch_radius}')
        if self.order not in (1, 2):
            raise ComplianceError(f'FE option order must be 1 or 2, got {self.order}')

CACHE_VERSION = 2          # 2: element deletion on the uncut mesh

def geometry_key(vertices: np.ndarray, faces: np.ndarray, config: FixtureConfig,
                 options: FEOptions) -> str:
    """Hash of everything the FE result depends on: the surface (to 1 nm), the material,
    the contacts and the options."""
    h = hashlib.sha256()
    h.update(np.round(np.asarray(vertices, dtype=float), 9).tobytes())
    h.update(np.asarray(faces, dtype=np.int64).tobytes())
    mat = config.workpiece.material
    h.update(repr((CACHE_VERSION, mat.youngs_modulus, mat.poisson_ratio,
                   dataclasses.astuple(options))).encode())
    h.update(config.positions.tobytes() + config.normals.tobytes())
    return h.hexdigest()[:24]
