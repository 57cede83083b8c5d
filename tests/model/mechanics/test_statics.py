"""Fixture mechanics against closed forms and cross-checks (thesis Chapter 3)."""

import dataclasses
import json
import math
import subprocess
import sys

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy import optimize

from fixture_nodes.model.config import load_config, Material
from fixture_nodes.model.kinematics import configuration_matrix, contact_frame
from fixture_nodes.model.machining.machining_point import MachiningPointTrack
from fixture_nodes.model.machining.milling import (
    CuttingCoefficients,
    milling_forces,
    MillingCondition,
)
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.contact import (
    contact_radius,
    ContactLaw,
    effective_modulus,
    element_stiffness,
    hertz_deformation,
    hertz_stiffness,
    mindlin_stiffness,
    tangential_compliance_factor,
    yield_force,
)
from fixture_nodes.model.mechanics.stability import LIFTOFF, StabilityCriteria, STICK
from fixture_nodes.model.mechanics.statics import (
    complementary_energy,
    solve_static,
    solve_static_kkt,
    StaticModelError,
)
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

from conftest import CONFIG_DIR

CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
STEEL = Material('steel', 201e9, 0.296)
ALU = Material('al', 70.3e9, 0.354, 2700.0, 500e6)


@pytest.fixture(scope='module')
def ch3():
    return load_config(CH3)


@pytest.fixture(scope='module')
def ch3_model(ch3):
    return FixtureModel(ch3)


# --- contact mechanics -----------------------------------------------------------------


def test_hertz_against_textbook_relations():
    # Sphere (R = 19.8 mm steel) on flat aluminium: delta = a^2 / R, k = 2 E* a,
    # mean pressure P / (pi a^2) = (2/3) p0 with p0 = (6 P E*^2 / pi^3 R^2)^(1/3).
    e_star = effective_modulus(ALU, STEEL)
    assert e_star == pytest.approx(1.0 / ((1 - 0.354 ** 2) / 70.3e9 + (1 - 0.296 ** 2) / 201e9))
    r, p = 0.0198, 5000.0
    a = contact_radius(p, r, e_star)
    assert hertz_deformation(p, r, e_star) == pytest.approx(a * a / r, rel=1e-12)
    assert hertz_stiffness(p, r, e_star) == pytest.approx(2.0 * e_star * a, rel=1e-12)
    p0 = (6 * p * e_star ** 2 / (math.pi ** 3 * r ** 2)) ** (1 / 3)
    assert p / (math.pi * a * a) == pytest.approx(2 / 3 * p0, rel=1e-12)
    # Stiffness is the derivative of the load-deflection curve.
    dp = 1e-3
    slope = 2 * dp / (hertz_deformation(p + dp, r, e_star) - hertz_deformation(p - dp, r, e_star))
    assert hertz_stiffness(p, r, e_star) == pytest.approx(slope, rel=1e-6)


def test_mindlin_identical_materials():
    # For identical bodies k_t = 8 a G / (2 (2 - nu)) = 4 G a / (2 - nu) (Johnson 1985, 7.2).
    g = tangential_compliance_factor(STEEL, STEEL)
    e_star = effective_modulus(STEEL, STEEL)
    a = contact_radius(1000.0, 0.01, e_star)
    kt = mindlin_stiffness(1000.0, 0.01, e_star, g)
    assert kt == pytest.approx(4 * STEEL.shear_modulus * a / (2 - STEEL.poisson_ratio))


def test_yield_force_is_where_mean_pressure_reaches_yield():
    e_star = effective_modulus(ALU, STEEL)
    p = yield_force(ALU.yield_strength, 0.0198, e_star)
    a = contact_radius(p, 0.0198, e_star)
    assert p / (math.pi * a * a) == pytest.approx(ALU.yield_strength, rel=1e-12)


def test_element_stiffness_short_and_long(ch3):
    t = ch3.element_types['standard']
    d, length = t.body.diameter, t.body.length
    g, e = t.material.shear_modulus, t.material.youngs_modulus
    area = math.pi * d * d / 4
    k = element_stiffness(t)                          # l/d = 0.75: short (shear)
    assert_allclose(k, [3 * g * area / (4 * length)] * 2 + [e * area / length])
    long = dataclasses.replace(t, body=dataclasses.replace(t.body, length=4 * d))
    kl = element_stiffness(long)
    assert kl[0] == pytest.approx(3 * e * math.pi * d ** 4 / 64 / (4 * d) ** 3)


# --- kinematics ------------------------------------------------------------------------


@pytest.mark.parametrize('normal', [[1, 0, 0], [0, 0, -1], [0.6, 0.8, 0], [1, 1e-9, 0],
                                    [0.577, 0.577, 0.578]])
def test_contact_frame_orthonormal_right_handed(normal):
    n = np.asarray(normal, dtype=float)
    n /= np.linalg.norm(n)
    frame = contact_frame(n)
    assert_allclose(frame.T @ frame, np.eye(3), atol=1e-12)
    assert np.linalg.det(frame) == pytest.approx(1.0)
    assert_allclose(frame[:, 2], n, atol=1e-12)


def test_configuration_matrix_is_rigid_body_kinematics(ch3):
    rng = np.random.default_rng(1)
    cg = np.array([0.01, -0.02, 0.03])
    s = configuration_matrix(ch3.positions, ch3.normals, cg)
    q = rng.normal(size=6) * 1e-5
    d = (s.T @ q).reshape(-1, 3)
    for i, e in enumerate(ch3.elements):
        u = q[:3] + np.cross(q[3:], e.position - cg)     # small-motion displacement
        assert_allclose(d[i], contact_frame(e.normal).T @ u, atol=1e-18)


# --- statics ---------------------------------------------------------------------------


def _static_inputs(config, **kw):
    law = ContactLaw.from_config(config)
    s = config.configuration_matrix()
    mask = np.array([e.is_clamp for e in config.elements])
    clamps = kw.get('clamps', np.array([e.force for e in config.clamps]))
    weight = config.workpiece.mass * np.asarray(kw.get('gravity', config.gravity))
    return s, law, mask, clamps, weight


def test_static_equilibrium_and_constraints(ch3_model):
    st = ch3_model.static
    s = ch3_model.configuration
    wrench = np.concatenate((ch3_model.mass_state.mass * ch3_model.config.gravity, np.zeros(3)))
    residual = np.linalg.norm(s @ st.forces + wrench)
    assert residual <= 1e-6 * st.applied_load
    assert st.relative_residual <= 1e-6
    assert np.all(st.normal_force >= 0)
    assert np.all(st.friction_utilisation <= 1 + 1e-6)
    assert_allclose(st.normal_force[ch3_model.clamp_mask], [7861.0, 5527.0])


def test_static_cross_check_with_second_solver(ch3):
    """SLSQP against scipy's trust-constr (interior point) on the same convex programme."""
    s, law, mask, clamps, weight = _static_inputs(ch3)
    ref = solve_static(s, law, mask, clamps, weight, ch3.friction_static, yield_limit=False)
    n = len(ch3.elements)
    free = np.setdiff1d(np.arange(3 * n), 3 * np.flatnonzero(mask) + 2)
    wrench = np.concatenate((weight, np.zeros(3)))

    def full(z):                                                # kN
        f = np.zeros(3 * n)
        f[free] = z
        f[3 * np.flatnonzero(mask) + 2] = clamps / 1e3
        return f

    def energy(z):
        return complementary_energy(full(z) * 1e3, law) * 1e3     # kN in, mJ out

    fixed = 3 * np.flatnonzero(mask) + 2
    b = (s[:, fixed] @ clamps + wrench) / 1e3                   # kN: S_free z + b = 0
    cons = [optimize.LinearConstraint(s[:, free], -b, -b)]
    cone = optimize.NonlinearConstraint(
        lambda z: ch3.friction_static * full(z).reshape(-1, 3)[:, 2]
        - np.hypot(*full(z).reshape(-1, 3)[:, :2].T), 0.0, np.inf)
    bounds = optimize.Bounds([0 if k % 3 == 2 else -np.inf for k in free], np.inf)
    # Start strictly inside: the reference shrunk towards pure normal forces.
    z0 = (ref.forces / 1e3)[free]
    res = optimize.minimize(energy, z0 * 0.98 + 0.02 * np.abs(z0), method='trust-constr',
                            constraints=[*cons, cone], bounds=bounds,
                            options={'gtol': 1e-10, 'xtol': 1e-12, 'maxiter': 3000})
    other = full(res.x) * 1e3
    assert energy(res.x) == pytest.approx(ref.complementary_energy * 1e3, rel=1e-6)
    assert_allclose(other.reshape(-1, 3)[:, 2], ref.normal_force, rtol=2e-3, atol=1.0)


def test_static_cross_check_kkt_formulation(ch3):
    """With friction high enough that no cone is active, Newton on the KKT conditions
    (compatibility of deformations with a rigid-body displacement) gives the same forces."""
    s, law, mask, clamps, weight = _static_inputs(ch3)
    ref = solve_static(s, law, mask, clamps, weight, 5.0, yield_limit=False)
    assert np.all(ref.friction_utilisation < 0.99)
    forces, displacement = solve_static_kkt(s, law, mask, clamps, weight, ref.forces * 1.05)
    assert_allclose(forces, ref.forces, rtol=1e-5, atol=1e-3 * clamps.max() * 1e-3)
    # The multipliers are the static displacement: -[S]^T q_s is the deformation of every
    # locator component (contact + element springs in series); normally the Hertz approach
    # less the coupling d/dP of the Mindlin energy, g |Q|^2 / (48 a P).
    deformation = ref.contact_deformation + ref.element_deformation
    p = ref.normal_force
    a = contact_radius(p, law.radius, law.modulus)
    q2 = np.sum(ref.tangential_force ** 2, axis=1)
    deformation[:, 2] -= law.compliance_factor * q2 / (48 * a * p)
    d = (s.T @ displacement).reshape(-1, 3)
    locators = ~mask
    assert_allclose(-d[locators], deformation[locators], rtol=1e-5, atol=1e-11)


def test_symmetric_layout_gives_symmetric_forces():
    # A cube whose layout and loads are mirror-symmetric about the x-z plane (y -> -y):
    # the unique optimum is symmetric too, so L_a/L_b and L_d/L_e carry equal forces.
    data = {
        'name': 'sym', 'gravity': [0, 0, -9.81],
        'materials': {'al': {'density': 2700.0, 'youngs_modulus': 70.3e9,
                             'poisson_ratio': 0.354, 'yield_strength': 5e8},
                      'st': {'youngs_modulus': 201e9, 'poisson_ratio': 0.296}},
        'workpiece': {'material': 'al', 'shape': {'box': {'size': [0.2, 0.2, 0.2]}}},
        'friction': {'static': 0.3},
        'element_types': {'t': {'material': 'st', 'tip_radius': 0.02,
                                'body': {'shape': 'cylinder', 'diameter': 0.04,
                                         'length': 0.03}}},
        'elements': [
            {'name': 'La', 'role': 'locator', 'type': 't', 'position': [0.05, 0.06, -0.1],
             'normal': [0, 0, 1]},
            {'name': 'Lb', 'role': 'locator', 'type': 't', 'position': [0.05, -0.06, -0.1],
             'normal': [0, 0, 1]},
            {'name': 'Lc', 'role': 'locator', 'type': 't', 'position': [-0.07, 0.0, -0.1],
             'normal': [0, 0, 1]},
            {'name': 'Ld', 'role': 'locator', 'type': 't', 'position': [-0.1, 0.05, 0.0],
             'normal': [1, 0, 0]},
            {'name': 'Le', 'role': 'locator', 'type': 't', 'position': [-0.1, -0.05, 0.0],
             'normal': [1, 0, 0]},
            {'name': 'C4', 'role': 'clamp', 'type': 't', 'position': [0.0, 0.1, 0.0],
             'normal': [0, -1, 0], 'force': 1000.0, 'force_range': [0, 5000]},
            {'name': 'C1', 'role': 'clamp', 'type': 't', 'position': [0.0, 0.0, 0.1],
             'normal': [0, 0, -1], 'force': 3000.0, 'force_range': [0, 5000]},
            {'name': 'C2', 'role': 'clamp', 'type': 't', 'position': [0.1, 0.0, 0.0],
             'normal': [-1, 0, 0], 'force': 2000.0, 'force_range': [0, 5000]},
            {'name': 'C3', 'role': 'clamp', 'type': 't', 'position': [0.0, -0.1, 0.0],
             'normal': [0, 1, 0], 'force': 1000.0, 'force_range': [0, 5000]},
        ],
        'sensors': {'dynamometer': {'frame_id': 'dyn'}},
        'model': {'yield_limit': False},
    }
    from fixture_nodes.model.config import parse_config
    model = FixtureModel(parse_config(data))
    p = model.static.normal_force
    assert p[0] == pytest.approx(p[1], rel=1e-5)
    assert p[3] == pytest.approx(p[4], rel=1e-5)
    assert p[0] != pytest.approx(p[2], rel=1e-3)      # not trivially equal everywhere


def test_clamps_that_cannot_hold_the_part_are_an_error(ch3):
    # Gravity pointing away from the bottom locators: only friction at the side contacts
    # can carry the weight, and with mu = 0.01 and 100 N clamps it cannot.
    s, law, mask, clamps, weight = _static_inputs(ch3, clamps=np.array([100.0, 100.0]),
                                                  gravity=[0, 0, 9.81])
    with pytest.raises(StaticModelError, match='clamps cannot hold the workpiece'):
        solve_static(s, law, mask, clamps, weight, 0.01, [e.name for e in ch3.elements],
                     yield_limit=False)


def test_yield_exceeded_is_an_error(ch3):
    with pytest.raises(StaticModelError, match='yield exceeded at C1'):
        FixtureModel(ch3, yield_limit=True)


# --- stiffness, inertia, modes ---------------------------------------------------------


def test_mass_matrix_and_modes_orthogonal(ch3_model):
    m, k = ch3_model.mass_matrix, ch3_model.stiffness_matrix
    assert m[0, 0] == pytest.approx(72.9)
    assert m[3, 3] == pytest.approx(72.9 * (0.09 + 0.09) / 12)
    phi = ch3_model.modes.shapes
    assert_allclose(phi.T @ m @ phi, np.eye(6), atol=1e-10)
    omega2 = ch3_model.modes.angular ** 2
    assert_allclose(phi.T @ k @ phi, np.diag(omega2), rtol=1e-9, atol=1e-6 * omega2.max())


def test_stiffness_matrix_is_s_kc_st(ch3_model):
    s, kc = ch3_model.configuration, ch3_model.local_stiffness.ravel()
    assert_allclose(ch3_model.stiffness_matrix, s @ np.diag(kc) @ s.T, rtol=1e-12)


def test_single_dof_reduction():
    # Decoupled [K], [M]: every natural frequency is sqrt(k / m) / 2 pi.
    k = np.diag([4e7, 9e7, 1e8, 2e5, 3e5, 5e5])
    m = np.diag([10.0, 10.0, 10.0, 0.1, 0.2, 0.3])
    f = dynamics.modal_analysis(k, m).frequencies
    assert_allclose(np.sort(f), np.sort(np.sqrt(np.diag(k) / np.diag(m)) / (2 * np.pi)))


def test_clamp_force_increase_raises_every_natural_frequency(ch3, ch3_model):
    stiffer = FixtureModel(ch3, clamp_forces=ch3_model.clamp_forces * 1.5)
    assert np.all(stiffer.natural_frequencies > ch3_model.natural_frequencies)


def test_less_mass_raises_frequencies(ch3, ch3_model):
    ms = ch3_model.mass_state
    lighter = MassState(ms.mass * 0.6, ms.center_of_mass, ms.inertia * 0.6)
    model = FixtureModel(ch3, mass_state=lighter)
    assert np.all(model.natural_frequencies > ch3_model.natural_frequencies)


# --- integrators -----------------------------------------------------------------------


def _sdof_system():
    k = np.diag([4e7, 9e7, 1e8, 2e5, 3e5, 5e5])
    m = np.diag([10.0, 10.0, 10.0, 0.1, 0.2, 0.3])
    return k, m


def test_streaming_integrator_against_closed_form_sdof():
    # Undamped SDOF from rest under a ramp F0 t / T: x = F0 / (k T) (t - sin(wn t) / wn).
    # The input is linear between samples, so the integrator is exact up to rounding.
    k, m = _sdof_system()
    wn = math.sqrt(4e7 / 10.0)
    f0, dt, n = 500.0, 2e-5, 4000
    t = np.arange(n) * dt
    load = np.zeros((n, 6))
    load[:, 0] = f0 * t / t[-1]
    integ = dynamics.StreamingIntegrator(dt)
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


# --- stability criteria ----------------------------------------------------------------


def test_criteria_at_rest(ch3_model):
    st = ch3_model.static
    k = ch3_model.local_stiffness
    rest = np.zeros((1, 6))
    thesis = ch3_model.criteria('thesis').evaluate(rest)
    assert_allclose(thesis.liftoff, -st.contact_deformation[:, 2])
    expect = (np.hypot(k[:, 0] * st.contact_deformation[:, 0],
                       k[:, 1] * st.contact_deformation[:, 1])
              - ch3_model.friction * k[:, 2] * st.contact_deformation[:, 2])
    assert_allclose(thesis.slip, expect)
    force = ch3_model.criteria('force').evaluate(rest)
    assert_allclose(force.slip, np.hypot(*st.tangential_force.T)
                    - ch3_model.friction * st.normal_force, atol=1e-6)
    assert_allclose(force.liftoff, -st.normal_force / k[:, 2])


def test_liftoff_when_motion_exceeds_static_deformation(ch3_model):
    # Move the part along +z (away from the bottom locators L4-L6) by more than their
    # static deformation: they lift off, and exactly at the predicted displacement.
    crit = ch3_model.criteria('thesis')
    delta = ch3_model.static.contact_deformation[3:6, 2]
    below = crit.evaluate(np.array([[0, 0, 0.99 * delta.min(), 0, 0, 0]]))
    above = crit.evaluate(np.array([[0, 0, 1.01 * delta.max(), 0, 0, 0]]))
    assert np.all(below.liftoff[3:6] < 0)
    assert np.all(above.liftoff[3:6] > 0)
    assert np.all(above.status[3:6] == LIFTOFF)
    assert above.status[0] != LIFTOFF and not above.stable


def test_criteria_window_takes_the_worst_sample(ch3_model):
    crit = ch3_model.criteria()
    q = np.zeros((5, 6))
    q[3, 2] = 1e-3                            # one sample far off: the window is unstable
    m = crit.evaluate(q)
    assert m.liftoff_index[3] == 3 and m.status[3] == LIFTOFF
    calm = crit.evaluate(np.zeros((5, 6)))
    assert np.all(calm.status == STICK) and calm.stable


def test_unknown_criterion(ch3_model):
    with pytest.raises(ValueError, match='criterion must be one of'):
        StabilityCriteria(ch3_model.configuration, ch3_model.static,
                          ch3_model.local_stiffness, 0.3, 'heuristic')


# --- milling forces --------------------------------------------------------------------


def _tool(helix=0.0, flutes=4):
    from fixture_nodes.model.config import Tool
    return Tool('t', 0.0254, 0.05, 0.0, flutes, helix)


def test_mean_milling_force_closed_form():
    """Mean force over a tooth period against the integrals of the linear edge-force model
    (Altintas 2000, eq. 2.33): zero helix, down milling, half immersion."""
    coef = CuttingCoefficients(700e6, 200e6, 150e6, 20e3, 15e3, 1e3)
    cond = MillingCondition(_tool(), 300.0, 1e-4, 0.0127, 0.004, 'down',
                            np.array([1.0, 0, 0]), coefficients=coef)
    t = np.arange(20000) * cond.tooth_period * 4 / 20000
    force, _ = milling_forces(cond, t, slices=1)
    st, ex = cond.engagement
    n, ap, ft = 4, 0.004, 1e-4

    def integral(fn):
        return fn(ex) - fn(st)
    s_sc = integral(lambda p: np.sin(p) ** 2 / 2)                   # int sin cos
    s_ss = integral(lambda p: p / 2 - np.sin(2 * p) / 4)            # int sin^2
    s_c, s_s = integral(np.sin), integral(lambda p: -np.cos(p))     # int cos, int sin
    k = n * ap / (2 * np.pi)
    feed = k * (coef.ktc * ft * s_sc + coef.kte * s_c + coef.krc * ft * s_ss + coef.kre * s_s)
    cross = k * (-coef.ktc * ft * s_ss - coef.kte * s_s + coef.krc * ft * s_sc + coef.kre * s_c)
    axial = k * (coef.kac * ft * (-integral(np.cos)) + coef.kae * (ex - st))
    mean = force.mean(axis=0)
    frame = cond.frame()
    assert_allclose(frame.T @ mean, [feed, cross, axial], rtol=2e-3)


def test_helix_does_not_change_the_mean_force():
    base = MillingCondition(_tool(0.0), 300.0, 1e-4, 0.0127, 0.005)
    helix = dataclasses.replace(base, tool=_tool(math.radians(30)))
    t = np.arange(8000) * base.tooth_period * 4 / 8000
    assert_allclose(milling_forces(helix, t, 32)[0].mean(axis=0),
                    milling_forces(base, t, 32)[0].mean(axis=0), rtol=1e-3, atol=1e-3)


def test_runout_makes_flutes_unequal():
    base = MillingCondition(_tool(), 300.0, 1e-4, 0.0254, 0.005, 'up')
    run = dataclasses.replace(base, runout=20e-6)
    t = np.arange(4000) * base.tooth_period * 4 / 4000
    f0 = np.linalg.norm(milling_forces(base, t)[0], axis=1).reshape(4, -1).max(axis=1)
    f1 = np.linalg.norm(milling_forces(run, t)[0], axis=1).reshape(4, -1).max(axis=1)
    assert np.ptp(f0) < 1e-6 * f0.max() < np.ptp(f1)


# --- CLI -------------------------------------------------------------------------------


def run_cli(*args):
    return subprocess.run([sys.executable, '-m', 'fixture_nodes.cli', *args],
                          capture_output=True, text=True, timeout=120)


def test_machining_point_follows_the_tool(ch3):
    """M(t) = tool tip + the offset of Fig. 3.5, turned with the direction of travel."""
    cond = MillingCondition.from_operation(ch3.operation)
    track = MachiningPointTrack(cond, max_extrapolation=0.05)
    feed = np.array([1.0, 0.0, 0.0])             # across the config's feed direction
    offset = dataclasses.replace(cond, feed_direction=feed).machining_point_offset()
    assert not np.allclose(offset, cond.machining_point_offset())
    tip0, speed = np.array([0.01, 0.2, 0.05]), 0.1          # [m], [m/s]
    for k in range(11):                                      # 250 Hz for 40 ms
        assert track.add(1.0 + k * 0.004, tip0 + speed * k * 0.004 * feed)
    assert not track.add(1.0, tip0)                          # not after the previous one
    t = 1.0 + np.array([0.0, 0.001, 0.0217, 0.04])
    assert_allclose(track.at(t), tip0 + np.outer(speed * (t - 1.0), feed) + offset,
                    atol=1e-12)
    # Ahead of the reports: extrapolated with the last velocity for 50 ms, then held.
    late = track.at(np.array([1.06, 1.2]))
    assert_allclose(late[0], tip0 + speed * 0.06 * feed + offset, atol=1e-12)
    assert_allclose(late[1], tip0 + speed * 0.09 * feed + offset, atol=1e-12)
    # Before the first report: held at the first tip.
    assert_allclose(track.at(np.array([0.5]))[0], tip0 + offset, atol=1e-12)


def test_cli_analyze_prints_converged_static_solution_and_frequencies():
    result = run_cli('analyze', str(CH3))
    assert result.returncode == 0, result.stderr
    assert 'static solution (eq. 3.19): residual' in result.stdout
    assert 'natural frequencies [Hz]:' in result.stdout
    assert 'stability (eq. 3.1' in result.stdout
    for name in ('L1', 'C2'):
        assert f' {name} ' in result.stdout


def test_cli_analyze_json_schema(tmp_path):
    result = run_cli('analyze', str(CH3), '--json', '--plot', str(tmp_path / 'stem.png'))
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    assert out['schema'] == 'fixture-cell/analyze/1'
    assert out['static']['relative_residual'] <= 1e-6
    assert len(out['natural_frequencies_Hz']) == 6
    assert [c['name'] for c in out['margins']['contacts']] == [
        'L1', 'L2', 'L3', 'L4', 'L5', 'L6', 'C1', 'C2']
    assert {'liftoff_m', 'slip_N', 'status'} <= out['margins']['contacts'][0].keys()
    assert (tmp_path / 'stem.png').stat().st_size > 10000


def test_cli_harmonic_plot(tmp_path):
    result = run_cli('harmonic', str(CH3), '--rpm-range', '1000,4000,500', '--plot',
                     str(tmp_path / 'h.png'))
    assert result.returncode == 0, result.stderr
    assert (tmp_path / 'h.png').stat().st_size > 10000


def test_cli_bad_clamp_forces():
    result = run_cli('analyze', str(CH3), '--clamp-forces', '100')
    assert result.returncode == 2
    assert '--clamp-forces: expected 2 values' in result.stderr


def test_cutting_coefficients_fitted_from_noisy_forces():
    from fixture_nodes.model.machining.coefficient_fit import fit_coefficients
    from fixture_nodes.model.machining.milling import PRESETS
    truth = PRESETS['al7075_t6_carbide']
    cond = MillingCondition(_tool(math.radians(30)), 300.0, 1e-4, 0.0127, 0.004, 'down',
                            np.array([1.0, 0, 0]), coefficients=truth)
    t = np.arange(4000) * cond.tooth_period * 8 / 4000
    force, _ = milling_forces(cond, t)
    noisy = force + np.random.default_rng(0).normal(scale=0.01 * np.abs(force).max(),
                                                    size=force.shape)
    fitted, residual = fit_coefficients(cond, t, noisy)
    assert_allclose(fitted.as_array()[:3], truth.as_array()[:3], rtol=0.02)
    assert_allclose(fitted.as_array()[3:5], truth.as_array()[3:5], rtol=0.1)
    assert residual < 0.05
