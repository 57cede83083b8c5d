"""The dynamics stream core: outputs follow the stamps, never the arrival order."""

import dataclasses

import numpy as np
from numpy.testing import assert_allclose, assert_array_equal
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics.system import FixtureModel, MassState
from fixture_nodes.model.stream import (
    DynamicsStream,
    MassInput,
    MotionOutput,
    Samples,
    StateOutput,
    WARN,
)

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
DT = 1e-4
N = 100                                  # samples per batch
T0 = 1_000 * 10 ** 9                     # [ns]
DT_NS = 100_000


@pytest.fixture(scope='module')
def config():
    return load_config(CH3)


@pytest.fixture(scope='module')
def force(config):
    cond = MillingCondition.from_operation(config.operation)
    f, _ = milling_forces(cond, np.arange(20 * N) * DT)
    return f


def batches(force, start=0, count=20):
    return [Samples(T0 + k * N * DT_NS, DT, force[k * N:(k + 1) * N])
            for k in range(start, start + count)]


def motion(outputs):
    return np.vstack([o.motion for o in outputs if isinstance(o, MotionOutput)])


def states(outputs):
    return [o for o in outputs if isinstance(o, StateOutput)]


def point(config):
    return config.operation.machining_point


def stream(config, **kw):
    """A stream with M fixed at the config's machining point (no tool positions)."""
    return DynamicsStream(config, damping_ratio=0.04, **kw)


def test_without_state_changes_it_is_the_library(config, force):
    s = stream(config)
    out = []
    for b in batches(force):
        s.add_wrench(b)
        out += s.poll()
    model = FixtureModel(config, damping_ratio=0.04)
    q, _, _ = model.integrator(DT).step(model.generalized_force(force, None, point(config)))
    assert_allclose(motion(out), q, rtol=0, atol=1e-12 * np.abs(q).max())
    assert [o.stamp for o in states(out)] == [T0]          # the uncut part, from the data
    notices = s.take_notices()
    assert any(n.key == 'machining_point' and 'no /cell/tool/position' in n.text
               for n in notices), 'a missing tool position must be said'


CHANGE = T0 + 7 * N * DT_NS + 37 * DT_NS     # batch 7, sample 37
LOW = np.array([3000.0, 2000.0])


def reference(config, force):
    """The clamp change applied from sample 737 on: two models, one integrator."""
    a = FixtureModel(config, damping_ratio=0.04)
    b = FixtureModel(config, clamp_forces=LOW, damping_ratio=0.04, warm_start=a.static)
    integ = a.integrator(DT)
    k = 7 * N + 37
    q1, _, _ = integ.step(a.generalized_force(force[:k], None, point(config)))
    integ.set_system(b.mass_matrix, b.velocity_matrix, b.stiffness_matrix)
    q2, _, _ = integ.step(b.generalized_force(force[k:], None, point(config)))
    return np.vstack((q1, q2))


@pytest.mark.parametrize('order', ['clamp first', 'clamp last', 'clamp in the middle'])
def test_a_clamp_change_applies_from_its_stamp_whatever_the_arrival(config, force, order):
    s = stream(config, exact=True, expected=('clamp_state',))
    clamp_msgs = [(T0, np.array([e.force for e in config.clamps])), (CHANGE, LOW),
                  (T0 + 20 * N * DT_NS, LOW)]
    out = []
    bs = batches(force)
    if order == 'clamp first':
        for c in clamp_msgs:
            s.add_clamps(*c)
    for i, b in enumerate(bs):
        s.add_wrench(b)
        if order == 'clamp in the middle' and i == 12:
            for c in clamp_msgs:
                s.add_clamps(*c)
        out += s.poll()
    if order == 'clamp last':
        assert not out, 'an exact stream waits for the clamp stream to pass each batch'
        for c in clamp_msgs:
            s.add_clamps(*c)
    out += s.poll(flush=True)
    ref = reference(config, force)
    assert_allclose(motion(out), ref, rtol=0, atol=1e-12 * np.abs(ref).max())
    got = states(out)
    assert [o.stamp for o in got] == [T0, CHANGE]
    assert_array_equal(got[1].model.clamp_forces, LOW)
    # The batch that holds the change names the new state; the one before the old one.
    m = [o for o in out if isinstance(o, MotionOutput)]
    assert m[6].state_stamp == T0 and m[7].state_stamp == CHANGE


def test_changes_below_the_resolution_do_not_re_solve(config, force):
    s = stream(config, clamp_resolution=1.0)
    f0 = np.array([e.force for e in config.clamps])
    s.add_clamps(T0, f0 + 0.4)
    for b in batches(force, count=3):
        s.add_wrench(b)
    assert len(states(s.poll(flush=True))) == 1


def test_live_holds_a_batch_for_the_reorder_window_then_reports_late_states(config, force):
    s = stream(config, reorder_window=0.025)
    f0 = np.array([e.force for e in config.clamps])
    s.add_clamps(T0, f0)                          # the clamp stream is seen: batches wait
    bs = batches(force)
    s.add_wrench(bs[0])
    assert not s.poll(), 'the first batch waits for the clamp stream or the window'
    s.add_wrench(bs[1])
    s.add_wrench(bs[2])
    assert not [o for o in s.poll() if isinstance(o, MotionOutput)]
    s.add_wrench(bs[3])                           # 25 ms of data after batch 0's end
    out = [o for o in s.poll() if isinstance(o, MotionOutput)]
    assert [o.stamp for o in out] == [bs[0].stamp]
    s.take_notices()
    s.add_clamps(T0 + 50 * DT_NS, LOW)            # stamped inside the processed batch 0
    late = [n for n in s.take_notices() if n.key == 'late_clamp_state']
    assert late and late[0].level == WARN and '0.005 s after' in late[0].text
    assert s.late['clamp_state'][0] == 1
    # It applies from the next sample on, stamped there.
    out = s.poll(flush=True)
    assert [o.stamp for o in states(out)] == [T0 + N * DT_NS]


def test_a_clock_jump_starts_a_new_segment_from_rest(config, force):
    s = stream(config)
    for b in batches(force, count=5):
        s.add_wrench(b)
    first = s.poll()
    jump = -3600 * 10 ** 9                        # a sensor that restarted its clock
    again = [dataclasses.replace(b, stamp=b.stamp + jump) for b in batches(force, count=5)]
    out = []
    for b in again:
        s.add_wrench(b)
        out += s.poll()
    assert any(n.key == 'clock_jump' for n in s.take_notices())
    # From rest again: the same motion as the first segment, a state at the new stamps.
    assert_allclose(motion(out), motion(first), rtol=0, atol=1e-15)
    assert states(out)[0].stamp == again[0].stamp
    # And the stream goes on with the new time base.
    s.add_wrench(dataclasses.replace(batches(force, 5, 1)[0],
                                     stamp=batches(force, 5, 1)[0].stamp + jump))
    assert len([o for o in s.poll() if isinstance(o, MotionOutput)]) == 1


def test_an_overlapping_or_late_batch_is_rejected_and_the_stream_goes_on(config, force):
    s = stream(config)
    bs = batches(force, count=4)
    for b in bs[:3]:
        s.add_wrench(b)
    s.poll()
    s.add_wrench(bs[1])                           # again, after later samples
    s.add_wrench(bs[3])
    out = [o for o in s.poll() if isinstance(o, MotionOutput)]
    assert [o.stamp for o in out] == [bs[3].stamp]
    assert s.rejected == 1 and s.rejected_samples == N
    assert any(n.key == 'wrench_rejected' for n in s.take_notices())


def test_a_gap_is_bridged_or_restarts_from_rest(config, force):
    bs = batches(force, count=6)
    s = stream(config, max_gap=0.05)
    for b in bs[:3] + bs[4:]:                     # a 10 ms gap: bridged
        s.add_wrench(b)
    s.poll()
    assert not [n for n in s.take_notices() if n.key == 'gap']
    s2 = stream(config, max_gap=0.005)
    for b in bs[:3] + bs[4:]:
        s2.add_wrench(b)
    out = s2.poll()
    assert any(n.key == 'gap' for n in s2.take_notices())
    # Restarted: batch 4 from rest equals a fresh stream on batch 4.
    fresh = stream(config)
    fresh.add_wrench(bs[4])
    assert_allclose([o for o in out if isinstance(o, MotionOutput)][3].motion,
                    motion(fresh.poll()), rtol=0, atol=1e-15)


def test_the_machining_point_follows_the_tool_and_the_engagement(config, force):
    """M = tool tip (interpolated) + the engagement offset turned with the feed."""
    s = stream(config, exact=True, expected=('tool_position', 'mass_properties'))
    tip0 = np.array([0.15, 0.14, 0.145])
    v = np.array([0.0, -0.1, 0.0])                # [m/s] along -Y
    for k in range(0, 21):
        t = k * 0.01
        s.add_position(T0 + k * 10 ** 7, tip0 + v * t)
    engagement = np.array([0.009, -0.009, 0.0025])   # feed frame
    mass = MassInput(MassState.initial(config), np.full(3, np.nan), engagement)
    s.add_mass(T0, mass)
    s.add_mass(T0 + 21 * 10 ** 7, mass)
    for b in batches(force):
        s.add_wrench(b)
    out = s.poll()
    t = np.arange(20 * N) * DT
    f, a = np.array([0.0, -1.0, 0.0]), np.array([0.0, 0.0, 1.0])
    m = tip0 + np.outer(t, v) + f * engagement[0] + np.cross(a, f) * engagement[1] \
        + a * engagement[2]
    model = FixtureModel(config, damping_ratio=0.04)
    q, _, _ = model.integrator(DT).step(model.generalized_force(force, None, m))
    assert_allclose(motion(out), q, rtol=0, atol=1e-12 * np.abs(q).max())
    assert any('engagement from the removal' in n.text for n in s.take_notices())


def test_an_invalid_static_model_fails_at_once(config):
    from fixture_nodes.model.mechanics.statics import StaticModelError
    # Gravity pulls the part off its locators and the clamps cannot hold it.
    upside_down = dataclasses.replace(config, gravity=-config.gravity, elements=tuple(
        dataclasses.replace(e, force=1.0) if e.is_clamp else e for e in config.elements))
    with pytest.raises(StaticModelError):
        DynamicsStream(upside_down, damping_ratio=0.04)
