"""Workpiece structural compliance at the contacts by finite elements (thesis Section 5.4).

The thesis procedure, steps 1-6: mesh the current workpiece with the contacts as
keypoints; fix all contacts but one; apply a unit load at the free one in x, y and z of
its contact frame; the local stiffness is k_w = 1 / displacement; repeat for every contact.
The three springs per contact go in series with the element and contact springs (3.27).

Libraries: gmsh (PyPI wheel) meshes the manifold3d solid with linear or quadratic
tetrahedra, refined around the contacts by a size field; scikit-fem assembles linear
isotropic elasticity; scipy's SuperLU solves each restrained system.

One deliberate difference from a literal point load: in 3-D elasticity the displacement
under a point load is infinite, so a "keypoint" result depends on the mesh. Here each
contact is a patch of radius ``patch_radius`` on the face the contact lies on: the unit
load is a uniform traction over the patch, the fixed contacts are fixed over their
patches, and the displacement is the patch's mean displacement along the load (the work
conjugate of the traction). The local half-space deformation within a few contact radii
is what Hertz (3.28) already counts, so a patch a few contact radii wide measures the
structural part the thesis adds. The result converges with mesh refinement."""

from __future__ import annotations

from collections.abc import Sequence
import dataclasses
import os
from typing import Literal

import numpy as np

from fixture_nodes.model.compliance.fe import Compliance, restrained_stiffness
from fixture_nodes.model.compliance.mesh import initial_mesh, MAX_VOLUME_ERROR, remaining_mesh
from fixture_nodes.model.compliance.options import (
    CACHE_VERSION,
    Cancelled,
    ComplianceError,
    FEOptions,
    geometry_key,
)
from fixture_nodes.model.config import FixtureConfig

_MEMORY: dict[str, Compliance] = {}


_MEMORY_LIMIT = 64



def workpiece_compliance(config: FixtureConfig, solid, options: FEOptions | None = None,
                         cache_dir: str | os.PathLike | Literal[False] | None = None
                         ) -> Compliance:
    """k_w [N/m] of every contact of ``config`` on the workpiece ``solid`` (a manifold3d
    Manifold: the current, partly cut workpiece), thesis Section 5.4.

    Results are cached by geometry hash in memory and on disk (``cache_dir``, default
    ``$FIXTURE_CELL_CACHE`` or ``~/.cache/fixture-cell``); ``cache_dir=False`` skips the
    disk.
    """
    from fixture_nodes.model.machining.geometry import cache_root
    options = options or FEOptions()
    mesh = solid.to_mesh64()
    vertices = np.ascontiguousarray(np.asarray(mesh.vert_properties, dtype=float)[:, :3])
    faces = np.asarray(mesh.tri_verts, dtype=np.int64)
    if len(faces) == 0:
        raise ComplianceError('the workpiece solid is empty')
    key = geometry_key(vertices, faces, config, options)
    if key in _MEMORY:
        return _MEMORY[key]
    file = None if cache_dir is False else cache_root(cache_dir) / f'compliance-{key}.npz'
    if file is not None and file.is_file():
        try:
            with np.load(file) as data:
                if int(data['version']) == CACHE_VERSION:
                    result = Compliance(np.array(data['stiffness']), int(data['nodes']),
                                        int(data['elements']), float(data['mesh_volume']),
                                        float(data['residual']), key)
                    _remember(result)
                    return result
        except (OSError, ValueError, KeyError):
            pass                                   # unreadable: recompute and overwrite
    from fixture_nodes.model.machining.solids import initial_solid
    tets = remaining_mesh(initial_mesh(config, options), solid, initial_solid(config))
    volume = float(solid.volume())
    if abs(tets.volume - volume) > MAX_VOLUME_ERROR * volume:
        raise ComplianceError(f'the FE mesh volume {tets.volume * 1e6:.3f} cm^3 differs from '
                              f'the solid volume {volume * 1e6:.3f} cm^3 by more than '
                              f'{MAX_VOLUME_ERROR:.0%}: make fe mesh_size smaller')
    k_w, residual = restrained_stiffness(tets, config.workpiece.material, config.positions,
                                         config.normals, options.patch_radius, options.order,
                                         [e.name for e in config.elements])
    result = Compliance(k_w, len(tets.points), len(tets.tets), tets.volume, residual, key)
    _remember(result)
    if file is not None:
        file.parent.mkdir(parents=True, exist_ok=True)
        tmp = file.with_suffix(f'.{os.getpid()}.tmp.npz')    # one per process
        np.savez(tmp, version=CACHE_VERSION, stiffness=k_w, nodes=result.nodes,
                 elements=result.elements, mesh_volume=result.mesh_volume,
                 residual=residual)
        os.replace(tmp, file)
    return result


def _remember(result: Compliance) -> None:
    if len(_MEMORY) >= _MEMORY_LIMIT:
        _MEMORY.pop(next(iter(_MEMORY)))
    _MEMORY[result.key] = result


def level_rows(schedule, every_passes: int | None = None,
               removed_fraction_step: float | None = None) -> list[int]:
    """Schedule rows at which the compliance is recomputed: row 0 (uncut), then the end of
    every ``every_passes``-th pass, or the first row past each multiple of
    ``removed_fraction_step`` of removed volume; always the last row."""
    rows = {0, len(schedule) - 1}
    if every_passes is not None:
        if every_passes < 1:
            raise ComplianceError(f'every_passes must be >= 1, got {every_passes}')
        ends = schedule.pass_rows()
        passes = sorted(ends)
        rows.update(ends[p] for k, p in enumerate(passes, 1) if k % every_passes == 0)
    if removed_fraction_step is not None:
        if not 0 < removed_fraction_step < 1:
            raise ComplianceError(f'removed_fraction_step must be in (0, 1), '
                                  f'got {removed_fraction_step}')
        frac = np.asarray(schedule.removed_fraction)
        for level in np.arange(removed_fraction_step, frac[-1], removed_fraction_step):
            rows.add(int(np.searchsorted(frac, level)))
    return sorted(rows)


@dataclasses.dataclass(frozen=True)
class ComplianceSchedule:
    """k_w at chosen rows of a geometry schedule, held piecewise constant in between."""

    rows: np.ndarray                 # (L,) schedule rows, ascending, rows[0] == 0
    removed_fraction: np.ndarray     # (L,)
    stiffness: np.ndarray            # (L, n, 3) [N/m]
    results: tuple = ()

    def at(self, row: int) -> np.ndarray:
        """k_w (n, 3) [N/m] in effect at schedule ``row``: the last level at or before it."""
        i = max(0, int(np.searchsorted(self.rows, row, side='right')) - 1)
        return self.stiffness[i]

    def at_fraction(self, removed_fraction: float) -> np.ndarray:
        """k_w (n, 3) [N/m] for a part with this removed volume fraction: the last level
        removed no more than that (1e-6 slack)."""
        i = int(np.searchsorted(self.removed_fraction, removed_fraction + 1e-6,
                                side='right')) - 1
        return self.stiffness[max(0, i)]


def compliance_schedule(config: FixtureConfig, path, schedule, rows: Sequence[int],
                        options: FEOptions | None = None, cache_dir=None,
                        increment: float | None = None, cancel=None,
                        solids: dict | None = None) -> ComplianceSchedule:
    """FE compliance of the workpiece at the given rows of ``schedule`` (the tool path's
    geometry schedule, built with the same ``increment``). ``solids`` (row -> solid, with
    row 0) saves re-cutting the path when the caller has them. ``cancel()`` returning true
    between levels raises :class:`Cancelled` (a node shutting down)."""
    from fixture_nodes.model.machining.geometry import build_schedule
    rows = sorted({int(r) for r in rows} | {0})
    if solids is None:
        _, solids = build_schedule(config, path, increment, check_fixture=False,
                                   solids_at=frozenset(rows))
    results: list[Compliance] = []
    for r in rows:
        if cancel is not None and cancel():
            raise Cancelled('compliance schedule cancelled')
        results.append(workpiece_compliance(config, solids[r], options, cache_dir))
    return ComplianceSchedule(np.array(rows), np.asarray(schedule.removed_fraction)[rows],
                              np.stack([r.stiffness for r in results]), tuple(results))


def initial_compliance(config: FixtureConfig, options: FEOptions | None = None,
                       cache_dir=None) -> ComplianceSchedule:
    """The one-level schedule of the uncut workpiece."""
    from fixture_nodes.model.machining.solids import initial_solid
    result = workpiece_compliance(config, initial_solid(config), options, cache_dir)
    return ComplianceSchedule(np.array([0]), np.array([0.0]), result.stiffness[None],
                              (result,))


def compliance_for_path(config: FixtureConfig, path, every_passes: int | None = None,
                        removed_fraction_step: float | None = 0.1,
                        options: FEOptions | None = None, cache_dir=None,
                        increment: float | None = None, cancel=None) -> ComplianceSchedule:
    """The FE compliance along a tool path at the levels of :func:`level_rows`."""
    from fixture_nodes.model.machining.geometry import cached_schedule
    schedule, _ = cached_schedule(config, path, increment, cache_dir=cache_dir or None)
    rows = level_rows(schedule, every_passes, removed_fraction_step)
    return compliance_schedule(config, path, schedule, rows, options, cache_dir, increment,
                               cancel)
