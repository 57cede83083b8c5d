"""Tetrahedral meshes of the workpiece for the FE compliance (thesis 5.4): the uncut part's
surface refined at the contacts and meshed by gmsh, and the cut part by element deletion
(elements whose centroid lies outside the cut solid)."""

from __future__ import annotations

import dataclasses
import sys
import threading

import numpy as np

from fixture_nodes.model.compliance.options import ComplianceError, FEOptions, geometry_key
from fixture_nodes.model.config import FixtureConfig

_GMSH_LOCK = threading.Lock()       # gmsh is one global, non-reentrant library state


@dataclasses.dataclass(frozen=True)
class TetMesh:
    points: np.ndarray      # (n, 3) [m]
    tets: np.ndarray        # (m, 4) node indices

    @property
    def volume(self) -> float:
        """[m^3]"""
        p = self.points[self.tets]
        d = np.linalg.det(p[:, 1:] - p[:, :1])
        return float(np.abs(d).sum() / 6.0)


def size_field(points: np.ndarray, refine_points: np.ndarray, mesh_size: float,
               refine_size: float, refine_radius: float) -> np.ndarray:
    """Target element size [m] at ``points``: ``refine_size`` within ``refine_radius`` of
    any of ``refine_points``, growing with slope 0.5 beyond, at most ``mesh_size``."""
    d = np.min(np.linalg.norm(np.asarray(points)[:, None, :]
                              - np.asarray(refine_points)[None, :, :], axis=2), axis=1)
    return np.minimum(refine_size + 0.5 * np.maximum(d - refine_radius, 0.0), mesh_size)


def refine_surface(vertices: np.ndarray, faces: np.ndarray, target, max_passes: int = 200
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Conforming refinement of a closed triangle surface by longest-edge bisection until
    every edge is at most ``target(midpoints)`` [m] long.

    An edge is split at its midpoint together with both triangles that share it, so the
    surface stays watertight and keeps its orientation; edges are split longest first
    (Rivara), which keeps the smallest angles bounded.
    """
    v = [np.asarray(vertices, dtype=float)]
    nv = len(v[0])
    f = np.asarray(faces, dtype=np.int64).copy()
    for _ in range(max_passes):
        pts = np.vstack(v) if len(v) > 1 else v[0]
        v = [pts]
        edges = np.stack((f, np.roll(f, -1, axis=1)), axis=2).reshape(-1, 2)   # (3F, 2)
        key = np.sort(edges, axis=1)
        length = np.linalg.norm(pts[key[:, 0]] - pts[key[:, 1]], axis=1)
        mid = 0.5 * (pts[key[:, 0]] + pts[key[:, 1]])
        over = length > target(mid) * (1.0 + 1e-9)
        if not over.any():
            return pts, f
        # Split an edge only where it is its triangle's longest, longest first, and never
        # two edges of one triangle in a pass.
        longest = (length.reshape(-1, 3).argmax(axis=1)[:, None] == np.arange(3)).ravel()
        cand = np.flatnonzero(over & longest)
        if cand.size == 0:
            cand = np.flatnonzero(over)
        cand = cand[np.argsort(-length[cand], kind='stable')]
        uniq, first = np.unique(key[cand], axis=0, return_index=True)
        order = np.argsort(first)
        chosen_keys = uniq[order]
        # Faces of every chosen edge (an edge of a closed manifold has two).
        lookup = {tuple(k): j for j, k in enumerate(chosen_keys.tolist())}
        busy = np.zeros(len(f), dtype=bool)
        new_faces, drop, new_points = [], [], []
        face_of_edge: dict[int, list[int]] = {}
        for e_idx, k in enumerate(map(tuple, key.tolist())):
            j = lookup.get(k)
            if j is not None:
                face_of_edge.setdefault(j, []).append(e_idx)
        for j in range(len(chosen_keys)):
            slots = face_of_edge.get(j, [])
            tris = [e // 3 for e in slots]
            if not tris or busy[tris].any():
                continue
            busy[tris] = True
            m = nv
            nv += 1
            new_points.append(0.5 * (pts[chosen_keys[j][0]] + pts[chosen_keys[j][1]]))
            for e in slots:
                t, i = divmod(e, 3)
                a, b, c = f[t, i], f[t, (i + 1) % 3], f[t, (i + 2) % 3]
                new_faces.append((a, m, c))
                new_faces.append((m, b, c))
                drop.append(t)
        if not new_points:
            return pts, f
        keep = np.ones(len(f), dtype=bool)
        keep[drop] = False
        f = np.vstack((f[keep], np.array(new_faces, dtype=np.int64)))
        v.append(np.array(new_points))
    raise ComplianceError(f'surface refinement did not finish in {max_passes} passes')


def delaunay_flips(vertices: np.ndarray, faces: np.ndarray, max_passes: int = 100,
                   coplanar: float = 1e-9) -> np.ndarray:
    """Flip every edge between two coplanar triangles whose opposite angles sum to more
    than pi, until the planar regions are locally Delaunay. Boolean operations leave
    needle triangles on machined faces; this removes most of them without moving a
    vertex, so the solid stays exactly the same."""
    v = np.asarray(vertices, dtype=float)
    f = np.asarray(faces, dtype=np.int64).copy()

    def angle(p, q, r):                      # angle at p of triangle p, q, r
        u, w = v[q] - v[p], v[r] - v[p]
        return np.arctan2(np.linalg.norm(np.cross(u, w), axis=1), np.einsum('ij,ij->i', u, w))

    for _ in range(max_passes):
        key = np.sort(np.stack((f, np.roll(f, -1, axis=1)), axis=2).reshape(-1, 2), axis=1)
        order = np.lexsort((key[:, 1], key[:, 0]))
        pair = np.all(key[order][1:] == key[order][:-1], axis=1)
        t1, s1 = np.divmod(order[:-1][pair], 3)
        t2, s2 = np.divmod(order[1:][pair], 3)
        n = np.cross(v[f[:, 1]] - v[f[:, 0]], v[f[:, 2]] - v[f[:, 0]])
        n /= np.maximum(np.linalg.norm(n, axis=1), 1e-300)[:, None]
        a, b, c = f[t1, s1], f[t1, (s1 + 1) % 3], f[t1, (s1 + 2) % 3]
        d = f[t2, (s2 + 2) % 3]
        excess = angle(c, a, b) + angle(d, b, a)
        flip = (np.einsum('ij,ij->i', n[t1], n[t2]) > 1.0 - coplanar) & (excess > np.pi + 1e-9)
        busy = np.zeros(len(f), dtype=bool)
        done = 0
        for j in np.flatnonzero(flip)[np.argsort(-excess[flip])]:
            x, y = t1[j], t2[j]
            if busy[x] or busy[y]:
                continue
            busy[x] = busy[y] = True
            f[x], f[y] = (a[j], d[j], c[j]), (d[j], b[j], c[j])
            done += 1
        if not done:
            break
    return f


def tetra_mesh(vertices: np.ndarray, faces: np.ndarray, refine_points: np.ndarray,
               mesh_size: float, refine_size: float, refine_radius: float) -> TetMesh:
    """Tetrahedral mesh of the closed triangle surface (vertices [m], faces) with gmsh.

    The surface is first cleaned of needles (:func:`delaunay_flips`) and refined
    (:func:`refine_surface`) to the size field of :func:`size_field`; gmsh then fills
    the volume with the same field, keeping the surface triangles as they are. Meant for
    clean surfaces (the config's uncut shape): the slivers that boolean operations leave
    on machined parts stall or crash the 3-D meshers, hence :func:`remaining_mesh`.
    """
    import gmsh
    refine_points = np.asarray(refine_points, dtype=float).reshape(-1, 3)

    def target(x):
        return size_field(x, refine_points, mesh_size, refine_size, refine_radius)

    vertices, faces = refine_surface(vertices, delaunay_flips(vertices, faces), target)
    with _GMSH_LOCK:
        gmsh.initialize(sys.argv[:1], readConfigFiles=False, interruptible=False)
        try:
            gmsh.option.setNumber('General.Terminal', 0)
            gmsh.model.add('workpiece')
            surface = gmsh.model.addDiscreteEntity(2)
            gmsh.model.mesh.addNodes(2, surface, np.arange(1, len(vertices) + 1),
                                     vertices.ravel())
            gmsh.model.mesh.addElementsByType(surface, 2, [], (faces + 1).ravel())
            loop = gmsh.model.geo.addSurfaceLoop([surface])
            gmsh.model.geo.addVolume([loop])
            gmsh.model.geo.synchronize()
            fields = []
            for c in refine_points:
                f = gmsh.model.mesh.field.add('MathEval')
                dist = f'Sqrt((x-({c[0]:.17g}))^2+(y-({c[1]:.17g}))^2+(z-({c[2]:.17g}))^2)'
                gmsh.model.mesh.field.setString(
                    f, 'F', f'{refine_size:.17g}+0.5*Max(0,{dist}-{refine_radius:.17g})')
                fields.append(f)
            if fields:
                fmin = gmsh.model.mesh.field.add('Min')
                gmsh.model.mesh.field.setNumbers(fmin, 'FieldsList', fields)
                gmsh.model.mesh.field.setAsBackgroundMesh(fmin)
            gmsh.option.setNumber('Mesh.MeshSizeMax', mesh_size)
            for name in ('MeshSizeExtendFromBoundary', 'MeshSizeFromPoints',
                         'MeshSizeFromCurvature'):
                gmsh.option.setNumber(f'Mesh.{name}', 0)
            gmsh.option.setNumber('Mesh.Algorithm3D', 1)        # Delaunay, deterministic
            gmsh.model.mesh.generate(3)
            tags, coords, _ = gmsh.model.mesh.getNodes()
            _, tet_nodes = gmsh.model.mesh.getElementsByType(4)
        except Exception as exc:             # gmsh raises plain Exception with its log
            raise ComplianceError(f'gmsh could not mesh the workpiece: {exc}') from exc
        finally:
            gmsh.finalize()
    if len(tet_nodes) == 0:
        raise ComplianceError('gmsh produced no tetrahedra for the workpiece')
    index = np.full(int(tags.max()) + 1, -1, dtype=np.int64)
    index[tags.astype(np.int64)] = np.arange(len(tags))
    tets = index[tet_nodes.astype(np.int64).reshape(-1, 4)]
    used = np.unique(tets)
    remap = np.full(len(tags), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return TetMesh(coords.reshape(-1, 3)[used], remap[tets])


MAX_VOLUME_ERROR = 0.1      # element deletion: mesh volume vs solid volume


_BASE_MESHES: dict[str, TetMesh] = {}


def initial_mesh(config: FixtureConfig, options: FEOptions) -> TetMesh:
    """Tetrahedral mesh of the uncut workpiece, refined at the contacts (cached per
    geometry and options). Its surface is the config's clean shape, not a boolean result."""
    from fixture_nodes.model.machining.solids import initial_solid
    mesh = initial_solid(config).to_mesh64()
    vertices = np.ascontiguousarray(np.asarray(mesh.vert_properties, dtype=float)[:, :3])
    faces = np.asarray(mesh.tri_verts, dtype=np.int64)
    key = geometry_key(vertices, faces, config, options)
    if key not in _BASE_MESHES:
        lo, hi = vertices.min(axis=0), vertices.max(axis=0)
        mesh_size = options.mesh_size or float(np.min(hi - lo)) / 8.0
        refine = options.refine_size or options.patch_radius / 4.0
        tets = tetra_mesh(vertices, faces, config.positions, mesh_size, refine,
                          options.patch_radius)
        volume = float(initial_solid(config).volume())
        if abs(tets.volume - volume) > 1e-6 * volume:
            raise ComplianceError(f'the FE mesh of the uncut part has volume '
                                  f'{tets.volume * 1e6:.3f} cm^3, the part {volume * 1e6:.3f}')
        if len(_BASE_MESHES) >= 8:
            _BASE_MESHES.pop(next(iter(_BASE_MESHES)))
        _BASE_MESHES[key] = tets
    return _BASE_MESHES[key]


def points_inside(points: np.ndarray, vertices: np.ndarray, faces: np.ndarray,
                  cells: int = 64) -> np.ndarray:
    """Which ``points`` (N, 3) lie inside the closed surface (vertices, faces): parity of
    the crossings of a ray along +Z, with the triangles binned on an XY grid of
    ``cells`` x ``cells`` so each point is tested against the few above and below it.
    The points are moved by 1e-9 of the box in XY (a generic ray: no edge or vertex
    hits)."""
    points = np.asarray(points, dtype=float)
    tri = np.asarray(vertices, dtype=float)[np.asarray(faces)]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    det = (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (c[:, 0] - a[:, 0]) * (b[:, 1] - a[:, 1])
    lo, hi = tri.reshape(-1, 3).min(axis=0), tri.reshape(-1, 3).max(axis=0)
    span = np.maximum(hi[:2] - lo[:2], 1e-12)
    keep = np.abs(det) > 1e-18 * span.prod()          # vertical faces never cross the ray
    a, b, c, det = a[keep], b[keep], c[keep], det[keep]
    tlo = np.minimum(np.minimum(a, b), c)[:, :2]
    thi = np.maximum(np.maximum(a, b), c)[:, :2]
    size = span / cells
    i0 = np.clip(((tlo - lo[:2]) / size).astype(int), 0, cells - 1)
    i1 = np.clip(((thi - lo[:2]) / size).astype(int), 0, cells - 1)
    # Triangle -> every grid cell its XY box covers.
    nx, ny = i1[:, 0] - i0[:, 0] + 1, i1[:, 1] - i0[:, 1] + 1
    count = nx * ny
    owner = np.repeat(np.arange(len(count)), count)
    local = np.arange(count.sum()) - np.repeat(np.cumsum(count) - count, count)
    cx = i0[owner, 0] + local % nx[owner]
    cy = i0[owner, 1] + local // nx[owner]
    cell = cx * cells + cy
    order = np.argsort(cell, kind='stable')
    cell, owner = cell[order], owner[order]
    start = np.searchsorted(cell, np.arange(cells * cells))
    stop = np.searchsorted(cell, np.arange(cells * cells), side='right')
    p = points[:, :2] + 1e-9 * span * np.array([0.6180339887, 0.4142135624])
    pc = np.clip(((p - lo[:2]) / size).astype(int), 0, cells - 1)
    pcell = pc[:, 0] * cells + pc[:, 1]
    n = stop[pcell] - start[pcell]
    pid = np.repeat(np.arange(len(points)), n)
    local = np.arange(n.sum()) - np.repeat(np.cumsum(n) - n, n)
    tid = owner[start[pcell][pid] + local]
    # Barycentric coordinates of the point's XY in each candidate triangle.
    px, py = p[pid, 0], p[pid, 1]
    ta, tb, tc, td = a[tid], b[tid], c[tid], det[tid]
    l1 = ((tb[:, 0] - px) * (tc[:, 1] - py) - (tc[:, 0] - px) * (tb[:, 1] - py)) / td
    l2 = ((tc[:, 0] - px) * (ta[:, 1] - py) - (ta[:, 0] - px) * (tc[:, 1] - py)) / td
    l3 = 1.0 - l1 - l2
    hit = (l1 >= 0) & (l2 >= 0) & (l3 >= 0)
    z = l1 * ta[:, 2] + l2 * tb[:, 2] + l3 * tc[:, 2]
    above = hit & (z > points[pid, 2])
    return np.bincount(pid[above], minlength=len(points)) % 2 == 1


def remaining_mesh(base: TetMesh, solid, initial=None) -> TetMesh:
    """Element deletion (the element "death" of commercial FE codes for machining): the
    tetrahedra of the uncut mesh whose centroid lies inside the current ``solid``, in the
    largest face-connected piece. The cut surfaces are staircased to the element size; the
    mesh stays the uncut part's, so no remeshing of boolean results is ever needed."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components
    import trimesh
    mesh = solid.to_mesh64()
    surface = trimesh.Trimesh(np.asarray(mesh.vert_properties, dtype=float)[:, :3],
                              np.asarray(mesh.tri_verts), process=False)
    centroid = base.points[base.tets].mean(axis=1)
    lo, hi = surface.bounds
    inside = np.all((centroid >= lo) & (centroid <= hi), axis=1)
    if initial is not None:
        # Only elements near the removed material need the (slow) ray test.
        removed = initial - solid
        if removed.is_empty():
            candidates = np.zeros(len(centroid), dtype=bool)
        else:
            box = np.asarray(removed.bounding_box(), dtype=float)
            reach = np.max(np.linalg.norm(base.points[base.tets] - centroid[:, None], axis=2))
            candidates = np.all((centroid >= box[:3] - reach) & (centroid <= box[3:] + reach),
                                axis=1)
        idx = np.flatnonzero(inside & candidates)
    else:
        idx = np.flatnonzero(inside)
    inside[idx] = points_inside(centroid[idx], surface.vertices, surface.faces)
    tets = base.tets[inside]
    if len(tets) == 0:
        raise ComplianceError('no element of the FE mesh is left inside the cut workpiece')
    # Face-connected pieces: two tetrahedra sharing three nodes.
    faces = np.sort(tets[:, [[1, 2, 3], [0, 2, 3], [0, 1, 3], [0, 1, 2]]], axis=2)
    faces = faces.reshape(-1, 3)
    owner = np.repeat(np.arange(len(tets)), 4)
    order = np.lexsort(faces.T[::-1])
    same = np.all(faces[order][1:] == faces[order][:-1], axis=1)
    a, b = owner[order][:-1][same], owner[order][1:][same]
    graph = coo_matrix((np.ones(len(a)), (a, b)), shape=(len(tets), len(tets)))
    _, label = connected_components(graph, directed=False)
    tets = tets[label == np.bincount(label).argmax()]
    used = np.unique(tets)
    remap = np.full(len(base.points), -1, dtype=np.int64)
    remap[used] = np.arange(len(used))
    return TetMesh(base.points[used], remap[tets])
