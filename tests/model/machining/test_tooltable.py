"""Tool tables (fixture_nodes.model.machining.tooltable): the bundled one and refusals."""

import math

import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.tooltable import (
    load_tool_table,
    parse_tool_table,
    ToolTableError,
)

from conftest import CONFIG_DIR


def test_bundled_table_has_the_thesis_tools():
    table = load_tool_table(CONFIG_DIR / 'programs' / 'tools.yaml')
    assert sorted(table.tools) == [1, 2, 3] and table.describe() == 'T1, T2, T3'
    for number, config in ((1, 'deng2006_ch3.yaml'), (2, 'deng2006_ch5.yaml'),
                           (3, 'deng2006_ch6_layout1.yaml')):
        assert table[number] == load_config(CONFIG_DIR / config).operation.tool


def test_defaults_of_the_optional_keys():
    table = parse_tool_table({'tools': {7: {'diameter': 0.01, 'flutes': 2}}})
    tool = table[7]
    assert (tool.id, tool.flute_length, tool.corner_radius, tool.helix_angle) == (
        'T7', 0.02, 0.0, 0.0)
    assert 7 in table and 8 not in table


@pytest.mark.parametrize('data, message', [
    ({'tools': {1: {'flutes': 2}}}, 'x.yaml: tools.1.diameter: missing value'),
    ({'tools': {1: {'diameter': -0.01, 'flutes': 2}}}, 'tools.1.diameter: must be > 0'),
    ({'tools': {1: {'diameter': 0.01, 'flutes': 2, 'corner_radius': 0.006}}},
     'tools.1.corner_radius: must be <= 0.005'),
    ({'tools': {1: {'diameter': 0.01, 'flutes': 2, 'helix_angle': math.pi}}},
     'tools.1.helix_angle: must be <='),
    ({'tools': {1: {'diameter': 0.01, 'flutes': 2, 'length': 1}}},
     'tools.1.length: unknown key'),
    ({'tools': {'one': {'diameter': 0.01, 'flutes': 2}}}, 'tools.one: expected an integer'),
    ({'tool': {}}, 'unknown key'),
])
def test_refusals_name_the_key(data, message):
    with pytest.raises(ToolTableError, match='x.yaml') as info:
        parse_tool_table(data, 'x.yaml')
    assert message in str(info.value)


def test_unreadable_and_invalid_files(tmp_path):
    with pytest.raises(ToolTableError, match='cannot read'):
        load_tool_table(tmp_path / 'none.yaml')
    bad = tmp_path / 'bad.yaml'
    bad.write_text('tools: {1: {diameter: 0.01, diameter: 0.02, flutes: 2}}\n')
    with pytest.raises(ToolTableError, match="duplicate key 'diameter'"):
        load_tool_table(bad)
