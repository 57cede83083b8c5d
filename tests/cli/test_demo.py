"""`fixture-cell demo` as a new user runs it: the clamp-drop scenario, the alarm at the
contact that gives way, the planner's setpoints, and an MCAP that a viewer can open: every
channel decodes, the TF tree reaches every frame, all stamps are in one time base."""

import json

from mcap.reader import make_reader
from mcap_ros2.decoder import DecoderFactory
import pytest

pytestmark = pytest.mark.ros


@pytest.fixture(scope='module')
def demo(tmp_path_factory):
    import contextlib
    import io

    from fixture_nodes.cli import main
    out = tmp_path_factory.mktemp('demo')
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        assert main(['demo', '--out', str(out)]) == 0
    return out, text.getvalue()


def _messages(path):
    with open(path, 'rb') as f:
        reader = make_reader(f, decoder_factories=[DecoderFactory()])
        channels = {c.topic: c for c in reader.get_summary().channels.values()}
        decoded = list(reader.iter_decoded_messages())
    return channels, decoded


def test_demo_says_what_happened_and_what_to_open(demo):
    out, text = demo
    assert 'slip     at C4' in text and 'agrees with the ground truth' in text
    assert 'clamp planner at t = 0.5' in text and '(feasible)' in text
    assert 'What to look at' in text and 'fixture_cell.foxglove.json' in text
    assert (out / 'view.png').stat().st_size > 10_000
    layout = json.loads((out / 'fixture_cell.foxglove.json').read_text())
    assert '/cell/contacts/margins.slip[9]' in json.dumps(layout)       # C4, 10th contact


def test_demo_mcap_decodes_with_a_complete_tf_tree_in_one_time_base(demo):
    out, _ = demo
    (mcap,) = (out / 'outputs').glob('*.mcap')
    channels, decoded = _messages(mcap)
    counts = {topic: 0 for topic in channels}
    parents, frames, stamps = {}, set(), []
    for _, channel, message, msg in decoded:
        counts[channel.topic] += 1
        if channel.topic in ('/tf', '/tf_static'):
            for t in msg.transforms:
                parents[t.child_frame_id] = t.header.frame_id
                stamps.append((channel.topic, message.log_time, t.header.stamp))
        elif channel.topic == '/cell/markers':
            frames.update(m.header.frame_id for m in msg.markers)
            stamps.append((channel.topic, message.log_time, msg.markers[0].header.stamp))
        elif hasattr(msg, 'header'):
            if msg.header.frame_id:
                frames.add(msg.header.frame_id)
            stamps.append((channel.topic, message.log_time, msg.header.stamp))
    for topic in ('/tf', '/tf_static', '/cell/markers', '/cell/workpiece/mesh',
                  '/cell/contacts/margins', '/cell/workpiece/motion_batch',
                  '/cell/dynamometer/wrench_batch', '/cell/clamps/setpoints', '/diagnostics'):
        assert counts.get(topic, 0) > 0, f'{topic}: nothing recorded'
    assert all(n > 0 for n in counts.values()), counts
    # Every frame a message or marker is in reaches the fixture frame through /tf(_static).
    for frame in frames | set(parents):
        seen = frame
        for _ in range(10):
            if seen == 'fixture':
                break
            assert seen in parents, f'frame {frame!r}: no transform to fixture ({seen!r})'
            seen = parents[seen]
        assert seen == 'fixture'
    assert {'workpiece', 'dynamometer', 'accelerometer', 'contact_C4'} <= set(parents)
    # One time base: the log time of every message is its data stamp, inside the bag's span.
    data = [s.sec * 10**9 + s.nanosec for _, _, s in stamps
            if s.sec * 10**9 + s.nanosec > 0]
    lo, hi = min(data), max(data)
    assert hi - lo < 2 * 10**9              # the 1 s scenario
    for topic, log_time, stamp in stamps:
        t = stamp.sec * 10**9 + stamp.nanosec
        assert lo <= log_time <= hi, (topic, log_time)
        assert t == 0 or t == log_time or topic == '/tf_static', (topic, t, log_time)
