"""Messages read straight from CDR bytes (ros.cdr): every field as rclpy reads it, from
the bytes of rclpy and of rosbags, in both byte orders; bytes that are not the message are
a CdrError naming the field, never another exception (a node that takes them:
test_guard.py)."""

import copy

import numpy as np
import pytest
from rclpy.serialization import deserialize_message, serialize_message

from fixture_msgs.msg import ContactMargins, WrenchBatch
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.ros import cdr

from msgsamples import CONTRACT_TYPES, message_class, plain, sample

STORE = fixture_typestore()


def _rosbags(msg, name: str, little_endian: bool = True) -> bytes:
    """The same message serialised by rosbags (no trailing bytes, zeroed padding)."""
    ours = STORE.deserialize_cdr(_trimmed(serialize_message(msg), name), name)
    return bytes(STORE.serialize_cdr(ours, name, little_endian=little_endian))


def _trimmed(data: bytes, name: str) -> bytes:
    """rclpy's bytes without the trailing alignment bytes rosbags refuses."""
    for end in range(len(data), len(data) - 8, -1):
        try:
            STORE.deserialize_cdr(data[:end], name)
            return data[:end]
        except Exception:       # noqa: BLE001, S112 - the size mismatch: one byte less
            continue
    raise AssertionError(f'rosbags reads no prefix of {name}')


@pytest.mark.parametrize('name', CONTRACT_TYPES)
def test_every_contract_message_reads_as_rclpy_reads_it(name):
    msg = sample(name, seed=7)
    cls = message_class(name)
    data = serialize_message(msg)
    expected = plain(deserialize_message(data, cls))
    read = cdr.reader(cls)
    assert plain(read(data)) == expected
    assert plain(read(_rosbags(msg, name))) == expected
    assert plain(read(_rosbags(msg, name, little_endian=False))) == expected


@pytest.mark.parametrize('name', CONTRACT_TYPES)
def test_bytes_cut_short_are_a_cdr_error_naming_a_field(name):
    msg = sample(name, seed=3)
    data = _rosbags(msg, name)
    read = cdr.reader(message_class(name))
    short = name.rsplit('/', 1)[1]
    for end in range(len(data)):
        with pytest.raises(cdr.CdrError) as error:
            read(data[:end])
        assert str(error.value).startswith(short), str(error.value)


def test_empty_sequences_take_no_alignment_and_arrays_are_views_of_the_bytes():
    w = WrenchBatch()
    w.header.frame_id = 'dynamometer'
    w.sample_period = 1 / 12000
    w.force_x, w.force_y, w.force_z = [1.5, 2.5], [3.5, 4.5], [5.5, 6.5]
    data = serialize_message(w)
    v = cdr.reader(WrenchBatch)(data)
    assert v.force_z.tolist() == [5.5, 6.5] and len(v.torque_x) == len(v.torque_z) == 0
    assert v.force_x.base is not None and not v.force_x.flags.writeable   # no copy
    assert v.header.frame_id == 'dynamometer' and v.sample_period == 1 / 12000


def test_a_view_copies_and_compares_like_a_message():
    m = sample('fixture_msgs/msg/ContactMargins', seed=1)
    read = cdr.reader(ContactMargins)
    v = read(serialize_message(m))
    shown = copy.copy(v)
    shown.liftoff = np.zeros(len(v.liftoff))
    assert v == read(serialize_message(m)) and shown != v
    assert v.liftoff.tolist() == list(m.liftoff)
    assert [t.sec for t in v.slip_time] == [t.sec for t in m.slip_time]
    assert type(v).__name__ == 'ContactMargins' and 'contact_name=' in repr(v)


@pytest.mark.parametrize('bad, field, reason', [
    (lambda d: b'\x00\x07' + d[2:], 'WrenchBatch', 'encapsulation 0007'),
    (lambda d: b'', 'WrenchBatch', 'encapsulation missing'),
    # frame_id 'dynamometer' loses its NUL: the length says 12 bytes, the 12th is 'x'
    (lambda d: d[:27] + b'x' + d[28:], 'WrenchBatch.header.frame_id', 'without its'),
    # force_x's count made 10^6: more samples than the bytes hold
    (lambda d: d[:36] + (10 ** 6).to_bytes(4, 'little') + d[40:], 'WrenchBatch.force_x',
     'needs 8000000 bytes'),
])
def test_bytes_that_are_not_the_message_are_one_reason(bad, field, reason):
    w = WrenchBatch()
    w.header.frame_id = 'dynamometer'
    w.force_x = w.force_y = w.force_z = [1.0, 2.0]
    data = serialize_message(w)
    assert data[27] == 0 and int.from_bytes(data[36:40], 'little') == 2    # the layout
    with pytest.raises(cdr.CdrError) as error:
        cdr.reader(WrenchBatch)(bad(data))
    assert error.value.field == field and reason in error.value.reason, str(error.value)
