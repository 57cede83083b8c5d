"""Reading the contract's messages: every field checked, one reason naming it."""

from types import SimpleNamespace as NS

import numpy as np
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.stream import inputs

from conftest import CONFIG_DIR


@pytest.fixture(scope='module')
def config():
    return load_config(CONFIG_DIR / 'deng2006_ch3.yaml')


def stamp(t=1.5):
    return NS(sec=int(t), nanosec=int(round((t % 1) * 1e9)))


def wrench(n=4, frame='dynamometer', period=1e-4, **fields):
    values = dict(force_x=[1.0] * n, force_y=[2.0] * n, force_z=[3.0] * n, torque_x=[],
                  torque_y=[], torque_z=[])
    values.update(fields)
    return NS(header=NS(stamp=stamp(), frame_id=frame), sample_period=period, **values)


def test_a_good_batch(config):
    s = inputs.wrench_batch(wrench(), config)
    assert s.stamp == 1_500_000_000 and len(s) == 4 and not s.has_torque
    assert s.sample_stamps().tolist() == [1_500_000_000 + k * 100_000 for k in range(4)]


@pytest.mark.parametrize('msg, field', [
    (wrench(frame='camera'), 'header.frame_id'),
    (wrench(period=1e9), 'sample_period'),
    (wrench(period=float('nan')), 'sample_period'),
    (wrench(period=0.0), 'sample_period'),
    (wrench(force_y=[1.0, 2.0]), 'force_y'),
    (wrench(force_z=[1.0, float('nan'), 2.0, 3.0]), 'force_z'),
    (wrench(n=0), 'force_x'),
    (wrench(torque_x=[1.0] * 4, torque_y=[1.0] * 4, torque_z=[1.0] * 3), 'torque_z'),
])
def test_a_bad_batch_names_its_field(config, msg, field):
    with pytest.raises(inputs.InputError) as exc:
        inputs.wrench_batch(msg, config)
    assert exc.value.field.endswith(field), exc.value


def test_accel_batch_of_unequal_lengths():
    msg = NS(header=NS(stamp=stamp(), frame_id='accelerometer'), sample_period=1e-4,
             accel_x=[0.0] * 120, accel_y=[0.0] * 3, accel_z=[0.0] * 120)
    with pytest.raises(inputs.InputError, match='accel_y: 3 samples, accel_x has 120'):
        inputs.accel_batch(msg, 'accelerometer')


def test_clamp_state_and_mass_properties(config):
    names = [e.name for e in config.clamps]
    msg = NS(header=NS(stamp=stamp()), name=names[::-1], force=[1.0, 2.0])
    t, f = inputs.clamp_state(msg, names)
    assert f.tolist() == [2.0, 1.0]
    with pytest.raises(inputs.InputError, match='unknown'):
        inputs.clamp_state(NS(header=msg.header, name=['C9', names[0]], force=[1.0, 2.0]),
                           names)
    point = NS(x=0.0, y=0.0, z=0.0)
    mp = NS(header=NS(stamp=stamp(), frame_id='fixture'), mass=2.0, center_of_mass=point,
            inertia=np.eye(3).ravel().tolist(), mass_rate=0.0, inertia_rate=[0.0] * 9,
            machining_point=point, engagement_offset=NS(x=0.01, y=0.0, z=0.002))
    _, m = inputs.mass_properties(mp)
    assert m.state.mass == 2.0 and m.engagement.tolist() == [0.01, 0.0, 0.002]
    mp.inertia = (-np.eye(3)).ravel().tolist()
    with pytest.raises(inputs.InputError, match='positive definite'):
        inputs.mass_properties(mp)
