"""The fused predictor (StreamingIntegrator.predict, one compiled call per batch) against
the unfused path it replaces in the stream core: generalized_force (eq. 3.9) -> step ->
accelerometer_acceleration (eq. 5.1) -> StabilityCriteria.evaluate (eq. 3.1)."""

import numpy as np
from numpy.testing import assert_allclose, assert_array_equal
import pytest
from scipy.spatial.transform import Rotation

from fixture_nodes.model.mechanics import dynamics, kernels
from fixture_nodes.model.mechanics.stability import CRITERIA, LIFTOFF
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

DT = 1e-4
# Batch sizes: single samples, batches longer than one chunk of the kernel, one that
# crosses two chunk boundaries; the system changes before batch 3, batch 4 follows a gap.
SIZES = [1, 2, 37, 300, 1, 600, 120]
CHANGE, GAP = 3, 4


def _wrench(n: int) -> np.ndarray:
    t = np.arange(n) * DT
    return np.column_stack([900 * np.sin(2 * np.pi * 160 * t), 300 * np.cos(700 * t) + 200,
                            -400 + 150 * np.sin(1900 * t), 20 * np.sin(1300 * t),
                            8 * np.cos(300 * t), 15 * np.sin(2 * np.pi * 450 * t)])


def _models(ch3, ratio):
    """The Ch. 3 fixture before and after a state change: other clamp forces, a lighter part
    with [dM/dt] (which couples the modes); ``ratio`` the modal damping."""
    before = FixtureModel(ch3, damping_ratio=ratio)
    ms = before.mass_state
    after = FixtureModel(ch3, clamp_forces=[6000.0, 5000.0], damping_ratio=ratio,
                         mass_state=MassState(ms.mass * 0.9, ms.center_of_mass + 0.002,
                                              ms.inertia * 0.9, -2.0, ms.inertia * -0.02))
    return before, after


def _runs(ch3, ratio, criterion):
    """(fused, unfused) lists of per-batch results over SIZES."""
    before, after = _models(ch3, ratio)
    wrench = _wrench(sum(SIZES))
    sensor = (np.array([0.12, -0.05, 0.03]), Rotation.from_euler('xyz', [0.3, -0.2, 1.1])
              .as_matrix())
    fused, plain = (dynamics.StreamingIntegrator(DT) for _ in range(2))
    for integ in (fused, plain):
        integ.set_system(before.mass_matrix, before.velocity_matrix, before.stiffness_matrix)
    got, ref = [], []
    i = 0
    for j, n in enumerate(SIZES):
        model = before if j < CHANGE else after
        if j == CHANGE:
            for integ in (fused, plain):
                integ.set_system(model.mass_matrix, model.velocity_matrix,
                                 model.stiffness_matrix)
        crit = model.criteria(criterion)
        cg = model.mass_state.center_of_mass
        w = wrench[i:i + n]
        # one machining point per sample in some batches, one for the batch in the others
        point = (np.array([0.05, 0.02, 0.06]) if j % 2 else
                 np.column_stack([np.linspace(-0.05, 0.05, n), np.full(n, 0.02),
                                  np.full(n, 0.06)]))
        if j == 2:
            w = w[:, :3]                       # no torque
        gap = 2.5 * DT if j == GAP else None
        p = fused.predict(w, point, cg, gap, criteria=crit, sensor=sensor)
        load = model.generalized_force(w[:, :3], w[:, 3:] if w.shape[1] == 6 else None, point)
        q, v, a = plain.step(load, gap)
        acc = dynamics.accelerometer_acceleration(sensor[0], cg, v, a) @ sensor[1]
        got.append((p.motion, p.velocity, p.acceleration, p.accelerometer, p.margins))
        ref.append((q, v, a, acc, crit.evaluate(q)))
        i += n
    return got, ref


@pytest.mark.parametrize('criterion', CRITERIA)
@pytest.mark.parametrize('ratio', [0.04, 1.5], ids=['damped', 'overdamped'])
def test_fused_predictor_equals_the_unfused_path(ch3, criterion, ratio):
    """Motion, velocity, acceleration, accelerometer signal and margins (worst values,
    their sample indices, states) of every batch agree to 1e-12 of their magnitude, across
    a change of the system matrices, a gap, batches of 1 .. 600 samples (chunk edges),
    with and without torque and with one or per-sample machining points; for every
    criterion form, with oscillatory (6 modes integrated) and overdamped (12) modes."""
    got, ref = _runs(ch3, ratio, criterion)
    for field in range(4):
        scale = max(np.abs(r[field]).max() for r in ref)
        assert scale > 0
        for g, r in zip(got, ref, strict=True):
            assert_allclose(g[field], r[field], rtol=0, atol=1e-12 * scale)
    for name in ('liftoff', 'slip'):
        scale = max(np.abs(getattr(r[4], name)).max() for r in ref)
        for g, r in zip(got, ref, strict=True):
            assert_allclose(getattr(g[4], name), getattr(r[4], name), rtol=0,
                            atol=1e-12 * scale)
            assert_array_equal(getattr(g[4], name + '_index'), getattr(r[4], name + '_index'))
    for g, r in zip(got, ref, strict=True):
        assert_array_equal(g[4].status, r[4].status)
    # the margins were not trivially equal: the worst slip moves between batches
    assert len({tuple(r[4].slip_index) for r in ref}) > 2


def test_fused_predictor_without_derivatives_and_criteria(ch3):
    """derivatives=False forms q alone (same q and margins, the state carried as well);
    without criteria no margins are formed."""
    model, _ = _models(ch3, 0.04)
    wrench = _wrench(900)
    point, cg, crit = np.array([0.05, 0.02, 0.06]), model.mass_state.center_of_mass, \
        model.criteria()
    full, short = model.integrator(DT), model.integrator(DT)
    for i0, i1 in ((0, 300), (300, 301), (301, 900)):
        a = full.predict(wrench[i0:i1], point, cg, criteria=crit)
        b = short.predict(wrench[i0:i1], point, cg, derivatives=False, criteria=crit)
        assert b.velocity is None and b.acceleration is None and b.accelerometer is None
        scale = np.abs(a.motion).max()
        assert_allclose(b.motion, a.motion, rtol=0, atol=1e-12 * scale)
        assert_array_equal(b.margins.slip_index, a.margins.slip_index)
        assert_allclose(short.state, full.state, rtol=0,
                        atol=1e-12 * np.abs(full.state).max())
    assert full.predict(wrench[:5], point, cg).margins is None


def test_a_nan_sample_is_never_a_stick(ch3_model):
    """A NaN in the wrench (a diverged input) makes every margin a lift-off, as on the
    unfused path (never a stick)."""
    wrench = _wrench(50)
    wrench[20, 1] = np.nan
    cg = ch3_model.mass_state.center_of_mass
    got = ch3_model.integrator(DT).predict(wrench, np.zeros(3), cg,
                                           criteria=ch3_model.criteria()).margins
    q, _, _ = ch3_model.integrator(DT).step(ch3_model.generalized_force(
        wrench[:, :3], wrench[:, 3:], np.zeros(3)))
    ref = ch3_model.criteria().evaluate(q)
    assert np.all(got.status == LIFTOFF)
    assert_array_equal(got.status, ref.status)
    assert_array_equal(got.liftoff_index, ref.liftoff_index)


def test_predict_checks_its_inputs(ch3_model):
    integ = ch3_model.integrator(DT)
    cg = ch3_model.mass_state.center_of_mass
    for bad in (np.zeros((0, 6)), np.zeros(6), np.zeros((4, 5))):
        with pytest.raises(ValueError, match='batch'):
            integ.predict(bad, np.zeros(3), cg)
    with pytest.raises(ValueError, match='machining points'):
        integ.predict(np.zeros((4, 6)), np.zeros((3, 3)), cg)
    with pytest.raises(ValueError, match='derivatives'):
        integ.predict(np.zeros((4, 6)), np.zeros(3), cg, derivatives=False,
                      sensor=(np.zeros(3), np.eye(3)))
    with pytest.raises(RuntimeError, match='set_system'):
        dynamics.StreamingIntegrator(DT).predict(np.zeros((4, 6)), np.zeros(3), cg)


def test_predict_takes_views_without_a_new_compilation(ch3_model):
    """Strided, broadcast and read-only inputs (message views) use the one compiled
    signature: no compilation in a batch."""
    integ = ch3_model.integrator(DT)
    cg = ch3_model.mass_state.center_of_mass
    wide = _wrench(100)
    wide = np.hstack((wide, wide))[:, ::2]            # strided columns
    point = np.broadcast_to(np.array([0.05, 0.02, 0.06]), (100, 3))   # read-only, stride 0
    ro = _wrench(100)
    ro.flags.writeable = False
    integ.predict(wide, point, cg, criteria=ch3_model.criteria())
    integ.predict(ro, point[0], cg)
    assert len(kernels.predict.signatures) == 1
