"""The player's coalescing of stream batches: merged only when the samples keep their
stamps, frame, period and torque presence; other messages and bad batches pass unchanged;
a coalesced replay of a committed bag gives the uncoalesced replay's outputs."""

import numpy as np
from numpy.testing import assert_array_equal
from rosbags.interfaces import Connection, ConnectionExtRosbag2

from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.player import Coalescer
from fixture_nodes.cell.replay import replay, replay_offline

from conftest import ROOT

STORE = fixture_typestore()
WRENCH = 'fixture_msgs/msg/WrenchBatch'
ACCEL = 'fixture_msgs/msg/AccelBatch'
PERIOD = 1 / 12_000
T0 = 1_000 * 10 ** 9


def conn(topic, msgtype, cid):
    return Connection(id=cid, topic=topic, msgtype=msgtype, msgdef=None, digest='',
                      msgcount=0, ext=ConnectionExtRosbag2('cdr', []), owner=None)


CW = conn('/cell/dynamometer/wrench_batch', WRENCH, 1)
CA = conn('/cell/accelerometer/accel_batch', ACCEL, 2)
CP = conn('/cell/tool/position', 'geometry_msgs/msg/PointStamped', 3)


def stamp(ns):
    return STORE.types['builtin_interfaces/msg/Time'](sec=ns // 10 ** 9, nanosec=ns % 10 ** 9)


def header(ns, frame):
    return STORE.types['std_msgs/msg/Header'](stamp=stamp(ns), frame_id=frame)


def wrench(k0, n, frame='dynamometer', torque=False, period=PERIOD, t0=T0):
    """Samples k0 .. k0 + n of one stream, stamped on its grid."""
    ns = t0 + int(round(k0 * period * 1e9))
    f = np.arange(k0, k0 + n, dtype=float)
    z = f if torque else np.zeros(0)
    msg = STORE.types[WRENCH](header=header(ns, frame), sample_period=period, force_x=f,
                              force_y=2 * f, force_z=3 * f, torque_x=z, torque_y=z,
                              torque_z=z)
    return STORE.serialize_cdr(msg, WRENCH).tobytes()


def accel(k0, n):
    ns = T0 + int(round(k0 * PERIOD * 1e9))
    a = np.arange(k0, k0 + n, dtype=float)
    msg = STORE.types[ACCEL](header=header(ns, 'accelerometer'), sample_period=PERIOD,
                             accel_x=a, accel_y=a, accel_z=a)
    return STORE.serialize_cdr(msg, ACCEL).tobytes()


def position(ns):
    msg = STORE.types['geometry_msgs/msg/PointStamped'](
        header=header(ns, 'fixture'),
        point=STORE.types['geometry_msgs/msg/Point'](x=0.0, y=0.0, z=0.0))
    return STORE.serialize_cdr(msg, 'geometry_msgs/msg/PointStamped').tobytes()


def play(items, span=0.1):
    c = Coalescer(span)
    out = [o for item in items for o in c.feed(*item)]
    return out + list(c.flush()), c


def decoded(out):
    return [(c.topic, STORE.deserialize_cdr(raw, c.msgtype)) for c, _, raw in out]


def test_contiguous_batches_merge_into_one_with_the_same_samples():
    items = []
    for k in range(0, 1200, 120):
        items += [(CW, k, wrench(k, 120)), (CA, k + 1, accel(k, 120))]
    out, c = play(items)
    msgs = decoded(out)
    assert [t for t, _ in msgs] == [CW.topic, CA.topic] and c.merged == 20
    w = msgs[0][1]
    assert_array_equal(w.force_x, np.arange(1200.0))
    assert_array_equal(w.force_z, 3 * np.arange(1200.0))
    assert w.header.stamp.sec * 10 ** 9 + w.header.stamp.nanosec == T0
    assert w.sample_period == PERIOD and len(w.torque_x) == 0
    assert_array_equal(msgs[1][1].accel_y, np.arange(1200.0))


def test_a_merged_batch_holds_at_most_the_span():
    items = [(CW, k, wrench(k, 120)) for k in range(0, 3600, 120)]
    out, _ = play(items, span=0.1)                       # 1200 samples at 12 kHz
    assert [len(m.force_x) for _, m in decoded(out)] == [1200, 1200, 1200]


def test_what_would_change_a_sample_is_never_merged():
    one_ns_late = wrench(120, 120, t0=T0 + 1)
    cases = {
        'stamp off the grid by 1 ns': one_ns_late,
        'gap of one sample': wrench(121, 120),
        'other frame': wrench(120, 120, frame='fixture'),
        'torque appears': wrench(120, 120, torque=True),
        'other period': wrench(120, 120, period=1 / 10_000, t0=T0 + 10 ** 7),
    }
    for why, second in cases.items():
        out, c = play([(CW, 0, wrench(0, 120)), (CW, 1, second)])
        assert len(out) == 2 and c.merged == 0, why
        assert out[0][2] == wrench(0, 120) and out[1][2] == second, why   # unchanged


def test_other_messages_pass_at_once_and_bad_batches_unchanged_in_order():
    bad = STORE.serialize_cdr(STORE.types[WRENCH](
        header=header(T0 + 10 ** 7, 'dynamometer'), sample_period=PERIOD,
        force_x=np.zeros(3), force_y=np.zeros(2), force_z=np.zeros(3), torque_x=np.zeros(0),
        torque_y=np.zeros(0), torque_z=np.zeros(0)), WRENCH).tobytes()
    p = position(T0 + 5 * 10 ** 6)
    items = [(CW, 0, wrench(0, 60)), (CW, 1, wrench(60, 60)), (CP, 2, p), (CW, 3, bad),
             (CW, 4, b'\x00\x01garbage')]
    out, c = play(items)
    assert out[0][0] is CP and out[0][2] == p          # not held behind the batches
    assert [raw for _, _, raw in out[2:]] == [bad, b'\x00\x01garbage']
    assert len(decoded(out[1:2])[0][1].force_x) == 120 and c.merged == 2


def test_a_batch_with_a_nan_passes_alone_so_only_it_is_rejected():
    f = np.arange(120.0, 240.0)
    f[3] = np.nan
    nan = STORE.serialize_cdr(STORE.types[WRENCH](
        header=header(T0 + int(round(120 * PERIOD * 1e9)), 'dynamometer'),
        sample_period=PERIOD, force_x=f, force_y=f, force_z=f, torque_x=np.zeros(0),
        torque_y=np.zeros(0), torque_z=np.zeros(0)), WRENCH).tobytes()
    items = [(CW, 0, wrench(0, 120)), (CW, 1, nan), (CW, 2, wrench(240, 120)),
             (CW, 3, wrench(360, 120))]
    out, c = play(items)
    assert [raw for _, _, raw in out[:2]] == [wrench(0, 120), nan]
    assert len(out) == 3 and len(decoded(out[2:])[0][1].force_x) == 240 and c.merged == 2


def test_coalesced_ros_replay_gives_the_uncoalesced_outputs():
    # clamp-drop: a fixture state change inside the merged batches.
    for name in ('clamp-drop', 'stable'):
        bag = ROOT / 'bags' / name
        plain = replay(bag, keep=True, coalesce=0.0)
        merged = replay(bag, keep=True)                   # the default: 0.1 s batches
        events = replay(bag, keep=True, executor='events')
        offline = replay_offline(bag, keep=True)
        assert len(merged.outputs.motion) * 5 <= len(plain.outputs.motion), name
        for other in (merged, events, offline):
            assert other.outputs.differences(plain.outputs) == [], name
        assert merged.windows == plain.windows > 0 and merged.samples_out == plain.samples_in
