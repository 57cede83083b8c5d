"""Reading the contract's messages: every field checked, one reason naming it."""

import array
import dataclasses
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


def _as_rclpy(msg, names):
    """``msg`` with its float64[] fields ``names`` as rclpy gives them (array('d'))."""
    import array
    return NS(**{**vars(msg), **{n: array.array('d', getattr(msg, n)) for n in names}})


@pytest.mark.parametrize('fields', [{}, dict(force_y=[1.0, 2.0]),
                                    dict(force_z=[1.0, float('nan'), 2.0, float('inf')]),
                                    dict(force_x=[1.0, 2.0, 3.0, -float('inf')])])
def test_buffers_and_lists_read_the_same(config, fields):
    # The one-copy way over array('d') (or float64 ndarray) fields gives the same numbers
    # and the same reason as the field-by-field way over lists.
    names = ('force_x', 'force_y', 'force_z')
    rng = np.random.default_rng(5)
    msg = wrench(**{n: rng.normal(size=4).tolist() for n in names})
    msg = NS(**{**vars(msg), **fields})
    results = []
    for m in (msg, _as_rclpy(msg, names),
              NS(**{**vars(msg), **{n: np.asarray(getattr(msg, n)) for n in names}})):
        try:
            s = inputs.wrench_batch(m, config)
            results.append((s.values.tobytes(), s.values.flags.c_contiguous))
        except inputs.InputError as exc:
            results.append(str(exc))
    assert results[0] == results[1] == results[2]
    assert isinstance(results[0], str) == bool(fields)


def test_float32_or_strided_fields_are_not_taken_as_float64_bytes(config):
    names = ('force_x', 'force_y', 'force_z')
    base = np.arange(8.0)
    for fields in ({n: base.astype(np.float32)[:4] for n in names},
                   {n: base[::2] for n in names}):
        s = inputs.wrench_batch(NS(**{**vars(wrench()), **fields}), config)
        np.testing.assert_array_equal(s.values, np.column_stack(
            [np.asarray(fields[n], dtype=float) for n in names]) @ config.sensors[
                'dynamometer'].rotation.T)


def test_sample_stamps_of_batches_of_one_size_are_their_own():
    a = inputs.Samples(10, 1e-4, np.zeros((3, 3)))
    b = inputs.Samples(2_000, 1e-4, np.zeros((3, 3)))
    sa, sb = a.sample_stamps(), b.sample_stamps()
    assert sa.tolist() == [10, 100_010, 200_010] and sb.tolist() == [2_000, 102_000, 202_000]
    sa[0] = -1                          # the caller's own array
    assert b.sample_stamps()[0] == 2_000 and a.sample_stamps()[0] == 10


def test_a_turned_dynamometer_turns_the_wrench_an_aligned_one_leaves_it(config):
    mount = dataclasses.replace(config.sensors['dynamometer'],
                                rotation_rpy=np.array([0.0, 0.0, np.pi / 2]))   # 90 deg, z
    turned = dataclasses.replace(config, sensors={**config.sensors, 'dynamometer': mount})
    msg = wrench()
    force = np.column_stack([np.asarray(getattr(msg, n)) for n in
                             ('force_x', 'force_y', 'force_z')])
    assert np.array_equal(config.sensors['dynamometer'].rotation, np.eye(3))
    np.testing.assert_array_equal(inputs.wrench_batch(msg, config).values, force)
    np.testing.assert_allclose(inputs.wrench_batch(msg, turned).values,
                               np.column_stack((-force[:, 1], force[:, 0], force[:, 2])),
                               rtol=0, atol=1e-12 * np.abs(force).max())


def test_huge_finite_samples_are_taken_and_a_nan_among_them_named(config):
    big = np.full(4, 1.5e308)           # finite; their sum is not
    s = inputs.wrench_batch(wrench(force_x=array.array('d', big),
                                   force_y=array.array('d', big),
                                   force_z=array.array('d', -big)), config)
    np.testing.assert_array_equal(s.values, np.column_stack((big, big, -big)))
    bad = big.copy()
    bad[2] = np.nan
    with pytest.raises(inputs.InputError, match=r'force_y: NaN/inf at sample 2'):
        inputs.wrench_batch(wrench(force_x=array.array('d', big),
                                   force_y=array.array('d', bad),
                                   force_z=array.array('d', big)), config)
