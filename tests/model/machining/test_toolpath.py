"""Tool paths: the file round trip, slots."""


import numpy as np
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.model.machining.toolpath import slot_milling

from conftest import CONFIG_DIR


def test_toolpath_file_round_trip(ch3, tmp_path):
    path = tp.pocketing(ch3, np.zeros(2), np.array([0.06, 0.06]), 0.01, 0.005, 0.015)
    for name in ('p.yaml', 'p.json'):
        path.save(tmp_path / name)
        back = tp.ToolPath.load(tmp_path / name)
        assert back.digest() == path.digest()
    (tmp_path / 'bad.yaml').write_text('x: [0, 1]\n')
    with pytest.raises(ValueError, match="missing key 'tool'"):
        tp.ToolPath.load(tmp_path / 'bad.yaml')


def test_slot_without_width_is_unchanged():
    config = load_config(CONFIG_DIR / 'deng2006_ch6_layout1.yaml')
    path = slot_milling(config, 0.0, 0.01, 0.005)
    assert int(path.pass_index.max()) == 2
    assert np.all(path.x == 0.0)
