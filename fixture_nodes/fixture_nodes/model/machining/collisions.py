"""Fixture collision check of a tool path: the tool's swept volume against every fixture
element's body, before any cut."""

from __future__ import annotations

import manifold3d as m3
import numpy as np

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.kinematics import contact_frame
from fixture_nodes.model.machining.solids import (
    _bounds,
    _circle_count,
    _overlaps,
    EMPTY_VOLUME,
    GeometryError,
    tool_sweep,
)
from fixture_nodes.model.machining.toolpath import ToolPath


def element_solids(config: FixtureConfig, facet_tolerance: float = 1e-4):
    """(name, solid) of every fixture element: spherical tip plus cylindrical body, outside
    the workpiece along -normal from the contact point."""
    out = []
    for e in config.elements:
        t = e.type
        frame = contact_frame(e.normal)
        centre = e.position - e.normal * t.tip_radius
        n = _circle_count(t.tip_radius, facet_tolerance)
        tip = m3.Manifold.sphere(t.tip_radius, n).translate(centre.tolist())
        r = t.body.diameter / 2
        body = m3.Manifold.cylinder(t.body.length, r, r, n)
        # Cylinder along +z from 0 to length: point it along -normal from the tip centre.
        rot = np.column_stack((frame[:, 0], -frame[:, 1], -frame[:, 2]))
        affine = np.column_stack((rot, centre))
        body = body.transform(affine.tolist())
        out.append((e.name, tip + body))
    return out


def check_fixture_collisions(config: FixtureConfig, path: ToolPath,
                             points: np.ndarray) -> None:
    """Raise GeometryError if any segment's tool sweep intersects a fixture element."""
    waypoints = path.points
    reach = float(np.max(np.linalg.norm(points, axis=1)))
    for name, solid in element_solids(config):
        box = _bounds(solid)
        for seg in range(1, len(waypoints)):
            a, b = waypoints[seg - 1], waypoints[seg]
            if not _overlaps(box, a, b, reach):
                continue
            hit = solid ^ tool_sweep(points, a, b)
            if not hit.is_empty() and hit.volume() > EMPTY_VOLUME:
                raise GeometryError(
                    f'tool path segment {seg} (waypoints {seg - 1} -> {seg}, pass '
                    f'{int(path.pass_index[seg])}) would cut into fixture element {name} '
                    f'({hit.volume() * 1e9:.1f} mm^3 overlap)')
