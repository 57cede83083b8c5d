"""The stability stream core: windows of data time, whatever the batches; each sample
checked with the fixture state in force at its stamp."""

import numpy as np
from numpy.testing import assert_allclose, assert_array_equal
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.stability import LIFTOFF
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.model.stream import Samples, StabilityStream
from fixture_nodes.model.stream.stability import criteria_builder, FixtureStateData

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
DT, DT_NS = 1e-4, 100_000
T0 = 1_000 * 10 ** 9


@pytest.fixture(scope='module')
def config():
    return load_config(CH3)


@pytest.fixture(scope='module')
def states(config):
    a = FixtureModel(config)
    b = FixtureModel(config, clamp_forces=[3000.0, 2000.0], warm_start=a.static)
    return FixtureStateData.of_model(a), FixtureStateData.of_model(b)


def motion(n, seed=0):
    rng = np.random.default_rng(seed)
    q = rng.normal(0.0, 2e-6, (n, 6))
    q[:, 3:] *= 1e-2
    return q


def run(config, state, q, sizes, start=T0, state_stamp=T0, window=0.01):
    s = StabilityStream(len(config.elements), criteria_builder(config, 'thesis'),
                        window=window, exact=True)
    s.add_state(state_stamp, state)
    out, i = [], 0
    for size in sizes:
        s.add_motion(Samples(start + i * DT_NS, DT, q[i:i + size]), state_stamp)
        out += s.poll()
        i += size
    return out + s.poll(flush=True)


def test_windows_do_not_depend_on_the_batches(config, states):
    q = motion(1000)
    a = run(config, states[0], q, [100] * 10)
    b = run(config, states[0], q, [37] * 27 + [1])
    c = run(config, states[0], q, [1000])
    assert len(a) == len(b) == len(c) == 10       # 100 ms in windows of 10 ms
    for x, y, z in zip(a, b, c, strict=True):
        assert x.start == y.start == z.start and x.end == y.end == z.end
        assert x.samples == y.samples == z.samples == 100
        assert_array_equal(x.liftoff, y.liftoff)
        assert_array_equal(x.liftoff, z.liftoff)
        assert_array_equal(x.slip, y.slip)
        assert_array_equal(x.status, z.status)


def test_a_window_is_the_worst_of_its_samples(config, states):
    q = motion(100)
    (w,) = run(config, states[0], q, [100])
    crit = criteria_builder(config, 'thesis')(states[0])
    lift, slip = crit.values(q)
    assert_allclose(w.liftoff, lift.max(axis=0), rtol=0, atol=0)
    assert_allclose(w.slip, slip.max(axis=0), rtol=0, atol=0)
    assert_array_equal(w.liftoff_time, T0 + np.argmax(lift, axis=0) * DT_NS)
    assert w.start == T0 and w.end == T0 + 99 * DT_NS


def test_windows_lie_on_a_grid_fixed_in_data_time(config, states):
    q = motion(250)
    out = run(config, states[0], q, [250], start=T0 + 35 * DT_NS)   # starts mid-window
    assert [w.samples for w in out] == [65, 100, 85]
    assert out[1].start == T0 + 100 * DT_NS and out[1].end == T0 + 199 * DT_NS


def test_a_state_change_inside_a_window_checks_each_part_with_its_state(config, states):
    a, b = states
    q = motion(100)
    change = T0 + 40 * DT_NS
    s = StabilityStream(len(config.elements), criteria_builder(config, 'thesis'),
                        exact=True)
    s.add_state(T0, a)
    s.add_state(change, b)
    s.add_motion(Samples(T0, DT, q), change)
    (w,) = s.poll(flush=True)
    la, sa = criteria_builder(config, 'thesis')(a).values(q[:40])
    lb, sb = criteria_builder(config, 'thesis')(b).values(q[40:])
    assert_allclose(w.liftoff, np.maximum(la.max(0), lb.max(0)), rtol=0, atol=0)
    assert_allclose(w.slip, np.maximum(sa.max(0), sb.max(0)), rtol=0, atol=0)


def test_motion_waits_for_the_state_it_names(config, states):
    s = StabilityStream(len(config.elements), criteria_builder(config, 'thesis'),
                        exact=True)
    s.add_motion(Samples(T0, DT, motion(100)), T0)
    assert s.poll() == [] and not s.idle
    s.add_state(T0, states[0])
    assert len(s.poll()) == 1 and s.idle


def test_a_lift_off_is_flagged(config, states):
    crit = criteria_builder(config, 'thesis')(states[0])
    q = np.zeros((100, 6))
    # A rigid translation along the first contact's inward normal: the part moves away
    # from that element, which lifts off (Delta_z > 0, eq. 3.1).
    q[50:, :3] = config.elements[0].normal * 1e-3
    (w,) = run(config, states[0], q, [100])
    assert w.status[0] == LIFTOFF and not w.stable
    assert w.liftoff_time[0] == T0 + 50 * DT_NS
    lift, _ = crit.values(q)
    assert lift[50:, 0].min() > 0 and lift[:50, 0].max() <= 0


def test_an_unknown_criterion_is_refused(config):
    with pytest.raises(ValueError, match='criterion'):
        criteria_builder(config, 'bogus')


def test_any_batch_length_gives_the_margins_of_200_sample_batches(config, states):
    # 12 kHz (83,333 ns: does not divide the 10 ms window; whole nanoseconds, so that
    # every batching puts the samples at the same stamps), a state change inside a window,
    # batches of 1, 137 (not a multiple of anything) and 10,000 samples.
    period = 83_333e-9
    n = 10_000
    q = motion(n, seed=3) * 1e-2
    q[4_000:4_300, 2] += 1e-4                   # lift-off (or slip) for a while
    change = T0 + int(round(5_000.5 * period * 1e9))

    def margins(sizes):
        s = StabilityStream(len(config.elements), criteria_builder(config, 'thesis'),
                            exact=True)
        s.add_state(T0, states[0])
        s.add_state(change, states[1])
        out, i = [], 0
        for size in sizes:
            stamp = T0 + int(round(i * period * 1e9))
            s.add_motion(Samples(stamp, period, q[i:i + size]), change if stamp >= change
                         else T0)
            out += s.poll()
            i += size
        assert i == n
        return out + s.poll(flush=True)

    ref = margins([200] * 50)
    assert len(ref) == 84 and sum(w.samples for w in ref) == n
    assert any(not w.stable for w in ref) and any(w.stable for w in ref)
    for sizes in ([1] * n, [137] * 72 + [136], [n]):
        got = margins(sizes)
        assert [(w.start, w.end, w.samples) for w in got] == \
            [(w.start, w.end, w.samples) for w in ref]
        for x, y in zip(got, ref, strict=True):     # to rounding (numpy's blocking)
            assert_allclose(x.liftoff, y.liftoff, rtol=1e-12, atol=1e-20)
            assert_allclose(x.slip, y.slip, rtol=1e-12, atol=1e-9)
            assert_array_equal(x.status, y.status)
            assert_array_equal(x.liftoff_time, y.liftoff_time)


@pytest.mark.parametrize('criterion', ['thesis', 'force', 'hertz'])
def test_the_compiled_windows_equal_the_per_sample_values(config, states, criterion):
    """The windows from one compiled pass per run of samples (window_margins) equal the
    windows from the values of every sample (the numpy path, kept for criteria that only
    give values()): worst values to rounding, their times, states and sample counts; with
    a state change inside a window and a period that does not divide the window."""
    build = criteria_builder(config, criterion)

    class ValuesOnly:                   # the same criteria, without window_margins
        def __init__(self, state):
            self.values = build(state).values

    period_ns = 83_333
    q = motion(3000, seed=3) * 40
    change = T0 + 1234 * period_ns + 1000      # inside a window

    def windows(criteria, sizes):
        s = StabilityStream(len(config.elements), criteria, exact=True)
        s.add_state(T0, states[0])
        s.add_state(change, states[1])
        out, i = [], 0
        for size in sizes:
            s.add_motion(Samples(T0 + round(i * period_ns), period_ns * 1e-9,
                                 q[i:i + size]), T0)
            out += s.poll()
            i += size
        return out + s.poll(flush=True)

    ref = windows(ValuesOnly, [3000])
    for sizes in ([3000], [1] * 7 + [137] * 21 + [116], [256, 257, 2487]):
        got = windows(build, sizes)
        assert len(got) == len(ref) == 25         # 250 ms in windows of 10 ms
        for g, r in zip(got, ref, strict=True):
            assert (g.start, g.end, g.samples) == (r.start, r.end, r.samples)
            for name in ('liftoff', 'slip'):
                scale = np.abs(getattr(r, name)).max()
                assert_allclose(getattr(g, name), getattr(r, name), rtol=0,
                                atol=1e-12 * scale)
            assert_array_equal(g.liftoff_time, r.liftoff_time)
            assert_array_equal(g.slip_time, r.slip_time)
            assert_array_equal(g.status, r.status)
    assert len({tuple(w.slip_time - w.start) for w in ref}) > 1     # not trivial


def test_samples_before_any_state_count_without_values_and_a_nan_is_unstable(config):
    # Exact: a batch before any fixture state waits; flushed, its window has the samples,
    # no values (-inf at stamp 0) and is stable; a NaN (a diverged prediction) in a later
    # window is its worst value, at its sample, and never a stick.
    s = StabilityStream(len(config.elements), criteria_builder(config, 'thesis'),
                        window=0.01, exact=True)
    s.add_motion(Samples(T0, DT, motion(100)))
    first, = s.poll(flush=True)
    n = len(config.elements)
    assert first.samples == 100 and first.stable
    assert_array_equal(first.liftoff, np.full(n, -np.inf))
    assert_array_equal(first.liftoff_time, np.zeros(n)) and first.slip_time.dtype == np.int64
    s.add_state(T0, FixtureStateData.of_model(FixtureModel(config)))
    q = motion(100, seed=1)
    q[40] = np.nan
    s.add_motion(Samples(T0 + 100 * DT_NS, DT, q), T0)
    (w,) = s.poll()
    assert np.all(np.isnan(w.liftoff)) and np.all(w.liftoff_time == T0 + 140 * DT_NS)
    assert np.all(w.status == LIFTOFF) and not w.stable
