"""Newton on the KKT conditions of the static model (eq. 3.19): the polish of the conic
solution and the warm start, against SLSQP and Clarabel on every bundled config and static
variant, an independent KKT check, active-set changes, and the fallbacks."""

import pathlib

import numpy as np
from numpy.testing import assert_allclose
import pytest

from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics import statics
from fixture_nodes.model.mechanics.contact import ContactLaw
from fixture_nodes.model.mechanics.statics import (
    FORCE_SCALE,
    solve_static,
    StaticModelError,
)
from fixture_nodes.model.mechanics.system import FixtureModel

CONFIGS = sorted((pathlib.Path(__file__).resolve().parents[3] / 'fixture_nodes'
                  / 'config').glob('*.yaml'))
CONFIGS = [p for p in CONFIGS if p.name != 'cell_params.yaml']


def _inputs(config):
    model = FixtureModel(config, yield_limit=False)
    return (model.configuration, model.law, model.clamp_mask), model.mass_state.mass * \
        np.asarray(config.gravity), model.friction


def kkt_residual(s, law, mask, sol, mu, variant):
    """Stationarity of the Lagrangian at ``sol``, independent of the Newton code: the
    energy gradient of :func:`statics._energy_and_gradient` on the free components, the
    multipliers of equilibrium and of the cones on which the solution lies (|Q| = mu P
    to 1e-9) by least squares. Returns (largest residual / largest gradient, the cone
    multipliers)."""
    n = mask.size
    x = sol.forces / FORCE_SCALE
    _, grad = statics._energy_and_gradient(x, law)
    no_friction = statics._no_friction_mask(variant, mask)
    live = sol.normal_force > 0
    free = np.ones((n, 3), dtype=bool)
    free[mask, 2] = False
    free[no_friction, :2] = False
    free[~live] = False
    free = np.flatnonzero(free)
    f = x.reshape(-1, 3)
    q = np.hypot(f[:, 0], f[:, 1])
    on = np.flatnonzero(~no_friction & live & (q >= (1 - 1e-9) * mu * f[:, 2]) & (q > 0))
    cols = [s[i] for i in range(6)]
    for i in on:
        row = np.zeros(3 * n)
        row[3 * i:3 * i + 2] = f[i, :2] / q[i]
        row[3 * i + 2] = -mu
        cols.append(row)
    jac = np.array(cols).T[free]
    y = np.linalg.lstsq(jac, -grad[free], rcond=None)[0]
    residual = grad[free] + jac @ y
    return float(np.abs(residual).max() / np.abs(grad[free]).max()), y[6:]


@pytest.mark.parametrize('variant', ['optimum', 'clamp-loads', 'frictionless'])
@pytest.mark.parametrize('path', CONFIGS, ids=[p.stem for p in CONFIGS])
def test_newton_is_the_optimum_on_every_bundled_config(path, variant):
    """Random clamp forces within each clamp's force_range: the polished conic solution
    satisfies the KKT conditions (checked independently), its energy is not above
    Clarabel's nor SLSQP's, it agrees with SLSQP to SLSQP's own tolerance, and Newton
    warm-started at SLSQP's answer, at Clarabel's and at a perturbed point gives it to
    1e-12 of the applied load (bit for bit as a rule: the canonical finish)."""
    config = load_config(path)
    (s, law, mask), weight, mu = _inputs(config)
    lo = np.array([e.force_range[0] for e in config.clamps])
    hi = np.array([e.force_range[1] for e in config.clamps])
    rng = np.random.default_rng(17)
    solved = 0
    for forces in [np.array([e.force for e in config.clamps]),
                   *(lo + rng.random((3, lo.size)) * (hi - lo))]:
        args = (s, law, mask, forces, weight, mu)
        kw = dict(yield_limit=False, variant=variant)
        try:
            sol = solve_static(*args, **kw)
        except StaticModelError as exc:
            assert 'cannot hold' in str(exc)
            with pytest.raises(StaticModelError, match='cannot hold'):
                solve_static(*args, **kw, method='slsqp')
            continue
        solved += 1
        conic = solve_static(*args, **kw, method='conic')
        try:
            ref = solve_static(*args, **kw, method='slsqp')
        except StaticModelError:                 # SLSQP's cold start can stall
            ref = solve_static(*args, **kw, method='slsqp', x0=conic.forces)
        load = sol.applied_load
        if sol.method == 'conic':              # a locator lifted off: not polished
            assert np.any(sol.normal_force[~mask] < 1e-8 * sol.applied_load)
            continue
        assert sol.method == 'conic+newton', sol.method
        assert sol.relative_residual <= 1e-12
        assert np.all(sol.friction_utilisation <= 1 + 1e-11)
        residual, nu = kkt_residual(s, law, mask, sol, mu, variant)
        assert residual <= 1e-9 and np.all(nu >= -1e-9 * np.abs(nu).max(initial=1.0))
        # Clarabel certifies its energy to its duality gap, and its point may be a hair
        # infeasible (P = -3e-10 kN at a lifted contact, twelve contacts), so below.
        assert sol.complementary_energy <= conic.complementary_energy * (1 + 1e-7)
        # SLSQP may stop a hair outside a cone (1e-6 of the load allowed), below the optimum.
        assert sol.complementary_energy <= ref.complementary_energy * (1 + 1e-9)
        assert_allclose(sol.forces, ref.forces, rtol=0, atol=1e-6 * load)
        assert_allclose(sol.forces, conic.forces, rtol=0, atol=1e-5 * load)
        starts = (ref.forces, conic.forces, sol.forces * (1 + 0.01 * rng.standard_normal(
            sol.forces.size)))
        for start in starts:
            warm = solve_static(*args, **kw, x0=start)
            assert warm.method in ('newton', 'conic+newton')
            assert_allclose(warm.forces, sol.forces, rtol=0, atol=1e-12 * load)
    if (path.stem, variant) != ('deng2006_ch7', 'frictionless'):
        assert solved, 'nothing was compared'


def test_energy_derivatives_match_the_energy_and_finite_differences(ch3):
    """The Newton system's gradient equals the energy's (3.11-3.13, the SLSQP code) and
    its Hessian blocks are the gradient's derivatives (central differences)."""
    law = ContactLaw.from_config(ch3)
    coef = statics._coefficients(law)
    rng = np.random.default_rng(3)
    n = len(ch3.elements)
    f = np.column_stack((rng.normal(0, 0.3, (n, 2)), rng.uniform(0.5, 5.0, n)))   # kN
    normal, tangential, spring = coef
    grad, hess = statics._energy_derivatives(f, normal, tangential, 2 * spring, None)
    _, ref = statics._energy_and_gradient(f.ravel(), law, coef)
    assert_allclose(grad.ravel(), ref, rtol=1e-13, atol=0)
    h = 1e-6
    for j in range(3):
        fp, fm = f.copy(), f.copy()
        fp[:, j] += h
        fm[:, j] -= h
        gp, _ = statics._energy_derivatives(fp, normal, tangential, 2 * spring, None, False)
        gm, _ = statics._energy_derivatives(fm, normal, tangential, 2 * spring, None, False)
        assert_allclose(hess.reshape(n, 3, 3)[:, :, j], (gp - gm) / (2 * h), rtol=1e-6)


def _sweep_config():
    return load_config(next(p for p in CONFIGS if p.stem == 'deng2006_ch7'))


def test_a_warm_start_across_an_active_set_change_gives_the_cold_answer():
    """A clamp force sweep (Ch. 7, C1 from 1 to 6 kN) warm-started from each previous
    solution: contacts leave and reach their cones along the way, which the verification
    must see (set changes counted, never accepted unchecked), and every warm answer is the
    cold one (Clarabel + polish) to 1e-12 of the load."""
    config = _sweep_config()
    (s, law, mask), weight, mu = _inputs(config)
    base = np.array([e.force for e in config.clamps])
    statics.NEWTON_STATS.clear()
    previous = None
    sets = []
    exact = 0
    for force in np.linspace(1000.0, 6000.0, 26):
        forces = base.copy()
        forces[0] = force
        cold = solve_static(s, law, mask, forces, weight, mu, yield_limit=False)
        warm = solve_static(s, law, mask, forces, weight, mu, yield_limit=False,
                            x0=None if previous is None else previous.forces)
        assert cold.method == 'conic+newton'
        assert_allclose(warm.forces, cold.forces, rtol=0, atol=1e-12 * cold.applied_load)
        exact += np.array_equal(warm.forces, cold.forces)
        sets.append(tuple(np.flatnonzero(cold.friction_utilisation > 1 - 1e-9)))
        previous = warm
    changes = sum(a != b for a, b in zip(sets[:-1], sets[1:], strict=True))
    assert changes >= 1, 'the sweep must cross an active-set change'
    stats = statics.NEWTON_STATS.snapshot()
    assert stats['warm'] >= 20
    assert stats['set-changes'] + stats['warm-fallback'] >= changes
    assert exact >= 24          # the canonical finish: the same bits from any start


def test_a_wrong_active_set_fails_the_verification(ch3, monkeypatch):
    """Every cone guessed active (a contact that is inside its cone at the optimum then
    needs nu < 0) or none (the optimum has contacts on their cones, so Newton exceeds
    them): the KKT verification fails with the contact named; with no set changes
    allowed the warm start falls back to Clarabel + polish, with changes it finds the
    optimum itself."""
    (s, law, mask), weight, mu = _inputs(ch3)
    forces = np.array([e.force for e in ch3.clamps])
    ref = solve_static(s, law, mask, forces, weight, mu, yield_limit=False)
    assert 0 < np.sum(ref.friction_utilisation > 1 - 1e-9) < len(ch3.elements)
    captured = {}
    original = statics._newton_solve

    def capture(kkt, x, active, changes, reference_energy=None):
        captured['kkt'] = kkt
        return original(kkt, x, active, changes, reference_energy)

    monkeypatch.setattr(statics, '_newton_solve', capture)
    solve_static(s, law, mask, forces * 1.01, weight, mu, yield_limit=False, x0=ref.forces)
    kkt = captured['kkt']
    x = ref.forces / FORCE_SCALE
    n = len(ch3.elements)
    none = np.zeros(n, dtype=bool)
    for cone, message in ((~none, 'leaves its friction cone'),
                          (none, 'reaches its friction cone')):
        result, _ = statics._kkt_solve(kkt, x, statics._ActiveSet(cone, none, none))
        assert message in result.failure
    monkeypatch.setattr(statics, 'ACTIVE_TOLERANCE', (0.5, 1e-12))   # cones guessed too often
    monkeypatch.setattr(statics, 'ACTIVE_SET_CHANGES', 0)
    statics.NEWTON_STATS.clear()
    sol = solve_static(s, law, mask, forces * 1.01, weight, mu, yield_limit=False,
                       x0=ref.forces)
    assert sol.method == 'conic+newton'
    assert statics.NEWTON_STATS.snapshot()['warm-fallback'] == 1
    monkeypatch.setattr(statics, 'ACTIVE_SET_CHANGES', 8)
    again = solve_static(s, law, mask, forces * 1.01, weight, mu, yield_limit=False,
                         x0=ref.forces)
    assert again.method == 'newton'
    assert_allclose(again.forces, sol.forces, rtol=0, atol=1e-12 * sol.applied_load)


def test_a_rejected_polish_keeps_the_conic_answer(ch3, monkeypatch):
    """When the verification fails, the conic solution is returned as it was (method
    'conic'), the warm start falls back to it, and the counters say so."""
    (s, law, mask), weight, mu = _inputs(ch3)
    forces = np.array([e.force for e in ch3.clamps])
    plain = solve_static(s, law, mask, forces, weight, mu, yield_limit=False, method='conic')
    monkeypatch.setattr(statics, '_verify', lambda *args: 'rejected by the test')
    statics.NEWTON_STATS.clear()
    cold = solve_static(s, law, mask, forces, weight, mu, yield_limit=False)
    warm = solve_static(s, law, mask, forces, weight, mu, yield_limit=False,
                        x0=plain.forces)
    assert cold.method == warm.method == 'conic'
    assert np.array_equal(cold.forces, plain.forces)
    stats = statics.NEWTON_STATS.snapshot()
    assert stats['polish-rejected'] == 2 and stats['warm-fallback'] == 1
    assert stats['polish'] == stats['warm'] == 0


def test_lifted_contacts_are_verified_by_the_dual_cone(ch3, monkeypatch):
    """Ch. 3, clamp-loads with C1 at 0 N: locators lift off (P = 0 = Q); the polish keeps
    them lifted only where [S]^T lambda separates them (the dual cone), and the result is
    the SLSQP optimum. By default (ACCEPT_LIFT_OFF False: the criteria cannot take P = 0
    yet) such a solution is not returned and the conic one is kept."""
    (s, law, mask), weight, mu = _inputs(ch3)
    forces = np.array([0.0, 7535.0])
    kept = solve_static(s, law, mask, forces, weight, mu, yield_limit=False,
                        variant='clamp-loads')
    assert kept.method == 'conic' and np.all(kept.normal_force[~mask] > 0)
    monkeypatch.setattr(statics, 'ACCEPT_LIFT_OFF', True)
    sol = solve_static(s, law, mask, forces, weight, mu, yield_limit=False,
                       variant='clamp-loads')
    ref = solve_static(s, law, mask, forces, weight, mu, yield_limit=False,
                       variant='clamp-loads', method='slsqp')
    assert sol.method == 'conic+newton'
    lifted = ~mask & (sol.normal_force == 0)
    assert lifted.any()
    assert np.all(sol.tangential_force[lifted] == 0)
    assert_allclose(sol.forces, ref.forces, rtol=0, atol=1e-6 * sol.applied_load)
    assert sol.complementary_energy <= ref.complementary_energy * (1 + 1e-9)


@pytest.mark.parametrize('variant', ['optimum', 'clamp-loads'])
def test_kept_newton_systems_give_the_solution_of_new_ones(ch3, variant):
    """The Newton systems' structures are kept per [S], law and friction
    (statics.NEWTON_SYSTEMS): bit for bit the solutions of structures built anew."""
    (s, law, mask), weight, mu = _inputs(ch3)
    rng = np.random.default_rng(5)
    clamps = np.array([e.force for e in ch3.clamps])
    forces = [clamps * f for f in rng.uniform(0.5, 1.1, 4)]
    kept, size = statics.NEWTON_SYSTEMS, statics.NEWTON_SYSTEMS.size
    try:
        results = []
        for cache_size in (8, 0):
            kept.size = cache_size
            kept.clear()
            previous, run = None, []
            for f in forces:
                sol = solve_static(s, law, mask, f, weight, mu, yield_limit=False,
                                   variant=variant, x0=previous)
                run.append(sol)
                previous = sol.forces
            results.append(run)
        for a, b in zip(*results, strict=True):
            assert a.method == b.method and np.array_equal(a.forces, b.forces)
        assert {r.method for r in results[0][1:]} == {'newton'}
    finally:
        kept.size = size
        kept.clear()


@pytest.mark.parametrize('cones', ['none', 'some', 'all'])
def test_the_structured_newton_step_is_the_dense_solve(ch7, cones):
    """A Newton step solved by its structure (each contact's block eliminated, the 6 x 6
    Schur complement on equilibrium: kernels._schur_solve) is the dense LU's solution to
    rounding, with no, some and every contact on its friction cone, away from the optimum
    (a perturbed point, multipliers of both signs)."""
    from fixture_nodes.model.mechanics import kernels
    model = FixtureModel(ch7[0], yield_limit=False)
    problem = model.static_problem._newton_problem()
    n = problem.mu.size
    rng = np.random.default_rng(7)
    x = model.static.forces / FORCE_SCALE * (1.0 + 0.05 * rng.uniform(-1, 1, 3 * n))
    cone = {'none': np.zeros(n, bool), 'some': np.arange(n) % 2 == 0,
            'all': np.ones(n, bool)}[cones] & ~problem.no_friction
    lifted, at_yield = np.zeros(n, bool), np.zeros(n, bool)
    v, active, p_rows, c_qx, c_qy, template = kernels._system(
        problem.configuration, problem.free, problem.mu, cone, lifted, at_yield)
    assert v.size >= 6 + active.size
    nu = rng.uniform(-0.5, 1.0, active.size)
    wrench = model.static_problem._wrench_kn
    steps = []
    for structured in (True, False):
        grad, hess = np.empty((n, 3)), np.empty((n, 9))
        steps.append(kernels._step(problem.configuration, wrench, x, nu, problem.normal,
                                   problem.tangential, problem.spring2, lifted, problem.mu,
                                   active, v, c_qx, c_qy, template, grad, hess, structured))
    fast, dense = steps
    assert dense.size == v.size + 6 + active.size and np.all(np.isfinite(dense))
    assert not np.array_equal(fast, dense) or cones == 'none'   # another computation
    assert_allclose(fast, dense, rtol=0, atol=1e-9 * np.abs(dense).max())
