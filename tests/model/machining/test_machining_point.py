"""The machining point M(t) (thesis Fig. 3.5) follows the reported tool positions."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose

from fixture_nodes.model.machining.machining_point import MachiningPointTrack
from fixture_nodes.model.machining.milling import (
    MillingCondition,
)


def test_machining_point_follows_the_tool(ch3):
    """M(t) = tool tip + the offset of Fig. 3.5, turned with the direction of travel."""
    cond = MillingCondition.from_operation(ch3.operation)
    track = MachiningPointTrack(cond, max_extrapolation=0.05)
    feed = np.array([1.0, 0.0, 0.0])             # across the config's feed direction
    offset = dataclasses.replace(cond, feed_direction=feed).machining_point_offset()
    assert not np.allclose(offset, cond.machining_point_offset())
    tip0, speed = np.array([0.01, 0.2, 0.05]), 0.1          # [m], [m/s]
    for k in range(11):                                      # 250 Hz for 40 ms
        assert track.add(1.0 + k * 0.004, tip0 + speed * k * 0.004 * feed)
    assert not track.add(1.0, tip0)                          # not after the previous one
    t = 1.0 + np.array([0.0, 0.001, 0.0217, 0.04])
    assert_allclose(track.at(t), tip0 + np.outer(speed * (t - 1.0), feed) + offset,
                    atol=1e-12)
    # Ahead of the reports: extrapolated with the last velocity for 50 ms, then held.
    late = track.at(np.array([1.06, 1.2]))
    assert_allclose(late[0], tip0 + speed * 0.06 * feed + offset, atol=1e-12)
    assert_allclose(late[1], tip0 + speed * 0.09 * feed + offset, atol=1e-12)
    # Before the first report: held at the first tip.
    assert_allclose(track.at(np.array([0.5]))[0], tip0 + offset, atol=1e-12)
