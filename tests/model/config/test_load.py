"""Fixture configuration: the bundled thesis configs load; every kind of bad file is refused
with one line that names the key and the reason."""

import copy

import numpy as np
import pytest
import yaml

from fixture_nodes.model.config import ConfigError, load_config

from conftest import CONFIG_DIR

BUNDLED = sorted(CONFIG_DIR.glob('deng2006_*.yaml'))
CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'


def test_all_thesis_examples_are_bundled():
    names = {p.stem for p in BUNDLED}
    assert {'deng2006_ch3', 'deng2006_ch6_layout1', 'deng2006_ch6_layout2',
            'deng2006_ch7'} <= names


@pytest.mark.parametrize('path', BUNDLED, ids=lambda p: p.stem)
def test_bundled_config_loads_and_restrains(path):
    config = load_config(path)
    assert len(config.locators) == 6
    assert np.linalg.matrix_rank(config.configuration_matrix()) == 6
    for e in config.clamps:
        lo, hi = e.force_range
        assert lo <= e.force <= hi


def test_chapter3_values():
    config = load_config(CH3)
    # 300 mm Al 7075-T6 cube: 0.027 m^3 x 2700 kg/m^3.
    assert config.workpiece.mass == pytest.approx(72.9)
    assert [e.name for e in config.clamps] == ['C1', 'C2']
    assert [e.force for e in config.clamps] == [7861.0, 5527.0]
    assert config.friction_static == 0.35
    assert config.workpiece.material.youngs_modulus == 70.3e9   # written 70.3e9 in YAML
    assert config.element_types['standard'].tip_radius == pytest.approx(0.0198)


@pytest.fixture
def base():
    return yaml.safe_load(CH3.read_text().replace('e9', 'e+9').replace('e6', 'e+6'))


def refused(tmp_path, data) -> str:
    path = tmp_path / 'bad.yaml'
    path.write_text(yaml.safe_dump(data))
    with pytest.raises(ConfigError) as info:
        load_config(path)
    message = str(info.value)
    assert '\n' not in message
    assert message.startswith(str(path))
    return message


def test_unknown_key(tmp_path, base):
    base['elements'][2]['colour'] = 'red'
    msg = refused(tmp_path, base)
    assert 'elements[2] (L3).colour' in msg and 'unknown key' in msg


def test_unknown_top_level_key(tmp_path, base):
    base['fricton'] = {'static': 0.3}
    assert 'fricton: unknown key' in refused(tmp_path, base)


def test_missing_value(tmp_path, base):
    del base['materials']['al7075_t6']['youngs_modulus']
    assert 'materials.al7075_t6.youngs_modulus: missing value' in refused(tmp_path, base)


def test_missing_clamp_force(tmp_path, base):
    del base['elements'][6]['force']
    assert 'elements[6] (C1).force: missing value' in refused(tmp_path, base)


def test_normal_not_unit_length(tmp_path, base):
    base['elements'][0]['normal'] = [1.0, 0.1, 0.0]
    msg = refused(tmp_path, base)
    assert 'elements[0] (L1).normal: not a unit vector' in msg


def test_normal_pointing_out_of_the_workpiece(tmp_path, base):
    base['elements'][0]['normal'] = [-1.0, 0.0, 0.0]
    msg = refused(tmp_path, base)
    assert 'elements[0] (L1).normal' in msg and 'inward normal' in msg


def test_element_off_the_surface(tmp_path, base):
    base['elements'][3]['position'] = [-0.075, 0.075, -0.149]   # 1 mm inside the part
    msg = refused(tmp_path, base)
    assert 'elements[3] (L4).position: not on the workpiece surface' in msg
    assert '1.000 mm away' in msg


def test_layout_that_cannot_restrain(tmp_path, base):
    # Every contact on one straight line of the bottom face: the part can turn about that
    # line without moving any contact point, so [S] loses one rank even with friction.
    for i, e in enumerate(base['elements']):
        e['position'] = [-0.1 + 0.025 * i, 0.02 * i - 0.05, -0.15]
        e['normal'] = [0.0, 0.0, 1.0]
    msg = refused(tmp_path, base)
    assert 'elements: the layout cannot restrain the workpiece' in msg
    assert 'has rank 5, needs 6' in msg


def test_clamp_force_outside_range(tmp_path, base):
    base['elements'][7]['force'] = 20000.0
    assert 'elements[7] (C2).force: 20000 N is outside force_range' in refused(tmp_path, base)


def test_unknown_material_reference(tmp_path, base):
    base['workpiece']['material'] = 'unobtainium'
    assert "workpiece.material: unknown material 'unobtainium'" in refused(tmp_path, base)


def test_wrong_type(tmp_path, base):
    base['friction']['static'] = 'high'
    assert "friction.static: expected a number, got 'high'" in refused(tmp_path, base)


def test_nan_refused(tmp_path, base):
    base['gravity'] = [0.0, 0.0, float('nan')]
    assert 'gravity[2]: not a finite number' in refused(tmp_path, base)


def test_duplicate_yaml_key(tmp_path):
    path = tmp_path / 'dup.yaml'
    path.write_text(CH3.read_text() + '\nfriction: {static: 0.1}\n')
    with pytest.raises(ConfigError, match="duplicate key 'friction'"):
        load_config(path)


def test_mesh_workpiece(tmp_path, base):
    trimesh = pytest.importorskip('trimesh')
    trimesh.creation.box(extents=[0.3, 0.3, 0.3]).export(tmp_path / 'part.stl')
    data = copy.deepcopy(base)
    data['workpiece']['shape'] = {'mesh': 'part.stl'}
    path = tmp_path / 'mesh.yaml'
    path.write_text(yaml.safe_dump(data))
    config = load_config(path)
    assert config.workpiece.mass == pytest.approx(72.9)
    assert np.allclose(config.workpiece_center_of_mass(), 0.0, atol=1e-12)


def test_model_options_static_and_criterion(tmp_path, base):
    """model.static (optional, default the exact optimum) and model.criterion take the
    variants of the mechanics; anything else is refused with the choices."""
    assert load_config(CH3).model.static == 'optimum'
    base['model']['static'] = 'clamp-loads'
    base['model']['criterion'] = 'hertz'
    path = tmp_path / 'ok.yaml'
    path.write_text(yaml.safe_dump(base))
    config = load_config(path)
    assert (config.model.static, config.model.criterion) == ('clamp-loads', 'hertz')
    assert config.with_model(static='frictionless').model.static == 'frictionless'
    assert config.model.static == 'clamp-loads'              # with_model makes a copy
    base['model']['static'] = 'exact'
    msg = refused(tmp_path, base)
    assert 'model.static: must be one of optimum, clamp-loads, frictionless' in msg


def refused_file(path) -> str:
    """The one-line refusal of the file ``path`` (never a traceback of another kind)."""
    with pytest.raises(ConfigError) as info:
        load_config(path)
    message = str(info.value)
    assert '\n' not in message and message.startswith(str(path))
    return message


@pytest.mark.parametrize('seed', range(5))
def test_random_bytes_are_refused_in_one_line(tmp_path, seed):
    path = tmp_path / 'noise.yaml'
    path.write_bytes(np.random.default_rng(seed).integers(0, 256, 4000, dtype=np.uint8)
                     .tobytes())
    assert 'not UTF-8 text' in refused_file(path)


def test_latin1_text_is_refused_in_one_line(tmp_path):
    path = tmp_path / 'latin1.yaml'
    path.write_bytes(CH3.read_text().replace('name: ', 'name: Vorrichtung-\xe4', 1)
                     .encode('latin-1'))
    msg = refused_file(path)
    assert 'not UTF-8 text (byte 0xe4' in msg


def test_control_characters_are_refused_in_one_line(tmp_path):
    path = tmp_path / 'nul.yaml'
    path.write_bytes(b'name: a\x00b\n')
    assert 'line 1: invalid YAML: unacceptable character #x0000' in refused_file(path)


def test_deep_nesting_is_refused_without_recursion(tmp_path):
    path = tmp_path / 'deep.yaml'
    path.write_text('[' * 200_000 + ']' * 200_000)
    assert 'nested more than 32 deep' in refused_file(path)


def test_absurd_physical_values_are_refused(tmp_path, base):
    base['materials']['al7075_t6']['density'] = 1e300
    assert 'materials.al7075_t6.density: must be <= 100000 kg/m^3, got 1e+300' in refused(
        tmp_path, base)


def test_the_ranges_are_the_schema_table(tmp_path, base):
    # The loader's limits are RANGES of schema.py (the CLI uses the same table).
    from fixture_nodes.model.config import RANGES
    base['model'] = {'damping_ratio': RANGES['damping_ratio'].high * 1.5}
    assert 'model.damping_ratio: must be <= 1' in refused(tmp_path, base)
    base['model'] = {}
    base['operation']['spindle_speed'] = 2.0 * RANGES['spindle_speed'].high
    assert 'operation.spindle_speed: must be <= 10000 rad/s' in refused(tmp_path, base)


def test_too_many_elements_are_refused_at_once(tmp_path, base):
    # 2,000 locators used to run the static model for minutes without a word.
    from fixture_nodes.model.config import MAX_ELEMENTS
    extra = dict(base['elements'][3])
    base['elements'] = [dict(extra, name=f'X{i}') for i in range(2000)] + base['elements']
    msg = refused(tmp_path, base)
    assert f'elements: 2008 elements, more than the {MAX_ELEMENTS}' in msg
