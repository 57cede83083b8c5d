"""The live accelerometer comparison (analysis.accel_comparison): pairing by stamp, the
running window, RMS, error and relative error against closed forms."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.analysis.accel_comparison import AccelComparator

DT = 1e-4                    # [s] 10 kHz
F = 250.0                    # [Hz] a whole number of periods in 0.1 s
T0 = 1000.0                  # [s] stamps of the first sample


def signal(t, amplitude=(1.0, 2.0, 3.0), phase=(0.0, 0.0, 0.0)):
    """(n, 3) [m/s^2]: a sine per axis, of ``amplitude`` and ``phase`` [rad]."""
    return np.asarray(amplitude) * np.sin(2 * math.pi * F * t[:, None] + np.asarray(phase))


def batches(start, stop, size, offset=0.0, **kw):
    """[(t0, (n, 3))] of the signal over samples start..stop in batches of ``size``,
    stamped ``offset`` [s] later than the sample times."""
    out = []
    for k in range(start, stop, size):
        t = T0 + (k + np.arange(min(size, stop - k))) * DT
        out.append((t[0] + offset, signal(t, **kw)))
    return out


def feed(comparator, measured, predicted, interleave=True):
    """Both streams into the comparator; the last comparison."""
    last = None
    if interleave:               # batch by batch, alternating
        order = []
        for i in range(max(len(measured), len(predicted))):
            if i < len(measured):
                order.append((comparator.add_measured, measured[i]))
            if i < len(predicted):
                order.append((comparator.add_predicted, predicted[i]))
    else:
        order = ([(comparator.add_predicted, b) for b in predicted]
                 + [(comparator.add_measured, b) for b in measured])
    for add, (t0, a) in order:
        result = add(t0, DT, a)
        last = result if result is not None else last
    return last


def test_samples_are_paired_by_stamp_not_by_batch():
    # The prediction itself as the measurement, in batches of another size and offset.
    c = AccelComparator(window=1.0)
    last = feed(c, batches(30, 730, 70), batches(0, 800, 100))
    assert last.samples == 700
    assert_allclose(last.rms_measured, last.rms_predicted, rtol=1e-12)
    assert np.all(last.rms_error == 0) and np.all(last.relative_error == 0)
    assert last.end == pytest.approx(T0 + 729 * DT, abs=1e-9)


def test_rms_and_relative_error_have_their_closed_forms():
    # Measured a sin, predicted b sin over whole periods: RMS a / sqrt 2, b / sqrt 2; error
    # |a - b| / sqrt 2; relative |a - b| / a. Axis z: predicted 90 degrees late.
    c = AccelComparator(window=0.1)
    a, b = np.array([1.0, 2.0, 3.0]), np.array([1.1, 1.0, 3.0])
    measured = batches(0, 1000, 100, amplitude=a)
    predicted = batches(0, 1000, 100, amplitude=b, phase=(0.0, 0.0, -math.pi / 2))
    last = feed(c, measured, predicted)
    # Within 0.1 s of the last pair: all 1000 samples (25 periods less one sample).
    assert last.samples == 1000 and last.window == 0.1
    assert_allclose(last.rms_measured, a / math.sqrt(2), rtol=2e-3)
    assert_allclose(last.rms_predicted, b / math.sqrt(2), rtol=2e-3)
    # z: a sin + a cos = a sqrt 2 sin(x + 45 deg), RMS a.
    expect_error = np.array([0.1 / math.sqrt(2), 1.0 / math.sqrt(2), 3.0])
    assert_allclose(last.rms_error, expect_error, rtol=2e-3)
    assert_allclose(last.relative_error, expect_error / (a / math.sqrt(2)), rtol=2e-3)


def test_the_window_keeps_the_latest_samples():
    c = AccelComparator(window=0.02)
    last = feed(c, batches(0, 1000, 100), batches(0, 1000, 100))
    # Pairs stamped within 0.02 s of the last one: 200 periods back plus the last itself.
    assert last.samples == 201
    c.window = 0.05
    t = T0 + (1000 + np.arange(100)) * DT
    c.add_measured(t[0], DT, signal(t))
    assert c.add_predicted(t[0], DT, signal(t)).samples == 301     # what was left, grown


def _assert_running_window(c, seed, batches, size, shrink_at, shrink_to, measured_first):
    """Random batches of ``size`` samples into ``c`` (measured or predicted first), the
    window shrunk to ``shrink_to`` [s] at batch ``shrink_at``: each result is the RMS over
    exactly the pairs stamped within the window of its last one."""
    rng = np.random.default_rng(seed)
    t_all, m_all, p_all = [], [], []
    for k in range(batches):
        t = (T0 + k * size * DT) + DT * np.arange(size)     # the comparator's stamps
        m, p = rng.normal(size=(size, 3)), rng.normal(size=(size, 3))
        if k == shrink_at:
            c.window = shrink_to     # shrinks: applies from this batch
        if measured_first:
            c.add_measured(t[0], DT, m)
            result = c.add_predicted(t[0], DT, p)
        else:
            c.add_predicted(t[0], DT, p)
            result = c.add_measured(t[0], DT, m)
        t_all.append(t), m_all.append(m), p_all.append(p)
        ts, ms, ps = (np.concatenate(v) for v in (t_all, m_all, p_all))
        inside = ts >= ts[-1] - c.window
        assert result.samples == inside.sum()
        assert_allclose(result.rms_measured, np.sqrt((ms[inside] ** 2).mean(axis=0)),
                        rtol=1e-12)
        assert_allclose(result.rms_predicted, np.sqrt((ps[inside] ** 2).mean(axis=0)),
                        rtol=1e-12)
        assert_allclose(result.rms_error, np.sqrt(((ms - ps)[inside] ** 2).mean(axis=0)),
                        rtol=1e-12)


def test_every_comparison_is_that_of_the_samples_in_its_window():
    # Random batches, the window trimmed mid-chunk and shrunk on the way.
    _assert_running_window(AccelComparator(window=0.031), 3, 60, 100, 30, 0.013, True)


def test_each_prediction_pairs_with_the_measured_sample_within_half_a_period():
    # Measured stamps 0.4 periods late: every predicted sample finds its own.
    near = feed(AccelComparator(window=1.0), batches(0, 200, 100, offset=0.4 * DT),
                batches(0, 200, 100))
    assert near.samples == 200
    assert_allclose(near.rms_error, 0.0, atol=1e-12)
    # 0.6 periods late: the nearest is the sample before (0.4 periods early); the first
    # predicted sample has none.
    late = feed(AccelComparator(window=1.0), batches(0, 200, 100, offset=0.6 * DT),
                batches(0, 200, 100))
    assert late.samples == 199
    shift = 2 * math.pi * F * DT                          # one sample of phase [rad]
    assert_allclose(late.rms_error, np.array([1.0, 2.0, 3.0]) * 2 * math.sin(shift / 2)
                    / math.sqrt(2), rtol=0.05)
    # A gap in the measured stream: the predictions in it are not paired.
    gap = feed(AccelComparator(window=1.0), batches(0, 100, 100) + batches(150, 250, 100),
               batches(0, 250, 50))
    assert gap.samples == 200


def test_arrival_order_of_the_two_streams_does_not_matter():
    measured, predicted = batches(30, 730, 70, amplitude=(1, 1, 1)), batches(0, 800, 100)
    together = feed(AccelComparator(0.05), measured, predicted)
    apart = feed(AccelComparator(0.05), measured, predicted, interleave=False)
    assert together.samples == apart.samples and together.end == apart.end
    assert_allclose(together.rms_error, apart.rms_error, rtol=1e-12)


def test_unmatched_samples_are_dropped():
    c = AccelComparator(window=1.0)
    # A measured batch that ends before the prediction starts is never paired.
    (t0, a), = batches(0, 100, 100)
    assert c.add_measured(t0, DT, a) is None
    (t0, a), = batches(200, 300, 100)
    assert c.add_predicted(t0, DT, a) is None
    (t0, a), = batches(200, 300, 100)
    assert c.add_measured(t0, DT, a).samples == 100


def test_a_measured_signal_of_zero_has_an_infinite_relative_error():
    c = AccelComparator(window=1.0)
    (t0, a), = batches(0, 100, 100)
    c.add_predicted(t0, DT, a)
    last = c.add_measured(t0, DT, np.zeros_like(a))
    assert np.all(np.isinf(last.relative_error))
    assert_allclose(last.rms_error, last.rms_predicted, rtol=1e-12)


@pytest.mark.parametrize('dt, accel, reason', [
    (DT, np.zeros((0, 3)), 'got'),
    (DT, np.ones((10, 2)), 'got'),
    (DT, np.full((10, 3), np.nan), 'NaN'),
    (0.0, np.ones((10, 3)), 'sample period'),
])
def test_bad_batches_are_refused_with_a_reason(dt, accel, reason):
    c = AccelComparator(window=1.0)
    with pytest.raises(ValueError, match=reason):
        c.add_measured(T0, dt, accel)
    (t0, a), = batches(0, 100, 100)
    assert c.add_predicted(t0, DT, a) is None       # nothing was queued


def test_a_long_run_of_small_chunks_keeps_exact_sums():
    # Hundreds of 7-sample chunks: the store of the chunks' sums grows and is compacted on
    # the way (~71 chunks in the window); every result is that of the samples in its window.
    _assert_running_window(AccelComparator(window=0.05), 11, 400, 7, 200, 0.0123, False)


def test_a_stream_without_partner_waits_at_most_max_wait():
    """Measured batches with no predicted stream (no dynamics node) were kept without
    limit; now a batch waits ``max_wait`` s of data, then is dropped and counted, and a
    predicted stream that starts later pairs with what still waits (the same comparison as
    from the waiting samples alone)."""
    c = AccelComparator(0.05, max_wait=0.205)
    for t0, a in batches(0, 10_000, 100):              # 1 s of measured data
        assert c.add_measured(t0, DT, a) is None
    assert c.unpaired == {'measured': 10_000 - 2_100, 'predicted': 0}
    assert len(c._measured) == 21       # the batches ending within 0.205 s of the newest
    tail = batches(9_500, 10_000, 100)              # the last 50 ms, predicted
    last = feed(c, [], tail)
    reference = feed(AccelComparator(0.05), batches(9_500, 10_000, 100), tail)
    assert last.samples == reference.samples == 500
    assert_allclose(last.rms_error, reference.rms_error, rtol=0, atol=0)
    assert c.unpaired['predicted'] == 0


def test_streams_of_different_periods_pair_each_prediction_with_its_nearest_sample():
    """Measured at 1 / DT, predicted every 1.3 DT from 0.37 DT before it, in batches of
    random sizes with gaps in the measured stream and random arrival: each comparison is
    that of every predicted sample in its window with the measured sample nearest to it
    (none when that is more than half a period away), computed sample by sample."""
    rng = np.random.default_rng(5)
    dtp, window = 1.3 * DT, 0.012
    measured, k = [], 0
    while k < 4000:
        n = int(rng.integers(20, 300))
        measured.append((T0 + k * DT, rng.normal(size=(n, 3))))
        k += n + (int(rng.integers(5, 60)) if rng.random() < 0.2 else 0)    # a gap
    predicted, k = [], 0
    while k < 3000:
        n = int(rng.integers(20, 300))
        predicted.append((T0 - 0.37 * DT + k * dtp, rng.normal(size=(n, 3))))
        k += n
    # Reference: every predicted sample, its nearest measured one (brute force).
    tm = np.concatenate([t0 + DT * np.arange(len(a)) for t0, a in measured])
    am = np.vstack([a for _, a in measured])
    tp = np.concatenate([t0 + dtp * np.arange(len(a)) for t0, a in predicted])
    ap = np.vstack([a for _, a in predicted])
    nearest = np.abs(tp[:, None] - tm[None, :]).argmin(axis=1)
    paired = np.abs(tp - tm[nearest]) < 0.5 * DT
    t_ref, m_ref, p_ref = tp[paired], am[nearest[paired]], ap[paired]
    c = AccelComparator(window)
    queue = [('m', b) for b in measured] + [('p', b) for b in predicted]
    order = rng.permutation(len(queue))
    streams = {'m': iter(b for s, b in queue if s == 'm'),
               'p': iter(b for s, b in queue if s == 'p')}
    checked = 0
    for i in order:                 # the two streams' batches in a random interleaving
        kind = queue[i][0]
        t0, a = next(streams[kind])
        result = (c.add_measured if kind == 'm' else c.add_predicted)(
            t0, DT if kind == 'm' else dtp, a)
        if result is None:
            continue
        inside = (t_ref <= result.end) & (t_ref >= result.end - window)
        assert result.samples == inside.sum() > 0
        for got, expect in ((result.rms_measured, m_ref[inside]),
                            (result.rms_predicted, p_ref[inside]),
                            (result.rms_error, m_ref[inside] - p_ref[inside])):
            assert_allclose(got, np.sqrt((expect ** 2).mean(axis=0)), rtol=1e-12)
        checked += 1
    assert checked > 20 and result.end == t_ref[-1]


def test_a_window_of_many_large_batches_grows_the_store():
    # 1200-sample batches (a coalesced replay's) in a window of ~3,500 samples, then fewer.
    _assert_running_window(AccelComparator(window=0.35), 13, 30, 1200, 20, 0.05, True)


def test_batches_of_any_memory_layout_give_the_same_comparison():
    # Fortran-ordered, strided and read-only arrays (copied for the compiled kernels).
    rng = np.random.default_rng(2)
    data = [(T0 + k * 100 * DT, rng.normal(size=(100, 3)), rng.normal(size=(100, 3)))
            for k in range(10)]

    def run(layout):
        c, last = AccelComparator(1.0), None
        for t0, m, p in data:
            c.add_measured(t0, DT, layout(m))
            last = c.add_predicted(t0, DT, layout(p))
        return last

    def read_only(a):
        a = a.copy()
        a.flags.writeable = False
        return a

    plain = run(lambda a: a)
    for layout in (np.asfortranarray, lambda a: np.repeat(a, 2, axis=1)[:, ::2], read_only,
                   lambda a: a.tolist()):
        other = run(layout)
        assert other.samples == plain.samples == 1000
        for name in ('rms_measured', 'rms_predicted', 'rms_error', 'relative_error'):
            assert np.array_equal(getattr(other, name), getattr(plain, name))


@pytest.mark.parametrize('window', [0.0, -1.0, math.nan, math.inf])
def test_a_window_that_is_not_positive_is_refused(window):
    with pytest.raises(ValueError, match='window'):
        AccelComparator(window)
    c = AccelComparator(1.0)
    with pytest.raises(ValueError, match='window'):
        c.window = window
    assert c.window == 1.0
