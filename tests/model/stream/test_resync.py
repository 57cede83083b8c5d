"""Streams resynchronise (issue #13): a clock jump with batches waiting, a stream that goes
on in the past, and the stability stream keeping the new segment's state."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose

from fixture_nodes.model.stream import DynamicsStream, MotionOutput, StateOutput

from .test_dynamics_stream import batches, CH3, config, DT_NS, force, motion, N  # noqa: F401

HOUR = 3600 * 10 ** 9


def test_a_clock_jump_while_batches_wait_finishes_them_first(config, force):  # noqa: F811
    s = DynamicsStream(config, exact=True, expected=('clamp_state',))
    forces = np.array([c.force for c in config.clamps], dtype=float)
    first = batches(force, count=3)
    for b in first:
        s.add_wrench(b)
    assert s.pending == 3 and not s.poll()          # waiting for the clamp stream
    s.add_clamps(first[0].stamp - HOUR, forces)     # the new time base's state first
    again = [dataclasses.replace(b, stamp=b.stamp - HOUR) for b in first]
    out = []
    for b in again:
        s.add_wrench(b)
    out = s.poll(flush=True)
    stamps = [o.stamp for o in out if isinstance(o, MotionOutput)]
    assert stamps == [b.stamp for b in first + again]
    assert any(n.key == 'clock_jump' for n in s.take_notices())
    # The new segment from rest: the same motion as the first.
    m = motion(out)
    assert_allclose(m[3 * N:], m[:3 * N], rtol=0, atol=1e-15)
    assert [o.stamp for o in out if isinstance(o, StateOutput)][-1] == again[0].stamp


def test_a_stream_restarted_a_little_in_the_past_resynchronises(config, force):  # noqa: F811
    s = DynamicsStream(config)
    first = batches(force, count=10)
    for b in first:
        s.add_wrench(b)
    s.poll()
    back = [dataclasses.replace(b, stamp=b.stamp + 5 * N * DT_NS) for b in first[:5]]
    out = []
    for b in back:                                  # 50 ms behind the last sample
        s.add_wrench(b)
        out += s.poll()
    notices = s.take_notices()
    assert [n.key for n in notices if n.key in ('wrench_rejected', 'clock_jump')] == \
        ['wrench_rejected', 'clock_jump']
    assert [o.stamp for o in out if isinstance(o, MotionOutput)] == [b.stamp for b in back[1:]]
    assert s.rejected == 1


def test_the_stability_stream_keeps_the_state_of_the_new_segment():
    from fixture_nodes.model.stream import StabilityStream
    from fixture_nodes.model.stream.inputs import Samples
    seen = []

    class Criteria:
        def __init__(self, state):
            self.state = state

        def values(self, q):
            seen.append(self.state)
            return np.zeros((len(q), 1)), np.zeros((len(q), 1))

    s = StabilityStream(1, Criteria, window=0.01, exact=True)
    t0 = 1_000 * 10 ** 9
    s.add_state(t0, 'old')
    s.add_motion(Samples(t0, 1e-4, np.zeros((100, 6))), t0)
    s.poll()
    s.add_state(t0 - HOUR, 'new')                   # published before its motion
    s.add_motion(Samples(t0 - HOUR, 1e-4, np.zeros((100, 6))), t0 - HOUR)
    s.poll()
    assert seen == ['old', 'new']
    assert any(n.key == 'clock_jump' for n in s.take_notices())
