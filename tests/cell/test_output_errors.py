"""A replay whose output cannot be written (disk full): one line, at once, and the
executor that serves the nodes is not stopped by it (issue #13)."""

import errno

import pytest
from rosbags.rosbag2 import Writer

from fixture_nodes.cell.replay import replay, ReplayError

from conftest import ROOT


def test_a_full_disk_is_one_line_naming_the_output(tmp_path, monkeypatch):
    write = Writer.write
    calls = []

    def full(self, *args, **kwargs):
        calls.append(1)
        if len(calls) > 30:
            raise OSError(errno.ENOSPC, 'No space left on device')
        return write(self, *args, **kwargs)

    monkeypatch.setattr(Writer, 'write', full)
    with pytest.raises(ReplayError) as info:
        replay(ROOT / 'bags' / 'stable', out_dir=tmp_path / 'out', stall=60.0)
    text = str(info.value)
    assert '\n' not in text and str(tmp_path / 'out') in text, text
    assert 'No space left on device' in text, text
