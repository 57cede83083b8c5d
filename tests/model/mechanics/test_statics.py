"""The static model (thesis eq. 3.19): equilibrium and constraints, cross-checks with two
other formulations, a mirror-symmetric layout, and its errors."""

import numpy as np
from numpy.testing import assert_allclose
import pytest
from scipy import optimize

from fixture_nodes.model.mechanics import statics
from fixture_nodes.model.mechanics.contact import (
    contact_radius,
    ContactLaw,
)
from fixture_nodes.model.mechanics.statics import (
    complementary_energy,
    solve_static,
    solve_static_kkt,
    StaticModelError,
)
from fixture_nodes.model.mechanics.system import FixtureModel, MassState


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

    def cone_jacobian(z):                                       # d(mu P - |Q|)/dz
        f = full(z).reshape(-1, 3)
        jac = np.zeros((n, n, 3))
        jac[np.arange(n), np.arange(n), 2] = ch3.friction_static
        jac[np.arange(n), np.arange(n), :2] = -f[:, :2] / np.hypot(*f[:, :2].T)[:, None]
        return jac.reshape(n, 3 * n)[:, free]

    # The energy's gradient by finite differences (independent of the library's), the
    # cone's exactly: five times fewer iterations than both by differences.
    cone = optimize.NonlinearConstraint(
        lambda z: ch3.friction_static * full(z).reshape(-1, 3)[:, 2]
        - np.hypot(*full(z).reshape(-1, 3)[:, :2].T), 0.0, np.inf, jac=cone_jacobian)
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


def test_static_variants_fix_the_tangential_forces_they_name(ch3):
    """clamp-loads: Q = 0 at the clamps; frictionless: Q = 0 everywhere, and for the 3-2-1
    layout the six locator forces are the solution of equilibrium alone. Each variant adds
    constraints to the one before, so the complementary energy can only grow."""
    s, law, mask, clamps, weight = _static_inputs(ch3)
    sols = {v: solve_static(s, law, mask, clamps, weight, ch3.friction_static,
                            yield_limit=False, variant=v)
            for v in ('optimum', 'clamp-loads', 'frictionless')}
    for v, st in sols.items():
        assert st.variant == v and st.relative_residual <= 1e-6
        assert_allclose(st.normal_force[mask], clamps)
    assert np.all(sols['clamp-loads'].tangential_force[mask] == 0)
    assert np.any(np.abs(sols['clamp-loads'].tangential_force[~mask]) > 1.0)
    assert np.all(sols['frictionless'].tangential_force == 0)
    assert np.all(sols['frictionless'].friction_utilisation == 0)
    normal_cols = 3 * np.flatnonzero(~mask) + 2
    wrench = np.concatenate((weight, np.zeros(3)))
    p = np.linalg.solve(s[:, normal_cols], -(s[:, 3 * np.flatnonzero(mask) + 2] @ clamps
                                           + wrench))
    assert_allclose(sols['frictionless'].normal_force[~mask], p, rtol=1e-6)
    energies = [sols[v].complementary_energy for v in ('optimum', 'clamp-loads',
                                                       'frictionless')]
    assert energies[0] < energies[1] < energies[2]
    # The optimum is the minimum: every contact on or inside its cone, some on it.
    assert np.max(sols['optimum'].friction_utilisation) == pytest.approx(1.0, abs=1e-5)


def test_variant_that_cannot_hold_the_part_says_which(ch3):
    """Ch. 7: without friction the locators cannot balance the top clamp C3."""
    from fixture_nodes.model.config import load_config

    from conftest import CONFIG_DIR
    ch7 = load_config(CONFIG_DIR / 'deng2006_ch7.yaml')
    with pytest.raises(StaticModelError, match='without friction .static variant '
                       'frictionless.'):
        FixtureModel(ch7, static_variant='frictionless')
    with pytest.raises(ValueError, match='static variant must be one of optimum'):
        FixtureModel(ch7, static_variant='exact')


def test_stalled_slsqp_restarts_from_a_feasible_point(ch3):
    """Ch. 3 last pass (part after pass 599), 5,546 / 5,055 N, clamp-loads: from the
    least-squares start SLSQP stops with 'Inequality constraints incompatible'; the
    feasible start of the linear programme finishes it."""
    from fixture_nodes.model.machining import build_schedule, step_milling
    from fixture_nodes.model.mechanics.system import MassState
    op = ch3.operation
    path = step_milling(ch3, 0.254, 0.150, stepover=op.radial_depth,
                        depth_per_level=op.axial_depth)
    schedule = build_schedule(ch3, path, increment=1.0)
    state = MassState.from_schedule(schedule, schedule.pass_rows()[599])
    model = FixtureModel(ch3, clamp_forces=[5546.0, 5055.0], mass_state=state,
                         static_variant='clamp-loads')
    st = model.static
    assert st.relative_residual <= 1e-6 and np.all(st.friction_utilisation <= 1 + 1e-6)
    assert np.all(st.tangential_force[model.clamp_mask] == 0)


def _twelve_contacts(ch3):
    """The Chapter 3 layout with four more clamps on the side faces (12 contacts)."""
    import dataclasses
    extra = []
    for i, (pos, normal) in enumerate([([0.15, 0.1, 0.05], [-1, 0, 0]),
                                       ([0.15, -0.1, 0.05], [-1, 0, 0]),
                                       ([0.1, -0.15, 0.05], [0, 1, 0]),
                                       ([-0.1, -0.15, 0.05], [0, 1, 0])]):
        clamp = ch3.clamps[0]
        extra.append(dataclasses.replace(clamp, name=f'C{i + 3}', position=np.array(pos, float),
                                         normal=np.array(normal, float), force=1500.0))
    return dataclasses.replace(ch3, elements=[*ch3.elements, *extra])


@pytest.mark.parametrize('variant', ['optimum', 'clamp-loads', 'frictionless'])
@pytest.mark.parametrize('layout', ['ch3', 'twelve'])
def test_conic_solution_is_the_slsqp_optimum(ch3, variant, layout):
    """Clarabel's conic programme, its Newton polish (the default) and SLSQP give the same
    contact forces for every static variant; the polished one is in equilibrium to
    rounding, on or inside the cones, and its energy is not above the conic one's nor
    SLSQP's (the same convex programme). Where SLSQP from its cold start stalls (twelve
    contacts, clamp-loads: "Inequality constraints incompatible"), SLSQP started at the
    conic solution must stay there."""
    config = ch3 if layout == 'ch3' else _twelve_contacts(ch3)
    s, law, mask, clamps, weight = _static_inputs(config)
    args = (s, law, mask, clamps, weight, config.friction_static)
    try:
        sol = solve_static(*args, yield_limit=False, variant=variant)
    except StaticModelError as exc:           # infeasible: SLSQP fails the same way
        with pytest.raises(StaticModelError) as ref_exc:
            solve_static(*args, yield_limit=False, variant=variant, method='slsqp')
        assert str(ref_exc.value) == str(exc) and 'cannot hold' in str(exc)
        return
    conic = solve_static(*args, yield_limit=False, variant=variant, method='conic')
    try:
        ref = solve_static(*args, yield_limit=False, variant=variant, method='slsqp')
    except StaticModelError:
        assert (layout, variant) == ('twelve', 'clamp-loads')
        ref = solve_static(*args, yield_limit=False, variant=variant, method='slsqp',
                           x0=conic.forces)
    # A locator lifted off (twelve contacts, clamp-loads) keeps the conic answer
    # (statics.ACCEPT_LIFT_OFF); every other case is polished to rounding.
    lifted = bool(np.any(sol.normal_force[~mask] < 1e-8 * sol.applied_load))
    assert lifted == ((layout, variant) == ('twelve', 'clamp-loads'))
    assert sol.method == ('conic' if lifted else 'conic+newton')
    assert conic.method == 'conic' and ref.method == 'slsqp'
    assert sol.relative_residual <= (1e-9 if lifted else 1e-12)
    assert np.all(sol.friction_utilisation <= 1 + (1e-6 if lifted else 1e-11))
    assert np.all(sol.normal_force >= 0)
    # SLSQP accepts cone violations up to 1e-6 of the load, which can lower its energy.
    assert sol.complementary_energy <= conic.complementary_energy * (1 + statics.GAP_TOLERANCE)
    assert sol.complementary_energy <= ref.complementary_energy * (1 + 1e-6)
    assert sol.complementary_energy >= ref.complementary_energy * (1 - 1e-9)
    # The interior point stops inside the cones (1e-6 of the load here, 1e-4 allowed
    # before the polish); SLSQP stops at its ftol (measured <= 3e-7 of the load on every
    # bundled config, tests/model/mechanics/test_statics_newton.py).
    assert_allclose(sol.forces, conic.forces, atol=1e-5 * sol.applied_load)
    assert_allclose(sol.forces, ref.forces, atol=1e-6 * sol.applied_load)
    assert_allclose(complementary_energy(sol.forces, law), sol.complementary_energy,
                    rtol=1e-12)


def test_static_solution_that_is_not_finite_is_an_error(ch3):
    """A workpiece of absurd mass (density 1e300 kg/m^3): the solver's numbers overflow;
    that is an error with its reason, never a solution with an inf/NaN residual."""
    s, law, mask, clamps, weight = _static_inputs(ch3)
    for scale in (1e296, np.inf):
        for method in statics.METHODS:
            with pytest.raises(StaticModelError, match='finite|range'):
                solve_static(s, law, mask, clamps, weight * scale, ch3.friction_static,
                             yield_limit=False, method=method)


@pytest.mark.parametrize('variant', ['optimum', 'clamp-loads', 'frictionless'])
def test_a_kept_conic_programme_gives_the_solution_of_a_new_one(ch3, variant):
    """The conic programme is kept between solves with the same [S], law and friction
    (statics.CONIC_PROGRAMS) and only its clamp-force terms are filled in: bit for bit the
    solution of the programme built anew, and a change of [S] is a new programme."""
    s, law, mask, clamps, weight = _static_inputs(ch3)
    rng = np.random.default_rng(7)
    forces = [clamps * f for f in rng.uniform(0.3, 1.2, 6)]
    kept, size = statics.CONIC_PROGRAMS, statics.CONIC_PROGRAMS.size
    # Another CG (material removed off-centre): other moment arms, other forces.
    moved = ch3.configuration_matrix(MassState.initial(ch3).center_of_mass
                                     + np.array([0.01, -0.005, 0.0]))
    try:
        kept.size = 8
        kept.clear()
        warm = [solve_static(config, law, mask, f, weight, ch3.friction_static,
                             yield_limit=False, variant=variant, method='conic')
                for config in (s, moved) for f in forces]
        kept.size = 0
        new = [solve_static(config, law, mask, f, weight, ch3.friction_static,
                            yield_limit=False, variant=variant, method='conic')
               for config in (s, moved) for f in forces]
        for w, n in zip(warm, new, strict=True):
            assert w.method == n.method == 'conic'
            assert np.array_equal(w.forces, n.forces)
            assert w.iterations == n.iterations
        assert not np.allclose(warm[0].forces, warm[len(forces)].forces)
    finally:
        kept.size = size
        kept.clear()
