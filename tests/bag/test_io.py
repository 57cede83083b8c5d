"""Every contract message through an MCAP bag: written by rosbags, read by rosbags and by
the independent mcap-ros2-support decoder, and compared with what rclpy serialised."""

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import pytest
from rclpy.serialization import deserialize_message, serialize_message
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from fixture_nodes.bag.io import fixture_typestore

from msgsamples import CONTRACT_TYPES, message_class, plain, sample


@pytest.fixture(scope='module')
def bag(tmp_path_factory):
    path = tmp_path_factory.mktemp('bag') / 'contract'
    store = fixture_typestore()
    sent = {}
    with Writer(path, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        for i, name in enumerate(CONTRACT_TYPES):
            conn = writer.add_connection(f'/test/{name.split("/")[-1]}', name, typestore=store)
            for k in range(2):
                msg = sample(name, seed=100 * i + k)
                writer.write(conn, 1_000_000_000 * (i + 1) + k, serialize_message(msg))
                sent[(name, k)] = plain(msg)
    return path, sent


def test_rosbags_reads_back_every_message(bag):
    path, sent = bag
    store = fixture_typestore()
    got = {}
    with Reader(path) as reader:
        counters: dict[str, int] = {}
        for conn, _, raw in reader.messages():
            k = counters.setdefault(conn.msgtype, 0)
            counters[conn.msgtype] += 1
            msg = store.deserialize_cdr(raw, conn.msgtype)
            got[(conn.msgtype, k)] = plain(msg)
            # rosbags' own serialiser writes what rclpy reads (padding bytes may differ).
            again = deserialize_message(bytes(store.serialize_cdr(msg, conn.msgtype)),
                                        message_class(conn.msgtype))
            assert plain(again) == got[(conn.msgtype, k)], conn.msgtype
    assert got.keys() == sent.keys()
    for key in sent:
        assert got[key] == sent[key], key


def test_mcap_ros2_decodes_every_message(bag):
    path, sent = bag
    files = list(path.glob('*.mcap'))
    assert len(files) == 1
    got = {}
    counters: dict[str, int] = {}
    with files[0].open('rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        for schema, _, _, decoded in reader.iter_decoded_messages():
            k = counters.setdefault(schema.name, 0)
            counters[schema.name] += 1
            got[(schema.name, k)] = plain(decoded)
    assert got.keys() == sent.keys()
    for key in sent:
        assert got[key] == sent[key], key
