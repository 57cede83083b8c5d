"""validate/demo under faults (issue #13): every damaged or incomplete bag is one line
naming the file and what was wrong, a rejected batch is reported and the verdict comes,
Ctrl-C stops cleanly, output errors are one line and two runs never share an output
directory."""

import random
import shutil
import signal
import subprocess
import sys

import pytest
from rosbags.rosbag2 import Reader, StoragePlugin, Writer

from fixture_nodes.bag.io import fixture_typestore

from conftest import ROOT

BAGS = ROOT / 'bags'
NAME = 'stable'
WRENCH = '/cell/dynamometer/wrench_batch'


def _cli(*args, timeout=300):
    return subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', *map(str, args)],
                          capture_output=True, text=True, timeout=timeout)


def _beside(tmp_path, bag):
    """The sidecar and config of the committed bag beside a copy named ``bag``."""
    shutil.copy(BAGS / f'{NAME}.config.yaml', tmp_path)
    shutil.copy(BAGS / f'{NAME}.yaml', tmp_path / f'{bag}.yaml')
    return tmp_path / bag


def _rewritten(tmp_path, bag, edit=None, drop=()):
    """A copy of the committed bag with ``edit`` applied to wrench batch 51 and the topics
    ``drop`` left out."""
    store = fixture_typestore()
    dst = _beside(tmp_path, bag)
    with Reader(BAGS / NAME) as reader, \
            Writer(dst, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conns = {c.id: writer.add_connection(c.topic, c.msgtype, typestore=store,
                                             offered_qos_profiles=c.ext.offered_qos_profiles)
                 for c in reader.connections if c.topic not in drop}
        k = 0
        for conn, t, raw in reader.messages():
            if conn.id not in conns:
                continue
            if conn.topic == WRENCH:
                k += 1
                if k == 51 and edit is not None:
                    msg = store.deserialize_cdr(raw, conn.msgtype)
                    raw = store.serialize_cdr(edit(msg), conn.msgtype)
            writer.write(conns[conn.id], t, raw)
    return dst


def _damaged(tmp_path, bag, damage):
    mcap = next((BAGS / NAME).glob('*.mcap'))
    dst = _beside(tmp_path, bag)
    dst.mkdir()
    shutil.copy(BAGS / NAME / 'metadata.yaml', dst)
    (dst / mcap.name).write_bytes(damage(mcap.read_bytes()))
    return dst


def _flip(data):
    rng = random.Random(13)
    out = bytearray(data)
    for i in rng.sample(range(len(out) // 4, len(out)), 50):
        out[i] ^= 0xFF
    return bytes(out)


DAMAGE = {
    'truncated': lambda d: d[:len(d) // 2],
    'zero': lambda d: b'',
    'random': lambda d: random.Random(1).randbytes(len(d)),
    'flipped': _flip,
}


@pytest.mark.ros
@pytest.mark.parametrize('kind', sorted(DAMAGE))
def test_a_damaged_bag_is_one_line_naming_the_file(tmp_path, kind):
    bag = _damaged(tmp_path, kind, DAMAGE[kind])
    run = _cli('validate', bag)
    assert run.returncode == 2, run.stdout + run.stderr
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bag) in lines[0] and 'Traceback' not in run.stderr, \
        run.stderr
    assert 'readable' in lines[0] and 'not replayed' in lines[0], lines[0]   # how far
    if kind == 'flipped':                       # where reading stopped
        assert 'messages before it' in lines[0], lines[0]
        if 'the 0 messages' not in lines[0]:    # a flip in a record header stops at once
            assert 'at bag time' in lines[0], lines[0]


@pytest.mark.ros
def test_a_bag_without_the_wrench_topic_is_one_line(tmp_path):
    bag = _rewritten(tmp_path, 'nowrench', drop=(WRENCH,))
    run = _cli('validate', bag)
    assert run.returncode == 2 and 'Traceback' not in run.stderr
    assert run.stderr.strip() == f'fixture-cell validate: error: {bag}: no {WRENCH} ' \
        'topic: nothing to predict from'


@pytest.mark.ros
@pytest.mark.parametrize('offline', [False, True], ids=['ros', 'offline'])
def test_a_rejected_batch_is_reported_and_the_verdict_comes(tmp_path, offline):
    def nan(msg):
        msg.force_x = msg.force_x.copy()
        msg.force_x[3] = float('nan')
        return msg
    bag = _rewritten(tmp_path, 'nan51', nan)
    run = _cli('validate', *(['--offline'] if offline else []), bag)
    assert run.returncode == 0, run.stdout + run.stderr
    with Reader(bag) as reader:           # wrench batch 51, named by its stamp
        conn = next(c for c in reader.connections if c.topic == WRENCH)
        msg = [fixture_typestore().deserialize_cdr(raw, conn.msgtype)
               for _, _, raw in reader.messages(connections=[conn])][50]
    stamp = f'{msg.header.stamp.sec}.{msg.header.stamp.nanosec:09d}'
    assert f'(stamped {stamp} s) rejected: WrenchBatch.force_x: NaN/inf at sample 3' \
        in run.stdout, run.stdout
    assert '9900 motion samples out' in run.stdout and 'PASS nan51' in run.stdout


@pytest.mark.ros
def test_ctrl_c_during_validate_stops_cleanly():
    proc = subprocess.Popen(
        [sys.executable, '-m', 'fixture_nodes.cli', 'validate', '--verbose', '--rate', '0.2',
         str(BAGS / NAME)], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    lines = []
    for line in proc.stderr:             # the nodes log once they are up
        lines.append(line)
        if 'waiting for' in line:
            break
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=120)
    err = ''.join(lines) + err
    assert proc.returncode == 130, err[-3000:]
    assert 'fixture-cell validate: interrupted' in err
    assert 'Traceback' not in err and 'terminate called' not in err, err[-3000:]


def test_an_output_directory_is_held_by_one_run(tmp_path):
    from fixture_nodes.cell.outputs import OutputBusy, OutputLock
    with OutputLock(tmp_path / 'out'):
        with pytest.raises(OutputBusy, match='in use by another run'):
            OutputLock(tmp_path / 'out')
    OutputLock(tmp_path / 'out').release()      # free again


@pytest.mark.ros
def test_a_second_demo_on_the_same_output_is_refused_and_deletes_nothing(tmp_path):
    from fixture_nodes.cell.outputs import OutputLock
    out = tmp_path / 'out'
    marker = out / 'outputs' / 'theirs.mcap'
    marker.parent.mkdir(parents=True)
    marker.write_text('the other run')
    with OutputLock(out):
        run = _cli('demo', '--out', out, timeout=600)
    assert run.returncode == 2 and marker.exists(), run.stdout[-2000:] + run.stderr
    assert run.stderr.strip().startswith(f'fixture-cell demo: error: {out}: in use by '
                                         'another run (pid ')


@pytest.mark.ros
def test_an_output_that_cannot_be_written_is_one_line(tmp_path):
    blocker = tmp_path / 'file'
    blocker.write_text('not a directory')
    run = _cli('demo', '--out', blocker / 'demo')
    assert run.returncode == 2 and 'Traceback' not in run.stderr
    assert len(run.stderr.strip().splitlines()) == 1, run.stderr
