"""The dynamic model: modal analysis, the streaming integrator against a closed form and
Newmark, the harmonic steady state, the accelerometer point acceleration (eq. 5.1)."""

import math

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.system import FixtureModel, MassState


def test_single_dof_reduction():
    # Decoupled [K], [M]: every natural frequency is sqrt(k / m) / 2 pi.
    k = np.diag([4e7, 9e7, 1e8, 2e5, 3e5, 5e5])
    m = np.diag([10.0, 10.0, 10.0, 0.1, 0.2, 0.3])
    f = dynamics.modal_analysis(k, m).frequencies
    assert_allclose(np.sort(f), np.sort(np.sqrt(np.diag(k) / np.diag(m)) / (2 * np.pi)))


def _sdof_system():
    k = np.diag([4e7, 9e7, 1e8, 2e5, 3e5, 5e5])
    m = np.diag([10.0, 10.0, 10.0, 0.1, 0.2, 0.3])
    return k, m


@pytest.mark.parametrize('kernel', dynamics.StreamingIntegrator.KERNELS)
def test_streaming_integrator_against_closed_form_sdof(kernel):
    # Undamped SDOF from rest under a ramp F0 t / T: x = F0 / (k T) (t - sin(wn t) / wn).
    # The input is linear between samples, so the integrator is exact up to rounding.
    k, m = _sdof_system()
    wn = math.sqrt(4e7 / 10.0)
    f0, dt, n = 500.0, 2e-5, 4000
    t = np.arange(n) * dt
    load = np.zeros((n, 6))
    load[:, 0] = f0 * t / t[-1]
    integ = dynamics.StreamingIntegrator(dt, kernel=kernel)
    integ.set_system(m, np.zeros((6, 6)), k)
    q, v, a = (np.vstack(x) for x in zip(*[integ.step(load[i:i + 137])
                                           for i in range(0, n, 137)], strict=True))
    exact = f0 / (4e7 * t[-1]) * (t - np.sin(wn * t) / wn)
    assert np.abs(q[:, 0] - exact).max() <= 1e-9 * np.abs(exact).max()
    acc = f0 / (10.0 * wn * t[-1]) * np.sin(wn * t)
    assert np.abs(a[:, 0] - acc).max() <= 1e-9 * np.abs(acc).max()
    assert np.abs(q[:, 1:]).max() == 0.0


def test_streaming_matches_newmark(ch3_model):
    """The streaming integrator and Newmark-beta (Richardson-extrapolated in the step size)
    agree to 1e-6 relative, and the batching does not change the streaming result."""
    k, m = ch3_model.stiffness_matrix, ch3_model.mass_matrix
    c = dynamics.modal_damping(k, m, 0.03)
    dt = 1e-4
    t = np.arange(300) * dt
    load = np.column_stack([1000 * np.sin(2 * np.pi * 166.7 * t), 400 * np.cos(900 * t),
                            200 * np.sin(2000 * t) ** 2, 30 * np.sin(1500 * t),
                            10 * np.cos(333 * t), 20 * np.sin(2 * np.pi * 500 * t)])
    integ = dynamics.StreamingIntegrator(dt)
    integ.set_system(m, c, k)
    one = integ.step(load)[0]
    integ.reset()
    parts = np.vstack([integ.step(load[i:i + 50])[0] for i in range(0, 300, 50)])
    assert_allclose(parts, one, rtol=0, atol=1e-12 * np.abs(one).max())
    coarse = dynamics.newmark(m, c, k, load, dt, substeps=40)[0]
    fine = dynamics.newmark(m, c, k, load, dt, substeps=80)[0]
    reference = (4 * fine - coarse) / 3
    scale = np.abs(reference).max(axis=0)
    assert np.all(np.abs(one - reference).max(axis=0) <= 1e-6 * scale)


def test_streaming_piecewise_constant_matrices(ch3, ch3_model):
    """A change of [M], [dM/dt] and [K] between batches: the state carries over exactly."""
    ms = ch3_model.mass_state
    later = FixtureModel(ch3, clamp_forces=[6000.0, 5000.0],
                         mass_state=MassState(ms.mass * 0.9, ms.center_of_mass,
                                              ms.inertia * 0.9, -2.0, ms.inertia * -0.02))
    dt = 1e-4
    t = np.arange(200) * dt
    load = np.column_stack([800 * np.sin(2 * np.pi * 170 * t)] * 3 + [np.zeros(200)] * 3)
    integ = ch3_model.integrator(dt)
    a = integ.step(load[:100])[0]
    integ.set_system(later.mass_matrix, later.velocity_matrix, later.stiffness_matrix)
    b = integ.step(load[100:])[0]
    stream = np.vstack((a, b))
    # Newmark over the same two segments (Richardson-extrapolated). New matrices apply from
    # the last sample of the previous batch on: the interval 99 -> 100 uses them.
    ref = []
    for sub in (40, 80):
        q1, v1, _ = dynamics.newmark(ch3_model.mass_matrix, ch3_model.velocity_matrix,
                                     ch3_model.stiffness_matrix, load[:100], dt, substeps=sub)
        q2, _, _ = dynamics.newmark(later.mass_matrix, later.velocity_matrix,
                                    later.stiffness_matrix, load[99:], dt, q0=q1[99],
                                    v0=v1[99], substeps=sub)
        ref.append(np.vstack((q1[:99], q2)))
    reference = (4 * ref[1] - ref[0]) / 3
    assert np.abs(stream - reference).max() <= 1e-6 * np.abs(reference).max()


def test_harmonic_response_is_the_steady_state(ch3_model):
    """After the transient has decayed, the integrated response equals the harmonic one."""
    k, m = ch3_model.stiffness_matrix, ch3_model.mass_matrix
    c = dynamics.modal_damping(k, m, 0.05)
    w = 2 * np.pi * 200.0
    amp = np.array([1000.0, -300.0, 200.0, 10.0, 0.0, 5.0])
    x = dynamics.harmonic_response(k, m, c, np.array([w]), amp)[0]
    dt = 2e-5
    t = np.arange(60000) * dt                       # 1.2 s: transient decays (zeta = 5 %)
    load = np.outer(np.cos(w * t), amp)
    integ = dynamics.StreamingIntegrator(dt)
    integ.set_system(m, c, k)
    q = np.vstack([integ.step(load[i:i + 5000])[0] for i in range(0, t.size, 5000)])
    steady = (np.outer(np.cos(w * t), x.real) - np.outer(np.sin(w * t), x.imag))
    tail = slice(-5000, None)
    assert_allclose(q[tail], steady[tail], atol=1e-4 * np.abs(x).max())
    # periodic_response (Fourier superposition) gives the same for a one-harmonic load.
    period = 2 * np.pi / w
    ts = np.arange(64) * period / 64
    periodic = dynamics.periodic_response(k, m, c, period, np.outer(np.cos(w * ts), amp))
    assert_allclose(periodic, np.outer(np.cos(w * ts), x.real) - np.outer(np.sin(w * ts),
                                                                          x.imag),
                    atol=1e-9 * np.abs(x).max())


def test_accelerometer_point_acceleration():
    # Spin about z at w with angular acceleration alpha: a_A = alpha x r - w^2 r (eq. 5.1).
    w, alpha = 3.0, 2.0
    r = np.array([0.1, 0.0, 0.05])
    vel = np.array([[0, 0, 0, 0, 0, w]], dtype=float)
    acc = np.array([[1.0, 0, 0, 0, 0, alpha]])
    got = dynamics.accelerometer_acceleration(r, np.zeros(3), vel, acc)[0]
    assert_allclose(got, [1.0 - w * w * 0.1, alpha * 0.1, 0.0])


def test_compiled_and_scan_kernels_agree_across_batches_and_gaps(ch3_model):
    """The compiled recursion and the numpy prefix scan give the same motion to rounding,
    with damping, uneven batches, a gap (first_interval) and new matrices between batches;
    and one long batch equals the same samples fed in pieces."""
    k, m = ch3_model.stiffness_matrix, ch3_model.mass_matrix
    c = dynamics.modal_damping(k, m, 0.04)
    dt = 1e-4
    t = np.arange(1500) * dt
    load = np.column_stack([900 * np.sin(2 * np.pi * 160 * t), 300 * np.cos(700 * t),
                            150 * np.sin(1900 * t), 20 * np.sin(1300 * t),
                            8 * np.cos(300 * t), 15 * np.sin(2 * np.pi * 450 * t)])
    cuts = [0, 1, 2, 37, 300, 301, 900, 1500]
    results = {}
    for kernel in dynamics.StreamingIntegrator.KERNELS:
        integ = dynamics.StreamingIntegrator(dt, kernel=kernel)
        integ.set_system(m, c, k)
        parts = []
        for j, (i0, i1) in enumerate(zip(cuts[:-1], cuts[1:], strict=True)):
            if j == 4:
                integ.set_system(m * 1.05, c, k * 0.9)
            parts.append(integ.step(load[i0:i1], 2.5 * dt if j == 5 else None))
        results[kernel] = [np.vstack(x) for x in zip(*parts, strict=True)]
    for got, ref in zip(results['compiled'], results['scan'], strict=True):
        assert_allclose(got, ref, rtol=0, atol=1e-11 * np.abs(ref).max())
    # One batch == pieces, compiled kernel, constant matrices.
    one = dynamics.StreamingIntegrator(dt)
    one.set_system(m, c, k)
    whole = one.step(load)
    one.reset()
    pieces = [one.step(load[i0:i1]) for i0, i1 in zip(cuts[:-1], cuts[1:], strict=True)]
    for got, ref in zip((np.vstack(x) for x in zip(*pieces, strict=True)), whole, strict=True):
        assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())


def test_streaming_integrator_rejects_bad_batches():
    k, m = _sdof_system()
    integ = dynamics.StreamingIntegrator(1e-4)
    integ.set_system(m, np.zeros((6, 6)), k)
    for bad in (np.zeros((0, 6)), np.zeros(6)):
        try:
            integ.step(bad)
        except ValueError as exc:
            assert 'batch' in str(exc)
        else:
            raise AssertionError(f'accepted a batch of shape {bad.shape}')


def test_generalized_force_is_force_and_moment_about_the_cg():
    """Q = (F, Gamma + r_m x F) (eq. 3.9), one machining point or one per sample."""
    rng = np.random.default_rng(5)
    force, torque = rng.normal(size=(7, 3)), rng.normal(size=(7, 3))
    point, cg = np.array([0.1, -0.2, 0.3]), np.array([0.01, 0.02, -0.03])
    expect = np.hstack((force, torque + np.cross(point - cg, force)))
    assert_allclose(dynamics.generalized_force(force, torque, point, cg), expect)
    points = np.tile(point, (7, 1))
    assert_allclose(dynamics.generalized_force(force, torque, points, cg), expect)
    assert_allclose(dynamics.generalized_force(force, None, point, cg)[:, 3:],
                    np.cross(point - cg, force))


def test_the_warm_up_compiles_the_signatures_a_stream_uses(ch3_model):
    """kernels.warm_up() (run when a stream is built) loads the very specialisations that
    a batch then calls: no second compilation in the first batch."""
    from fixture_nodes.model.mechanics import kernels
    kernels.warm_up()
    before = (len(kernels.modal_recursion.signatures), len(kernels.worst_margins.signatures))
    integ = dynamics.StreamingIntegrator(1e-4)
    m = ch3_model
    integ.set_system(m.mass_matrix, m.velocity_matrix, m.stiffness_matrix)
    q, _, _ = integ.step(np.ones((200, 6)))
    m.criteria().evaluate(q)
    assert min(before) >= 1
    assert (len(kernels.modal_recursion.signatures),
            len(kernels.worst_margins.signatures)) == before


@pytest.mark.parametrize('criterion', ['thesis', 'force', 'hertz'])
@pytest.mark.parametrize('zeta', [0.0, 0.04])
def test_modal_margins_are_the_streaming_integrators(ch3, criterion, zeta):
    """Modal superposition of a decoupled system (no [dM/dt], modal damping) gives the
    worst values of the streaming integrator + StabilityCriteria.evaluate: the same samples
    and states, every value to 1e-12 of the largest of its kind (a value is a difference of
    the dynamic and the static part; the parts agree to rounding), from rest."""
    model = FixtureModel(ch3, clamp_forces=[4000.0, 3000.0], damping_ratio=zeta,
                         criterion=criterion)
    dt = 1e-4
    t = np.arange(700) * dt
    load = 0.2 * np.column_stack([
        3e3 * np.sin(2 * np.pi * 390 * t) ** 2, 2e3 * np.cos(2900 * t),
        -4e3 * np.sin(2 * np.pi * 166.7 * t), 30 * np.sin(1500 * t), 10 * np.cos(333 * t),
        20 * np.sin(2 * np.pi * 500 * t)])
    assert dynamics.decoupled(model.mass_rate_matrix, zeta)
    criteria = model.criteria()
    reference = criteria.evaluate(model.integrator(dt).step(load)[0])
    modal = dynamics.modal_margins(load, dt, model.modes, zeta, criteria)
    assert np.all(reference.status == modal.status)
    for a, b in ((modal.liftoff, reference.liftoff), (modal.slip, reference.slip)):
        assert np.abs(a - b).max() <= 1e-12 * np.abs(b).max()
    assert_allclose(modal.liftoff_index, reference.liftoff_index)
    assert_allclose(modal.slip_index, reference.slip_index)


def test_modal_margins_need_a_decoupled_underdamped_system(ch3_model):
    """A mass rate ([dM/dt], eq. 3.6) or critical damping does not decouple; the modal
    evaluation refuses zeta >= 1 and a load that is not (N, 6)."""
    ms = ch3_model.mass_state
    assert not dynamics.decoupled(dynamics.mass_rate_matrix(-2.0, ms.inertia * -0.02), 0.0)
    assert not dynamics.decoupled(np.zeros((6, 6)), 1.0)
    assert dynamics.decoupled(np.zeros((6, 6)), 0.04)
    with pytest.raises(ValueError, match=r'modal damping ratios must be in \[0, 1\)'):
        dynamics.modal_margins(np.zeros((5, 6)), 1e-4, ch3_model.modes, 1.0,
                               ch3_model.criteria())
    with pytest.raises(ValueError, match='generalised forces'):
        dynamics.modal_margins(np.zeros((5, 3)), 1e-4, ch3_model.modes, 0.0,
                               ch3_model.criteria())
