"""The geometry stream core and the engagement of thesis Fig. 3.5 from the removal."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.geometry import build_schedule
from fixture_nodes.model.machining.machining_point import (
    arc_centre_offset,
    engagement_from_chip,
)
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.model.machining.toolpath import slot_milling, step_milling
from fixture_nodes.model.stream.geometry import GeometryStream, schedule_engagement

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
CH6 = CONFIG_DIR / 'deng2006_ch6_layout1.yaml'
D = 0.0254


def test_arc_centre_offset_is_the_milling_conditions_machining_point():
    cfg = load_config(CH3)
    for mode, radial in (('down', 0.0127), ('up', 0.0127), ('down', 0.005), ('up', D)):
        cond = MillingCondition.from_operation(cfg.operation, milling_mode=mode,
                                               radial_depth=radial)
        local = np.linalg.solve(cond.frame(), cond.machining_point_offset())
        side = -1.0 if mode == 'down' else 1.0
        assert_allclose(arc_centre_offset(D, radial, side, cond.axial_depth / 2), local,
                        atol=1e-15)


@pytest.mark.parametrize('radial, side', [(0.0127, -1), (0.005, 1), (D, 0)])
def test_engagement_from_a_band_of_material(radial, side):
    """A straight cut along -Y removing a band across the feed: the inversion gives back
    the radial depth, the side and mid axial depth."""
    start, end = np.array([0.0, 0.1, 0.0]), np.array([0.0, 0.0, 0.0])
    f = np.array([0.0, -1.0, 0.0])
    c = np.cross([0.0, 0.0, 1.0], f)             # +X
    r = D / 2
    y_mid = 0.0 if side == 0 else side * (r - radial / 2)
    chip = (start + end) / 2 + c * y_mid + np.array([0.0, 0.0, 0.004])
    got = engagement_from_chip(D, chip, start, end)
    assert_allclose(got, arc_centre_offset(D, radial, side, 0.004), atol=1e-12)


def test_the_step_paths_engagement_is_the_operations():
    cfg = load_config(CH3)
    path = step_milling(cfg, 0.254, 0.01, 0.0127, 0.005)
    schedule = build_schedule(cfg, path, check_fixture=False)
    e = schedule_engagement(schedule, path.tool.diameter)
    cond = MillingCondition.from_operation(cfg.operation)
    full = np.linalg.solve(cond.frame(), cond.machining_point_offset())
    rows = np.flatnonzero(schedule.pass_index == 1)
    cut = [k for k in rows if schedule.removed_volume[k] > 0]
    # Every increment of the first pass inside the part (not the entry, not the exit, which
    # cut less than a full band): the config's operation exactly.
    inner = cut[2:-2]
    assert len(inner) >= 6
    assert_allclose(e[inner], np.tile(full, (len(inner), 1)), atol=1e-6)


def test_a_full_slot_engages_the_half_circle():
    cfg = load_config(CH6)
    path = slot_milling(cfg, 0.0, 0.005, 0.005)
    schedule = build_schedule(cfg, path, check_fixture=False)
    e = schedule_engagement(schedule, path.tool.diameter)
    cut = np.flatnonzero(schedule.removed_volume > 0)
    assert_allclose(e[cut[1:-1]], np.tile([D / 2, 0.0, 0.0025], (len(cut) - 2, 1)),
                    atol=1e-6)


def test_rows_come_with_a_heartbeat_and_the_engagement_ahead():
    cfg = load_config(CH3)
    path = step_milling(cfg, 0.254, 0.005, 0.0127, 0.005)
    schedule = build_schedule(cfg, path, check_fixture=False)
    g = GeometryStream(schedule, path.tool.diameter, max_distance=0.005, heartbeat=0.05)
    p0 = schedule.position[0]
    rows, _ = g.add_position(0, p0)
    assert [r.row for r in rows] == [0]
    assert g.add_position(10 ** 7, p0) == ([], 0.0)            # 10 ms: nothing new
    rows, _ = g.add_position(6 * 10 ** 7, p0)                  # 60 ms: the heartbeat
    assert [r.row for r in rows] == [0]
    far = p0 + np.array([0.0, 0.0, 1.0])
    rows, distance = g.add_position(7 * 10 ** 7, far)
    assert rows == [] and distance > 0.5                       # off the path: not used
    k = int(np.flatnonzero(schedule.removed_volume > 0)[2])
    rows, _ = g.add_position(8 * 10 ** 7, schedule.position[k])
    assert rows[0].row == k
    assert_allclose(rows[0].engagement, g.engagement[k + 1])
    assert dataclasses.is_dataclass(rows[0])
