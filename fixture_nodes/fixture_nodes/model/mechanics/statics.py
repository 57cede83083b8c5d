"""The static model (thesis Section 3.4.1, eq. 3.10-3.19): contact forces due to clamping.

Minimise the total complementary energy of contacts (Hertz normal, Mindlin tangential) and
fixture elements (linear springs) subject to equilibrium with gravity and the clamp
forces, the friction cone, unilateral contact and the yield limit. The problem is convex
(P^(5/3) and Q^2 / P^(1/3) are convex for P > 0, the cone is second-order), so it has
one optimum. It is solved as a conic programme by Clarabel (interior point: power cones
for P^(5/3) and P^(1/3), second-order cones for the tangential energy and the friction
cone; :func:`_solve_conic`), with scipy's SLSQP in kN and mJ with analytic gradients as
the fallback and reference (``method='slsqp'``). Every solution is checked against the
equilibrium residual and the constraints; a non-finite one is an error.

Newton on the KKT conditions (the default, ``method='newton'``; :func:`_kkt_solve`): with
an active set (contacts on their friction cone |Q_i| = mu P_i as equalities with a
multiplier nu_i, lifted contacts P_i = Q_i = 0, P_i = P_y at the yield limit) the
optimum solves stationarity grad Pi + [S]^T lambda + sum nu_i grad(|Q_i| - mu P_i) = 0
on the free components, equilibrium [S] f + w = 0 and the active cones; lambda is the
static rigid-body displacement. It is used (a) as a polish of the conic solution (its
active set read off with the cones within 1e-4 of the surface: an interior point stops
inside, about 1e-6 of the load here) and (b) as a warm start from ``x0`` (the active set
of the previous solution), skipping Clarabel. An active-set change (a contact leaving or
reaching its cone, a lifted one pressed) is seen at the converged point and Newton goes on
on the corrected set, up to :data:`ACTIVE_SET_CHANGES` times. The result is accepted only
when the KKT conditions are verified (:func:`_verify`: stationarity to 1e-10 of the
energy gradient, equilibrium to 1e-11 of the load, nu_i >= 0, the inactive cones and
bounds strictly satisfied, the dual cone at lifted contacts, the energy not above the
conic one beyond its certified gap); since (3.19) is convex that proves the optimum. A
solution with a locator lifted off (P = 0 exactly) is not returned for now
(:data:`ACCEPT_LIFT_OFF`: the criteria divide by the Hertz stiffness, 0 there).
Otherwise the polish keeps Clarabel's answer (``method`` 'conic') and the warm start
falls back to Clarabel + polish; :data:`NEWTON_STATS` counts each outcome. The last
Newton steps start from the converged point rounded to 2^-26 of the load (the canonical
finish), so the answer does not depend on the start: a warm start gives the cold solution
bit for bit as a rule. ``StaticSolution.method`` says which path produced it: 'newton',
'conic+newton', 'conic' or 'slsqp'. The Newton solve, its set changes, finish and
verification are one compiled call (:func:`kernels.kkt_solve`, numba: loaded on the first
Newton solve); :class:`StaticProblem` derives what does not depend on the clamp forces
once, for the clamp planner's many solves of one fixture state.

Force vector layout: contact i owns entries 3i, 3i+1, 3i+2 = (Q_xi, Q_yi, P_i) in its
contact frame (x_i, y_i, z_i = inward normal), the forces the elements apply to the
workpiece, the same order as the columns of [S].

With friction the static problem is statically indeterminate: which tangential forces the
contacts carry after clamping depends on how the part was seated. Three readings of
(3.19), :data:`STATIC_VARIANTS` (``model.static`` in the config):

- ``'optimum'`` (default): the exact minimum of the total complementary energy, every
  contact free to carry friction within its cone. Physically the elastic state of a part
  clamped without slip from zero load; the optimum shares the clamp load through friction
  and often puts contacts on the cone (|Q| = mu P).
- ``'clamp-loads'``: the clamps are known normal loads with no tangential force
  (Q = 0 at every clamp, P = F_c); the locators' forces are the energy minimum under
  those loads. Physically a clamp whose pad follows the part while it is tightened (a
  swivel pad, or a clamp closed before the part settles), so it pushes but does not hold
  tangentially at rest; the friction cone is still enforced at the locators.
- ``'frictionless'``: Q = 0 at every contact: the normal forces of a part that seated
  without friction (vibrated or lubricated into place; for a 3-2-1 layout the six locator
  forces then follow from equilibrium alone). Friction is still there during machining:
  the criteria (3.1) use mu_s; only the preload has no tangential part.
"""

from __future__ import annotations

import collections
import dataclasses
import math
import threading

import clarabel
import numpy as np
from scipy import optimize, sparse

from fixture_nodes.model.config import STATIC_VARIANTS as _VARIANTS
from fixture_nodes.model.mechanics.contact import ContactLaw

FORCE_SCALE = 1.0e3      # N per solver unit (kN)
ENERGY_SCALE = 1.0e3     # solver units per J (mJ)
RESIDUAL_TOLERANCE = 1.0e-6   # equilibrium residual / applied load
STATIC_VARIANTS = _VARIANTS   # readings of (3.19), the config's model.static
METHODS = ('newton', 'conic', 'slsqp')  # how solve_static solves (3.19)
GAP_TOLERANCE = 1.0e-7        # conic: primal-dual objective gap / objective (optimality)
# Newton's guess of the active set (tolerance, lift): a cone is active when |Q| >= (1 -
# tolerance) mu P, a locator lifted when P <= lift x the applied load; at a warm start (a
# verified solution: on the cone to rounding) and at the conic solution (an interior
# point stops inside the cones and a hair off P = 0; a contact may carry 2e-5 of the load).
ACTIVE_TOLERANCE = (1.0e-9, 1.0e-12)
CONIC_ACTIVE_TOLERANCE = (1.0e-4, 1.0e-8)
ACTIVE_SET_CHANGES = 2        # corrected active sets tried before falling back
# A Newton solution with a locator lifted off (P = 0 exactly, verified by the dual cone) is
# not returned: the criteria (3.1) divide by the Hertz stiffness, which is 0 there (the
# 'force' form's P / k_z is 0 / 0), while the conic solution leaves such a contact a hair
# in compression. The conic answer is kept (method 'conic') until they take P = 0.
ACCEPT_LIFT_OFF = False
# Smoothing of |Q| in the cone constraint [kN]; keeps its gradient finite at Q = 0.
_CONE_EPS = 1.0e-9


class StaticModelError(RuntimeError):
    """The static model has no valid solution; the message says why."""


@dataclasses.dataclass(frozen=True)
class StaticSolution:
    """Contact forces and deformations due to clamping and gravity (eq. 3.19, 3.10)."""

    normal_force: np.ndarray          # (n,) P_i [N]
    tangential_force: np.ndarray      # (n, 2) Q_xi, Q_yi [N]
    contact_deformation: np.ndarray   # (n, 3) delta_x, delta_y, delta_z [m] (eq. 3.10)
    element_deformation: np.ndarray   # (n, 3) spring deflection of the fixture elements [m]
    residual: float                   # |S f + w| [N, N m mixed: 2-norm of the 6 components]
    relative_residual: float          # residual / applied load
    applied_load: float               # |weight| + sum of clamp forces [N]
    complementary_energy: float       # Pi_t at the optimum [J] (eq. 3.13)
    iterations: int
    friction_utilisation: np.ndarray  # (n,) |Q_i| / (mu P_i), <= 1
    yield_utilisation: np.ndarray     # (n,) P_i / (S_y pi a_i^2) (eq. 3.18), <= 1 if enforced
    variant: str = 'optimum'          # which reading of (3.19): STATIC_VARIANTS
    method: str = 'slsqp'             # what produced it: 'newton' (warm start), 'conic+newton'
    #                                   (polished), 'conic' (polish rejected) or 'slsqp'

    @property
    def forces(self) -> np.ndarray:
        """(3n,) force vector (Q_x, Q_y, P per contact), the layout of [S]'s columns."""
        return np.concatenate((self.tangential_force, self.normal_force[:, None]), axis=1).ravel()


def complementary_energy(forces: np.ndarray, law: ContactLaw) -> float:
    """Pi_t = Pi_c + Pi_f [J] for a force vector in N (eq. 3.11-3.13)."""
    value, _ = _energy_and_gradient(np.asarray(forces, dtype=float) / FORCE_SCALE, law)
    return value / ENERGY_SCALE


def _coefficients(law: ContactLaw):
    """Energy coefficients in solver units (kN, mJ) per contact."""
    # delta_z = c P^(2/3): integral (3/5) c P^(5/3).
    c = np.cbrt(9.0 / (16.0 * law.radius * law.modulus ** 2))
    # a = alpha P^(1/3); tangential energy g Q^2 / (16 a) = t Q^2 P^(-1/3).
    alpha = np.cbrt(0.75 * law.radius / law.modulus)
    t = law.compliance_factor / (16.0 * alpha)
    s = FORCE_SCALE
    normal = 0.6 * c * s ** (5.0 / 3.0) * ENERGY_SCALE
    tangential = t * s ** (5.0 / 3.0) * ENERGY_SCALE
    spring = 0.5 * s ** 2 / law.element * ENERGY_SCALE   # (n, 3)
    return normal, tangential, spring


def _energy_and_gradient(x: np.ndarray, law: ContactLaw | None, coef=None,
                         gradient: bool = True):
    """Energy [mJ] and its gradient (None unless ``gradient``) for the scaled force
    vector x [kN] (``coef`` the :func:`_coefficients` of ``law``, computed when not
    given)."""
    if coef is None:
        assert law is not None
        coef = _coefficients(law)
    normal, tangential, spring = coef
    f = x.reshape(-1, 3)
    qx, qy, p = f[:, 0], f[:, 1], np.maximum(f[:, 2], 1e-12)
    q2 = qx * qx + qy * qy
    p13 = np.cbrt(p)
    p23 = p13 * p13
    energy = (np.sum(normal * p * p23)                       # (3/5) c P^(5/3)
              + np.sum(tangential * q2 / p13) + np.sum(spring * f * f))
    if not gradient:
        return float(energy), None
    grad = np.empty_like(f)
    grad[:, 0] = 2.0 * tangential * qx / p13 + 2.0 * spring[:, 0] * qx
    grad[:, 1] = 2.0 * tangential * qy / p13 + 2.0 * spring[:, 1] * qy
    grad[:, 2] = (5.0 / 3.0 * normal * p23 - tangential * q2 / (3.0 * p13 * p)
                  + 2.0 * spring[:, 2] * f[:, 2])
    return float(energy), grad.ravel()


def solve_static(configuration: np.ndarray, law: ContactLaw, clamp_mask: np.ndarray,
                 clamp_forces: np.ndarray, weight: np.ndarray, friction: float | np.ndarray,
                 names: list[str] | None = None, x0: np.ndarray | None = None,
                 yield_limit: bool = True, variant: str = 'optimum',
                 method: str = 'newton') -> StaticSolution:
    """Solve the static model (eq. 3.19).

    ``configuration`` is [S] (6 x 3n) about the CG, ``clamp_mask`` (n,) marks the clamps
    whose normal forces are fixed to ``clamp_forces`` [N] (one per clamp, config order),
    ``weight`` [N] is m g in the fixture frame, ``friction`` is mu_s (scalar or per
    contact). ``x0`` is an optional warm start (3n force vector [N]). Raises
    StaticModelError with the reason when no valid solution exists. ``yield_limit``
    False drops constraint (3.18); the solution still reports each contact's yield
    utilisation P / (S_y pi a^2). ``variant`` is one of :data:`STATIC_VARIANTS` (module
    docstring): which tangential forces are fixed to zero. ``method`` ``'newton'`` (the
    default: Newton on the KKT conditions warm-started from ``x0``, else Clarabel polished
    by Newton; Clarabel + polish when the warm start is not verified, SLSQP when Clarabel
    fails), ``'conic'`` (Clarabel, no Newton; SLSQP when it fails) or ``'slsqp'`` (SLSQP
    only, warm-started from ``x0``). The same as :meth:`StaticProblem.solve` of
    ``StaticProblem(configuration, law, clamp_mask, weight, friction, names, yield_limit,
    variant)``.
    """
    return StaticProblem(configuration, law, clamp_mask, weight, friction, names, yield_limit,
                         variant).solve(clamp_forces, x0, method)


class StaticProblem:
    """The static model (eq. 3.19) of one fixture state but its clamp forces: what
    :func:`solve_static` derives from [S], the contact law, the clamps, the weight,
    friction, the yield limit and the variant, checked and derived once, so that solving
    for other clamp forces (:meth:`solve`: the clamp planner's evaluations) does only what
    they change. The arguments as :func:`solve_static`'s."""

    def __init__(self, configuration: np.ndarray, law: ContactLaw, clamp_mask: np.ndarray,
                 weight: np.ndarray, friction: float | np.ndarray,
                 names: list[str] | None = None, yield_limit: bool = True,
                 variant: str = 'optimum'):
        if variant not in STATIC_VARIANTS:
            raise ValueError(f'static variant must be one of {", ".join(STATIC_VARIANTS)}, '
                             f'got {variant!r}')
        self.configuration = configuration
        self.variant = variant
        self.n = n = configuration.shape[1] // 3
        self.names = names or [f'contact {i + 1}' for i in range(n)]
        self.mu = np.broadcast_to(np.asarray(friction, dtype=float), (n,))
        self.clamp_mask = clamp_mask = np.ascontiguousarray(clamp_mask, dtype=bool)
        self.weight = weight = np.asarray(weight, dtype=float)
        # Checked when solving, after the clamp forces (the order of the errors).
        self._finite = bool(np.all(np.isfinite(weight)) and np.all(np.isfinite(configuration)))
        self.clamp_idx = clamp_idx = np.flatnonzero(clamp_mask)
        self.yield_force = law.yield_force          # the utilisation's limit, even without it
        if not yield_limit:
            law = dataclasses.replace(law, yield_force=np.full(n, np.inf))
        self.law = law
        self.no_friction = no_friction = _no_friction_mask(variant, clamp_mask)  # Q fixed to 0
        self.fixed = 3 * clamp_idx + 2             # clamp normal components
        is_free = np.ones((n, 3), dtype=bool)
        is_free[clamp_idx, 2] = False
        is_free[no_friction, :2] = False
        self.free = np.flatnonzero(is_free)        # ascending, as [S]'s columns
        self.wrench = np.concatenate((weight, np.zeros(3)))
        self._wrench_kn = self.wrench / FORCE_SCALE
        self._yield_kn = law.yield_force / FORCE_SCALE
        self.coef = _coefficients(law)
        self._constants = _constants(law, self.coef, self.mu, self.yield_force)
        self._fixed_columns = configuration[:, self.fixed]
        self._clamp_yield = law.yield_force[clamp_idx]
        with np.errstate(over='ignore'):  # an absurd weight overflows: solve() says so
            self._weight_norm = np.linalg.norm(weight)
        self._newton: _NewtonProblem | None = None     # NEWTON_SYSTEMS', on the first solve

    def solve(self, clamp_forces: np.ndarray, x0: np.ndarray | None = None,
              method: str = 'newton') -> StaticSolution:
        """The static solution for ``clamp_forces`` [N] (one per clamp, config order),
        ``x0`` an optional warm start (3n force vector [N]), ``method`` as
        :func:`solve_static`'s. Raises StaticModelError with the reason when no valid
        solution exists."""
        if method not in METHODS:
            raise ValueError(f'static method must be one of {", ".join(METHODS)}, '
                             f'got {method!r}')
        configuration, law, mu, names = self.configuration, self.law, self.mu, self.names
        n, clamp_mask, clamp_idx, free = self.n, self.clamp_mask, self.clamp_idx, self.free
        no_friction, wrench, coef, variant = self.no_friction, self.wrench, self.coef, \
            self.variant
        fixed = self.fixed
        clamp_forces = np.asarray(clamp_forces, dtype=float)
        if clamp_forces.shape != (clamp_idx.size,):
            raise StaticModelError(f'expected {clamp_idx.size} clamp forces, got '
                                   f'{clamp_forces.shape[0]}')
        if not np.isfinite(clamp_forces).all() or (clamp_forces < 0).any():
            raise StaticModelError(f'clamp forces must be finite and >= 0 N, got '
                                   f'{clamp_forces}')
        if not self._finite:
            raise StaticModelError(f'the weight {self.weight} N and [S] must be finite')
        for i, force in zip(clamp_idx.tolist(), clamp_forces, strict=True) \
                if (clamp_forces > self._clamp_yield).any() else ():
            if force > law.yield_force[i]:
                raise StaticModelError(
                    f'yield exceeded at {names[i]}: clamp force {force:.1f} N is above the '
                    f'contact yield limit {law.yield_force[i]:.1f} N (eq. 3.18)')
        s = FORCE_SCALE
        b = (self._fixed_columns @ clamp_forces + wrench) / s   # S f + w = 0
        x_full = np.zeros(3 * n)
        x_full[fixed] = clamp_forces / s

        def unpack(z):
            x_full[free] = z
            return x_full

        applied = float(self._weight_norm) + float(clamp_forces.sum())   # inf: said below
        tol = 1e-6 * max(applied, 1.0)
        if not math.isfinite(applied) or not np.isfinite(b).all():
            raise StaticModelError(f'the applied load ({applied:.3g} N) is out of the range '
                                   f'the static model can represent')
        kkt = None
        if method == 'newton':
            kkt = _Kkt(configuration, self._wrench_kn, free, x_full.copy(), coef, mu,
                       no_friction, clamp_mask, self._yield_kn, max(applied, 1.0) / s,
                       self._newton_problem())
            start = None if x0 is None else np.asarray(x0, dtype=float)
            if start is not None and start.shape == (3 * n,) and np.isfinite(start).all():
                start = start / s
                warm, changes = _newton_solve(kkt, start, kkt.guess(start, *ACTIVE_TOLERANCE),
                                              ACTIVE_SET_CHANGES)
                NEWTON_STATS.add('set-changes', changes)
                solution = None if warm.failure else _checked(
                    configuration, wrench, warm.x * s, applied,
                    self._constants, variant, 'newton', warm.iterations)
                if solution is not None:
                    NEWTON_STATS.add('warm')
                    return solution
                NEWTON_STATS.add('warm-fallback')
        if method in ('newton', 'conic'):
            conic = _solve_conic(configuration, law, coef, x_full, free, b, mu, no_friction)
            if conic is not None:
                forces = unpack(conic[0]).copy() * s
                residual = float(np.linalg.norm(configuration @ forces + wrench))
                f = forces.reshape(-1, 3)
                q_norm = np.hypot(f[:, 0], f[:, 1])
                if _acceptable(residual, f, q_norm - mu * f[:, 2], applied, tol):
                    energy = _energy_and_gradient(unpack(conic[0]), law, coef, False)[0]
                    if kkt is not None:
                        x_conic = forces / s
                        polish, changes = _newton_solve(
                            kkt, x_conic, kkt.guess(x_conic, *CONIC_ACTIVE_TOLERANCE),
                            ACTIVE_SET_CHANGES, reference_energy=energy)
                        NEWTON_STATS.add('set-changes', changes)
                        solution = None if polish.failure else _checked(
                            configuration, wrench, polish.x * s, applied,
                            self._constants, variant, 'conic+newton',
                            conic[1] + polish.iterations)
                        if solution is not None:
                            NEWTON_STATS.add('polish')
                            return solution
                        NEWTON_STATS.add('polish-rejected')
                    return _solution(f, residual, applied, energy, conic[1], self._constants,
                                     variant, 'conic')

        # SLSQP: the fallback when the conic programme is not certified, and the reference.
        a_free = configuration[:, free]

        def objective(z):
            value, grad = _energy_and_gradient(unpack(z), law, coef)
            return value, grad[free]

        # Cone mu P - |Q| >= 0 for every contact that may carry friction, and its Jacobian
        # with respect to z (a contact with Q fixed to 0 is inside its cone for any P >= 0).
        col = np.full(3 * n, -1)
        col[free] = np.arange(free.size)
        cone_idx = np.flatnonzero(~no_friction)
        rows = np.arange(cone_idx.size)
        mu_c = mu[cone_idx]
        qx_col, qy_col, p_col = col[3 * cone_idx], col[3 * cone_idx + 1], col[3 * cone_idx + 2]
        has_p = p_col >= 0
        jac = np.zeros((cone_idx.size, free.size))
        jac[rows[has_p], p_col[has_p]] = mu_c[has_p]

        def cone(z):
            f = unpack(z).reshape(-1, 3)[cone_idx]
            return mu_c * f[:, 2] - np.sqrt(f[:, 0] ** 2 + f[:, 1] ** 2 + _CONE_EPS ** 2)

        def cone_jac(z):
            f = unpack(z).reshape(-1, 3)[cone_idx]
            norm = np.sqrt(f[:, 0] ** 2 + f[:, 1] ** 2 + _CONE_EPS ** 2)
            jac[rows, qx_col] = -f[:, 0] / norm
            jac[rows, qy_col] = -f[:, 1] / norm
            return jac

        constraints = [{'type': 'eq', 'fun': lambda z: a_free @ z + b, 'jac': lambda z: a_free}]
        if cone_idx.size:
            constraints.append({'type': 'ineq', 'fun': cone, 'jac': cone_jac})

        bounds = []
        for k in free:
            i, j = divmod(int(k), 3)
            bounds.append((0.0, law.yield_force[i] / s) if j == 2 else (None, None))

        if x0 is not None:
            z0 = np.asarray(x0, dtype=float)[free] / s
        else:
            z0 = np.linalg.lstsq(a_free, -b, rcond=None)[0]
        for j, k in enumerate(free):
            if k % 3 == 2:
                z0[j] = min(max(z0[j], 1e-3), bounds[j][1])

        def attempt(start):
            for restart in range(2):
                result = optimize.minimize(
                    objective, start, jac=True, method='SLSQP', bounds=bounds,
                    constraints=constraints, options={'ftol': 1e-12, 'maxiter': 500})
                forces = unpack(result.x).copy() * s
                residual = float(np.linalg.norm(configuration @ forces + wrench))
                f = forces.reshape(-1, 3)
                q_norm = np.hypot(f[:, 0], f[:, 1])
                cone_violation = q_norm - mu * f[:, 2]
                ok = _acceptable(residual, f, cone_violation, applied, tol)
                # SLSQP sometimes stops in equilibrium with a contact a hair outside its
                # friction cone (contacts sit on the cone here); one restart from that point
                # finishes it.
                if ok or restart or residual > RESIDUAL_TOLERANCE * max(applied, 1.0) \
                        or cone_violation.max() > 1e-3 * max(applied, 1.0):
                    break
                start = result.x
            return ok, result, residual, f, q_norm

        ok, result, residual, f, q_norm = attempt(z0)
        if not ok:
            # From a least-squares start SLSQP can stall on an infeasible linearisation
            # ("Inequality constraints incompatible"); a strictly feasible start (a linear
            # programme with the cones shrunk to inscribed polygons) avoids that.
            feasible = _feasible_start(configuration, wrench, x_full, free, mu, no_friction,
                                       law.yield_force)
            if feasible is not None:
                ok, result, residual, f, q_norm = attempt(feasible)
        if not ok and not (np.isfinite(residual) and np.all(np.isfinite(f))):
            raise StaticModelError(
                f'the static solution is not finite (residual {residual:.3g} N for an applied '
                f'load of {applied:.3g} N): the loads are outside the range the solver can '
                f'represent; check the workpiece mass (density) and the clamp forces')
        if not ok:
            raise StaticModelError(_diagnose(configuration, clamp_idx, clamp_forces, wrench, mu,
                                             law, names, result, residual, applied,
                                             no_friction, variant))
        return _solution(f, residual, applied, float(result.fun), int(result.nit),
                         self._constants, variant, 'slsqp')

    def _newton_problem(self) -> _NewtonProblem:
        """The compiled Newton's constant arguments (:data:`NEWTON_SYSTEMS`)."""
        if self._newton is None:
            self._newton = NEWTON_SYSTEMS.get(self.configuration, self.law, self.coef,
                                              self.free, self.mu, self.no_friction)
        return self._newton


def _constants(law: ContactLaw, coef, mu, yield_force) -> tuple:
    """What :func:`_fields` takes of the contact law, the energy coefficients (solver
    units), friction and the yield limits [N], as contiguous float arrays (once per
    :class:`StaticProblem`)."""
    c = np.ascontiguousarray
    return tuple(c(a, dtype=float) for a in (law.compliance_factor, law.radius, law.modulus,
                                             law.element, mu, yield_force, *coef))


def _checked(configuration, wrench, forces, applied, constants, variant, method,
             iterations) -> StaticSolution | None:
    """The StaticSolution of a Newton solution ``forces`` (3n,) [N], checked as every other
    (:func:`_acceptable`'s checks: equilibrium, compression, cones, finiteness, made in
    the compiled call that derives its fields, :func:`_fields`); None if it fails (never
    seen: the KKT verification is stricter). Its energy is the kernel's
    (:func:`complementary_energy`'s to rounding)."""
    r = configuration @ forces + wrench
    residual = math.sqrt(r.dot(r))          # np.linalg.norm's number, without its handling
    ok, fields, energy = _fields(forces, residual, applied, constants)
    if not ok:
        return None
    return _built(fields, residual, applied, energy, iterations, variant, method)


def _acceptable(residual: float, f: np.ndarray, cone_violation: np.ndarray, applied: float,
                tol: float) -> bool:
    """Equilibrium, compression and the friction cone hold, and every number is finite."""
    return bool(math.isfinite(residual) and np.isfinite(f).all()
                and residual <= RESIDUAL_TOLERANCE * max(applied, 1.0)
                and (f[:, 2] >= -tol).all() and (cone_violation <= tol).all())


def _fields(forces, residual, applied, constants) -> tuple[bool, tuple, float]:
    """(the checks of :func:`_acceptable` hold, the StaticSolution arrays (P, Q, contact
    deformation (eq. 3.10), element deflection, friction and yield utilisation), the
    complementary energy [mJ]) of forces (3n,) [N] with equilibrium residual ``residual``
    [N]: :func:`kernels.static_solution`, then the cube roots by numpy (the numbers of the
    numpy code this replaced, bit for bit; the energy to rounding)."""
    factor = constants[0]
    n = factor.size
    p, q, element = np.empty(n), np.empty((n, 2)), np.empty((n, 3))
    friction, roots, values = np.empty(n), np.empty((3, n)), np.empty(1)
    ok = _kernels().static_solution(
        np.ascontiguousarray(forces, dtype=float), residual, *constants[1:], float(applied),
        RESIDUAL_TOLERANCE, p, q, element, friction, roots, values)
    np.cbrt(roots, out=roots)
    a = roots[0]
    contact = np.empty((n, 3))
    if (a > 0).all():          # every contact pressed (as a rule): no 0 / 0 to mask
        contact[:, :2] = q * factor[:, None] / (8.0 * a[:, None])
    else:
        with np.errstate(divide='ignore', invalid='ignore'):
            contact[:, :2] = np.where(a[:, None] > 0, q * factor[:, None] / (8.0 * a[:, None]),
                                      0.0)
    contact[:, 2] = roots[1]
    return bool(ok), (p, q, contact, element, friction, roots[2]), float(values[0])


def _built(fields, residual, applied, energy, iterations, variant, method) -> StaticSolution:
    """The StaticSolution of :func:`_fields`' arrays; ``energy`` in mJ."""
    p, q, contact, element, friction, yielding = fields
    return StaticSolution(
        normal_force=p, tangential_force=q, contact_deformation=contact,
        element_deformation=element, residual=residual,
        relative_residual=residual / max(applied, 1.0), applied_load=applied,
        complementary_energy=energy / ENERGY_SCALE, iterations=iterations,
        friction_utilisation=friction, yield_utilisation=yielding, variant=variant,
        method=method)


def _solution(f, residual, applied, energy, iterations, constants, variant,
              method) -> StaticSolution:
    """The StaticSolution of forces ``f`` (n, 3) [N] that passed :func:`_acceptable` (the
    conic and SLSQP answers: their ``residual`` [N] and ``energy`` [mJ] as computed); the
    fields as :func:`_checked`'s (:func:`_fields`)."""
    _, fields, _ = _fields(f.ravel(), residual, applied, constants)
    return _built(fields, residual, applied, energy, iterations, variant, method)


def _solve_conic(configuration, law, coef, x_full, free, b, mu, no_friction):
    """The static model (3.19) as a conic programme solved by Clarabel (interior point).

    Per contact, in solver units (kN, mJ): t >= P^(5/3) and w <= P^(1/3) (power cones),
    u w >= |Q|^2 (a rotated second-order cone), so that the energy is N t + T u + the
    springs' quadratic terms; the friction cone |Q| <= mu P is second-order; P >= 0 and
    P <= P_y are linear; equilibrium is the zero cone. Returns (free components [kN],
    iterations) or None when Clarabel did not solve it to a certified optimum.

    The programme's structure (:class:`_ConicProgram`) does not depend on the clamp forces;
    it is kept for the next call with the same [S], contact law and friction
    (:data:`CONIC_PROGRAMS`), and only the clamp-force terms are filled in per call.
    """
    program = CONIC_PROGRAMS.get(configuration, law, coef, free, mu, no_friction)
    p_mat, q_vec, a_mat, rhs, cones = program.data(x_full, b)
    settings = clarabel.DefaultSettings()
    settings.verbose = False
    settings.tol_gap_abs = settings.tol_gap_rel = settings.tol_feas = 1e-10
    try:
        solver = clarabel.DefaultSolver(p_mat, q_vec, a_mat, rhs, cones, settings)
        solution = solver.solve()
    except (ValueError, RuntimeError):    # data it cannot take: SLSQP gets the problem
        return None
    # The duality gap is the certificate of optimality (with the constant energy of the
    # fixed components left out of both objectives).
    gap = abs(solution.obj_val - solution.obj_val_dual)
    if (solution.status != clarabel.SolverStatus.Solved or not np.isfinite(gap)
            or gap > GAP_TOLERANCE * max(abs(solution.obj_val), 1e-9)):
        return None
    return np.asarray(solution.x[:program.free_count]), int(solution.iterations)


class _ConicProgram:
    """The conic programme of :func:`_solve_conic` without its clamp-force terms: the
    matrices and cones for one [S], contact law, set of free components and friction.
    :meth:`data` fills in what the fixed (clamp) normal forces change: the equilibrium
    right-hand side, and for a clamp that carries friction its quadratic tangential energy
    T Q^2 / P^(1/3) and its cone radius mu P."""

    def __init__(self, configuration, law, coef, free, mu, no_friction):
        n = configuration.shape[1] // 3
        normal, tangential, spring = coef
        col = np.full(3 * n, -1)
        col[free] = np.arange(free.size)
        nv = free.size
        self.free_count = nv
        quad = 2.0 * spring.ravel()[free]             # (1/2) z' P z = spring f^2
        linear: list[tuple[int, float]] = []
        rows: list[int] = []
        cols: list[int] = []
        vals: list[float] = []
        rhs: list[float] = []
        cones: list = []
        # (contact, rhs row of its cone radius, Q_x and Q_y columns) of the clamps whose P
        # is fixed and that carry friction.
        fixed_friction: list[tuple[int, int, int, int]] = []

        def row(entries, value=0.0):
            r = len(rhs)
            for c, v in entries:
                rows.append(r)
                cols.append(c)
                vals.append(v)
            rhs.append(value)

        # Equilibrium: a_free z + b = 0  ->  s = -b - a_free z = 0 (b filled in by data()).
        a_free = configuration[:, free]
        for i in range(6):
            row([(j, a_free[i, j]) for j in range(nv) if a_free[i, j] != 0.0])
        cones.append(clarabel.ZeroConeT(6))
        bounds = 0
        for i in range(n):
            p = col[3 * i + 2]
            if p >= 0:
                row([(p, -1.0)])                                       # P >= 0
                bounds += 1
                limit = law.yield_force[i] / FORCE_SCALE
                if np.isfinite(limit):
                    row([(p, 1.0)], limit)                               # P <= P_y
                    bounds += 1
        cones.append(clarabel.NonnegativeConeT(bounds))
        extra = nv

        def new_var(cost):
            nonlocal extra
            linear.append((extra, cost))
            extra += 1
            return extra - 1

        for i in range(n):
            p, qx, qy = col[3 * i + 2], col[3 * i], col[3 * i + 1]
            if p >= 0:
                t = new_var(normal[i])
                row([(t, -1.0)])
                row([], 1.0)
                row([(p, -1.0)])
                cones.append(clarabel.PowerConeT(0.6))               # t^(3/5) >= |P|
            if no_friction[i] or qx < 0:
                continue
            if p >= 0:
                u = new_var(tangential[i])
                w = new_var(0.0)
                row([(p, -1.0)])
                row([], 1.0)
                row([(w, -1.0)])
                cones.append(clarabel.PowerConeT(1.0 / 3.0))         # P^(1/3) >= |w|
                row([(u, -1.0), (w, -1.0)])
                row([(qx, -2.0)])
                row([(qy, -2.0)])
                row([(u, -1.0), (w, 1.0)])
                cones.append(clarabel.SecondOrderConeT(4))           # u w >= |Q|^2
                row([(p, -mu[i])])
            else:                            # P fixed: the tangential energy is quadratic
                fixed_friction.append((i, len(rhs), qx, qy))
                row([])                                               # mu P (data())
            row([(qx, -1.0)])
            row([(qy, -1.0)])
            cones.append(clarabel.SecondOrderConeT(3))               # |Q| <= mu P
        size = extra
        self.quad = np.concatenate((quad, np.zeros(size - nv)))
        self.q_vec = np.zeros(size)
        for j, c in linear:
            self.q_vec[j] = c
        self.a_mat = sparse.csc_matrix((vals, (rows, cols)), shape=(len(rhs), size))
        self.rhs = np.array(rhs)
        self.cones = cones
        self.tangential = np.asarray(tangential, dtype=float)
        self.mu = np.asarray(mu, dtype=float)
        self.fixed_friction = fixed_friction

    def data(self, x_full, b):
        """(P, q, A, b, cones) of Clarabel for the fixed components ``x_full`` [kN] and the
        equilibrium offset ``b`` [kN] (a_free z + b = 0)."""
        quad = self.quad.copy()
        rhs = self.rhs.copy()
        rhs[:6] = -b
        for i, r, qx, qy in self.fixed_friction:
            p_fixed = x_full[3 * i + 2]
            if p_fixed > 0:                  # else the cone (radius 0) fixes Q = 0
                quad[qx] += 2.0 * self.tangential[i] / np.cbrt(p_fixed)
                quad[qy] += 2.0 * self.tangential[i] / np.cbrt(p_fixed)
            rhs[r] = self.mu[i] * p_fixed
        size = quad.size
        p_mat = sparse.csc_matrix((quad, np.arange(size), np.arange(size + 1)),
                                  shape=(size, size))
        return p_mat, self.q_vec, self.a_mat, rhs, self.cones


class _ProgramCache:
    """The last ``size`` programmes built by ``factory`` (:class:`_ConicProgram`; the Newton
    systems' structures per active set), by the exact bytes of what defines them. ``size``
    0 builds every programme anew (the reference path of the benchmarks). Thread-safe:
    nodes may solve in worker threads."""

    def __init__(self, size: int = 8, factory=None):
        self.size = size
        self.factory = factory or _ConicProgram
        self._programs: collections.OrderedDict = collections.OrderedDict()
        self._lock = threading.Lock()

    def get(self, configuration, law, coef, free, mu, no_friction):
        if self.size <= 0:
            return self.factory(configuration, law, coef, free, mu, no_friction)
        key = b''.join(np.ascontiguousarray(a, dtype=float).tobytes() for a in (
            configuration, *coef, free, mu, no_friction, law.yield_force)) + \
            repr(np.shape(configuration)).encode()
        with self._lock:
            program = self._programs.get(key)
            if program is not None:
                self._programs.move_to_end(key)
                return program
        program = self.factory(configuration, law, coef, free, mu, no_friction)
        with self._lock:
            self._programs[key] = program
            while len(self._programs) > self.size:
                self._programs.popitem(last=False)
        return program

    def clear(self) -> None:
        with self._lock:
            self._programs.clear()


CONIC_PROGRAMS = _ProgramCache()   # the conic programmes kept between solves


def _feasible_start(configuration, wrench, x_fixed, free, mu, no_friction, yield_force,
                    sides: int = 16):
    """A point [kN] of the free components (``x_fixed`` [kN] holds the fixed ones) inside
    every friction cone (the inscribed polygon at 90 % of mu) in equilibrium, with every
    free normal force >= 1 N if possible; None if the linear programme has no solution."""
    n = configuration.shape[1] // 3
    theta = 2.0 * np.pi * np.arange(sides) / sides
    rows = []
    for i in np.flatnonzero(~no_friction):
        for th in theta:
            row = np.zeros(3 * n)
            row[3 * i], row[3 * i + 1] = np.cos(th), np.sin(th)
            row[3 * i + 2] = -0.9 * mu[i] * np.cos(np.pi / sides)
            rows.append(row[free])
    fixed = np.setdiff1d(np.arange(3 * n), free)
    b_eq = -(wrench / FORCE_SCALE + configuration[:, fixed] @ x_fixed[fixed])
    for low in (1e-3, 0.0):
        bounds = []
        for k in free:
            contact, component = divmod(int(k), 3)
            limit = yield_force[contact] / FORCE_SCALE
            bounds.append((low, limit if np.isfinite(limit) else None) if component == 2
                          else (None, None))
        lp = optimize.linprog(np.zeros(free.size), A_ub=np.array(rows) if rows else None,
                              b_ub=np.zeros(len(rows)) if rows else None,
                              A_eq=configuration[:, free], b_eq=b_eq, bounds=bounds,
                              method='highs')
        if lp.status == 0:
            return lp.x
    return None


def _no_friction_mask(variant: str, clamp_mask: np.ndarray) -> np.ndarray:
    """(n,) contacts whose tangential static force the variant fixes to zero."""
    if variant == 'frictionless':
        return np.ones(clamp_mask.size, dtype=bool)
    if variant == 'clamp-loads':
        return clamp_mask.copy()
    return np.zeros(clamp_mask.size, dtype=bool)


def _diagnose(configuration, clamp_idx, clamp_forces, wrench, mu, law, names, result,
              residual, applied, no_friction=None, variant='optimum') -> str:
    """Explain why the static model failed: infeasible (LP proof) or not converged."""
    n = configuration.shape[1] // 3
    # Outer polygon of each friction cone (16 sides, circumscribed): if even this relaxed
    # problem has no solution, the exact one has none either.
    sides = 16
    theta = 2.0 * np.pi * np.arange(sides) / sides
    rows, rhs = [], []
    circum = 1.0 / np.cos(np.pi / sides)
    for i in range(n):
        for th in theta:
            row = np.zeros(3 * n)
            row[3 * i] = np.cos(th)
            row[3 * i + 1] = np.sin(th)
            row[3 * i + 2] = -mu[i] * circum
            rows.append(row)
            rhs.append(0.0)
    no_friction = np.zeros(n, dtype=bool) if no_friction is None else no_friction
    bounds: list[tuple[float | None, float | None]] = []
    for k in range(3 * n):
        i, j = divmod(k, 3)
        if j != 2:
            bounds.append((0.0, 0.0) if no_friction[i] else (None, None))
        elif i in clamp_idx:
            force = clamp_forces[list(clamp_idx).index(i)] / FORCE_SCALE
            bounds.append((force, force))
        else:
            limit = law.yield_force[i] / FORCE_SCALE
            bounds.append((0.0, None if not np.isfinite(limit) else limit))
    lp = optimize.linprog(np.zeros(3 * n), A_ub=np.array(rows), b_ub=np.array(rhs),
                          A_eq=configuration, b_eq=-wrench / FORCE_SCALE, bounds=bounds,
                          method='highs')
    if lp.status == 2:
        locator_p = [k for k in range(2, 3 * n, 3) if k // 3 not in clamp_idx]
        relaxed = [(b[0], None) if k in locator_p else b for k, b in enumerate(bounds)]
        unbounded = (optimize.linprog(
            np.zeros(3 * n), A_ub=np.array(rows), b_ub=np.array(rhs), A_eq=configuration,
            b_eq=-wrench / FORCE_SCALE, bounds=relaxed, method='highs')
            if relaxed != bounds else lp)
        if unbounded.status == 0:
            return ('yield exceeded: the workpiece can only be held with a locator force above '
                    'the contact yield limit (eq. 3.18)')
        clamp_text = ', '.join(f'{names[i]} {f:.0f} N' for i, f in zip(
            clamp_idx, clamp_forces, strict=True))
        where = {'optimum': f'within the friction cones (mu = {mu.min():g})',
                 'clamp-loads': f'with no friction at the clamps (static variant clamp-loads)'
                                f' and the locators within their cones (mu = {mu.min():g})',
                 'frictionless': 'without friction (static variant frictionless)'}[variant]
        return (f'the clamps cannot hold the workpiece: no contact forces balance the weight '
                f'and the clamp forces ({clamp_text}) {where} with every contact in '
                f'compression')
    return (f'the static model did not converge: {result.message} (residual {residual:.3g} N '
            f'of {applied:.3g} N applied after {result.nit} iterations)')


def solve_static_kkt(configuration: np.ndarray, law: ContactLaw, clamp_mask: np.ndarray,
                     clamp_forces: np.ndarray, weight: np.ndarray,
                     x0: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Second formulation, for cross-checks: Newton on the KKT stationarity conditions.

    Valid only when no inequality is active (every contact sticks with P > 0). Unknowns:
    the free forces and the multipliers lambda of equilibrium, which are the static
    rigid-body displacement q_s of the workpiece [m, rad]: the compatibility
    delta(f) = -[S]^T q_s holds for every free force component. Returns (forces [N], q_s).
    """
    n = configuration.shape[1] // 3
    clamp_idx = np.flatnonzero(np.asarray(clamp_mask, dtype=bool))
    fixed = 3 * clamp_idx + 2
    free = np.setdiff1d(np.arange(3 * n), fixed)
    wrench = np.concatenate((weight, np.zeros(3)))
    x_full = np.zeros(3 * n)
    x_full[fixed] = np.asarray(clamp_forces) / FORCE_SCALE
    a_free = configuration[:, free]
    b = (configuration[:, fixed] @ (np.asarray(clamp_forces)) + wrench) / FORCE_SCALE
    coef = _coefficients(law)
    # The gradient is in mJ/kN = 1e6 x [m], and so are the multipliers.
    lam_scale = ENERGY_SCALE * FORCE_SCALE

    def equations(u):
        x_full[free] = u[:free.size]
        _, grad = _energy_and_gradient(x_full, law, coef)
        return np.concatenate((grad[free] + a_free.T @ u[free.size:], a_free @ u[:free.size] + b))

    u0 = np.concatenate((np.asarray(x0, dtype=float)[free] / FORCE_SCALE, np.zeros(6)))
    sol = optimize.root(equations, u0, method='hybr', options={'xtol': 1e-13})
    if not sol.success:
        raise StaticModelError(f'KKT solve did not converge: {sol.message}')
    x_full[free] = sol.x[:free.size]
    return x_full * FORCE_SCALE, sol.x[free.size:] / lam_scale


# --- Newton on the KKT conditions of (3.19) (active set) ---------------------------------
#
# The Newton solve itself is compiled (:func:`kernels.kkt_solve`, one call per solve: in
# numpy a step was about 25 calls, 25-45 us of call overhead at these sizes); what is here
# prepares its arguments, counts, and words its outcome.


class _Stats:
    """Counts of how the Newton stage ended (:data:`NEWTON_STATS`), thread-safe."""

    KEYS = ('warm', 'warm-fallback', 'polish', 'polish-rejected', 'set-changes')

    def __init__(self):
        self._lock = threading.Lock()
        self.counts: collections.Counter[str] = collections.Counter()

    def add(self, key: str, value: int = 1) -> None:
        with self._lock:
            self.counts[key] += value

    def snapshot(self) -> dict[str, int]:
        with self._lock:
            return {k: self.counts[k] for k in self.KEYS}

    def clear(self) -> None:
        with self._lock:
            self.counts.clear()


NEWTON_STATS = _Stats()

# Newton: at most NEWTON_ITERATIONS steps per active set, until the largest step is below
# NEWTON_TOLERANCE x the applied load; the canonical finish: the converged point rounded to
# a grid of _SNAP = 2^-26 (about 1.5e-8) of the load (the multipliers to 2^-26 of their
# largest), then at most FINISH_STEPS steps from there (one as a rule).
NEWTON_ITERATIONS = 30
NEWTON_TOLERANCE = 1e-9
FINISH_STEPS = 3
_SNAP = 2.0 ** -26
# Verification tolerances of a Newton solution (rounding is about 1e-15 of each scale).
KKT_ROUNDING = 1e-12       # the finish's target: |grad L| / the energy gradient's scale
KKT_STATIONARITY = 1e-10   # |grad of the Lagrangian| / the energy gradient's scale
KKT_EQUILIBRIUM = 1e-11    # |S f + w| / the applied load
KKT_FEASIBILITY = 1e-11    # cone and bound violation / the applied load


def _tolerances() -> np.ndarray:
    """The kernels' ``tolerances`` vector (indexed by kernels.T_*), from the constants
    above (read at each solve, so that they stay this module's settings; the array made
    again only when one changed)."""
    global _TOLERANCES
    values = (NEWTON_TOLERANCE, _SNAP, KKT_ROUNDING, KKT_STATIONARITY, KKT_EQUILIBRIUM,
              KKT_FEASIBILITY, GAP_TOLERANCE)
    if _TOLERANCES[0] != values:
        _TOLERANCES = (values, np.array(values))
    return _TOLERANCES[1]


_TOLERANCES: tuple = ((), np.empty(0))


_KERNELS = None


def _kernels():
    """The compiled Newton (:mod:`kernels`: numba loads on the first Newton solve, not
    with the package)."""
    global _KERNELS
    if _KERNELS is None:
        from fixture_nodes.model.mechanics import kernels
        _KERNELS = kernels
    return _KERNELS


@dataclasses.dataclass
class _ActiveSet:
    """Which inequalities of (3.19) hold as equalities: the friction cone |Q_i| = mu P_i
    (``cone``), lift-off P_i = 0 = Q_i (``lifted``), the yield limit P_i = P_y
    (``at_yield``); (n,) each."""

    cone: np.ndarray
    lifted: np.ndarray
    at_yield: np.ndarray
    stacked: np.ndarray | None = None     # (3, n) the three rows, when made so

    def key(self) -> bytes:
        return self.cone.tobytes() + self.lifted.tobytes() + self.at_yield.tobytes()

    def rows(self) -> np.ndarray:
        """(3, n) bool: the kernels' form."""
        if self.stacked is not None:
            return self.stacked
        return np.array((self.cone, self.lifted, self.at_yield), dtype=bool)


class _NewtonProblem:
    """What the compiled Newton takes that does not depend on the clamp forces, as
    contiguous arrays: [S], the free components, the energy coefficients (the springs'
    doubled: the Hessian's), friction, the variant's frictionless contacts. Kept between
    solves in :data:`NEWTON_SYSTEMS`."""

    def __init__(self, configuration, law, coef, free, mu, no_friction):
        normal, tangential, spring = coef
        # Copies: writable C arrays, the one layout the kernels are compiled for.
        self.configuration = np.array(configuration, dtype=float, order='C')
        self.free = np.array(free, dtype=np.int64)
        self.normal = np.array(normal, dtype=float)
        self.tangential = np.array(tangential, dtype=float)
        self.spring2 = np.array(2.0 * spring, dtype=float, order='C')
        self.mu = np.array(mu, dtype=float)
        self.no_friction = np.array(no_friction, dtype=bool)


# The compiled Newton's constant arguments (:class:`_NewtonProblem`) kept between solves.
NEWTON_SYSTEMS = _ProgramCache(factory=_NewtonProblem)


@dataclasses.dataclass
class _Kkt:
    """The KKT system of (3.19) in solver units (kN, mJ) for one solve: [S], the scaled
    weight wrench, the free components, the fixed ones (clamp normals, the variant's zero
    tangential components) in ``x_fixed``, energy coefficients, friction, yield limits."""

    configuration: np.ndarray     # (6, 3n)
    wrench: np.ndarray            # (6,) [kN, kN m]
    free: np.ndarray              # indices of the free components
    x_fixed: np.ndarray           # (3n,) [kN], the fixed components set, the free ones 0
    coef: tuple
    mu: np.ndarray                # (n,)
    no_friction: np.ndarray       # (n,) Q fixed to 0
    clamp_mask: np.ndarray        # (n,) P fixed
    yield_force: np.ndarray       # (n,) [kN], inf where not enforced
    load: float                   # applied load [kN] (>= 1 N)

    problem: _NewtonProblem       # the compiled Newton's constant arguments (NEWTON_SYSTEMS)

    @property
    def n(self) -> int:
        return self.mu.size

    def guess(self, x: np.ndarray, tolerance: float, lift: float) -> _ActiveSet:
        """The active set of a point x (3n,) [kN]: cones with |Q| >= (1 - tolerance) mu P,
        free normal forces below ``lift`` x the load (lifted) or within ``tolerance`` of
        P_y (:func:`kernels.kkt_guess`)."""
        rows = np.empty((3, self.n), dtype=bool)
        problem = self.problem
        _kernels().kkt_guess(np.ascontiguousarray(x, dtype=float), self.clamp_mask,
                             problem.no_friction, problem.mu, self.yield_force, self.load,
                             float(tolerance), float(lift), rows)
        return _ActiveSet(rows[0], rows[1], rows[2], rows)


def _energy_derivatives(f: np.ndarray, normal: np.ndarray, tangential: np.ndarray,
                        spring2: np.ndarray, dead: np.ndarray | None, hessian: bool = True):
    """Gradient (n, 3) and Hessian blocks (n, 9: row-major 3 x 3) of the energy [mJ, kN]
    N P^(5/3) + T |Q|^2 P^(-1/3) + sum_j (1/2) spring2_j f_j^2 at forces f (n, 3) (eq.
    3.11-3.13 per contact), by the compiled Newton's own :func:`kernels.energy_derivatives`.
    ``dead`` (n,) marks contacts with P = 0 = Q (lifted; their ``normal`` and
    ``tangential`` must be 0): their rows are the springs' (zero)."""
    n = f.shape[0]
    grad, hess = np.empty((n, 3)), np.empty((n, 9))
    _kernels().energy_derivatives(
        np.ascontiguousarray(f, dtype=float), np.ascontiguousarray(normal, dtype=float),
        np.ascontiguousarray(tangential, dtype=float),
        np.ascontiguousarray(spring2, dtype=float),
        np.zeros(n, dtype=bool) if dead is None else np.ascontiguousarray(dead, dtype=bool),
        hessian, grad, hess)
    return grad, (hess if hessian else None)


@dataclasses.dataclass
class _NewtonResult:
    x: np.ndarray                  # (3n,) [kN]
    displacement: np.ndarray       # (6,) lambda [mJ/kN = 1e-6 m]: the static rigid-body
    #                                displacement (solve_static_kkt)
    cone_multiplier: np.ndarray    # (n,) nu_i [mJ/kN] on the active cones, 0 elsewhere
    iterations: int
    failure: str                   # '' when the KKT conditions are verified
    converged: bool = False        # Newton converged (the failure, if any, is the KKT check)
    active: _ActiveSet | None = None   # the active set it ended on


# What ended a Newton solve before the verification (kernels' outcome codes 1-4).
_NOT_CONVERGED = {1: 'more active constraints than variables',
                  2: 'Newton did not converge on the active set',
                  3: 'Newton did not converge from the rounded point',
                  4: 'a contact lifts off'}


def _kkt_solve(kkt: _Kkt, x: np.ndarray, active: _ActiveSet,
               reference_energy: float | None = None,
               max_changes: int = 0) -> tuple[_NewtonResult, int]:
    """Newton on the KKT conditions from x (3n,) [kN] on ``active``: stationarity grad Pi +
    [S]^T lambda + sum nu_i grad(|Q_i| - mu P_i) = 0 on the variables (the free components
    less the lifted contacts and the P at their yield limit), equilibrium [S] f + w = 0,
    |Q_i| = mu P_i on the active cones, each step cut so that every live P stays > 0,
    started with least-squares cone multipliers. Where the converged point has a cone
    multiplier < 0, a cone exceeded or a lifted contact pressed, up to ``max_changes``
    corrected active sets (:func:`_correct`), Newton going on from that point. Then the
    canonical finish: the converged point and multipliers rounded to a grid (:data:`_SNAP`)
    and Newton steps from there until the stationarity residual is at rounding
    (:data:`KKT_ROUNDING`; one step as a rule), so that the answer does not depend on the
    start (bit for bit, unless a component lies within rounding of a grid midpoint, about
    1e-7 per component). Then the KKT conditions are verified (:func:`_verify`). All of it
    is one compiled call (:func:`kernels.kkt_solve`). Returns (the result, the number of
    set changes)."""
    k = _kernels()
    problem, n = kkt.problem, kkt.n
    x_out, lam, nu = np.empty(3 * n), np.empty(6), np.empty(n)
    sets, info, values = np.empty((3, n), dtype=bool), np.empty(3, dtype=np.int64), np.empty(2)
    code = int(k.kkt_solve(
        problem.configuration, kkt.wrench, problem.free, kkt.x_fixed, problem.normal,
        problem.tangential, problem.spring2, problem.mu, problem.no_friction, kkt.clamp_mask,
        kkt.yield_force, kkt.load, np.ascontiguousarray(x, dtype=float), active.rows(),
        max_changes, NEWTON_ITERATIONS, FINISH_STEPS,
        math.nan if reference_energy is None else float(reference_energy), _tolerances(),
        x_out, lam, nu, sets, info, values))
    changes = int(info[2])
    if code in _NOT_CONVERGED:
        return _NewtonResult(x_out, lam, nu, int(info[1]), _NOT_CONVERGED[code]), changes
    end = _ActiveSet(sets[0], sets[1], sets[2])
    result = _NewtonResult(x_out, lam, nu, int(info[1]), '', converged=True, active=end)
    result.failure = _verify(kkt, result, code, int(info[0]), values, reference_energy)
    if not result.failure and not ACCEPT_LIFT_OFF and (end.lifted > kkt.clamp_mask).any():
        lifted = np.flatnonzero(end.lifted & ~kkt.clamp_mask)     # a locator lifted
        result.failure = (f'contact {int(lifted[0]) + 1} lifted off (P = 0): not accepted '
                          f'(ACCEPT_LIFT_OFF)')
    return result, changes


def _verify(kkt: _Kkt, result: _NewtonResult, code: int, contact: int, values: np.ndarray,
            reference_energy: float | None) -> str:
    """'' when the Newton solution ``result`` satisfies the KKT conditions of (3.19) (so it
    is the optimum: the problem is convex), else what failed, from the verdict of the
    compiled verification (:func:`kernels.kkt_solve`: ``code``, the ``contact`` and the
    ``values`` it names): stationarity on the variables (the Lagrangian's gradient to
    :data:`KKT_STATIONARITY` of the energy gradient), equilibrium (:data:`KKT_EQUILIBRIUM`
    of the load), nu_i >= 0 on the active cones, the inactive cones and bounds strictly
    satisfied (:data:`KKT_FEASIBILITY` of the load), the dual cone at a lifted contact
    ([S]^T lambda separates it), the sign at the yield limit, and the energy not above
    ``reference_energy`` [mJ] (the conic solution's) beyond its certified gap."""
    k = _kernels()
    i = contact + 1
    if code == 0:
        return ''
    if code == k.STATIONARITY:
        return f'stationarity residual {values[0]:.2g}'
    if code == k.EQUILIBRIUM:
        return f'equilibrium residual {values[0]:.2g} of the load'
    if code == k.ENERGY:
        return (f'energy {values[1]:.12g} above the conic energy '
                f'{reference_energy or 0.0:.12g}')
    return {k.NOT_FINITE: 'not finite',
            k.CONE_LEFT: f'contact {i} leaves its friction cone (nu < 0)',
            k.CONE_REACHED: f'contact {i} reaches its friction cone',
            k.LIFTS_OFF: f'contact {i} lifts off',
            k.YIELD: 'a contact exceeds its yield limit',
            k.PRESSED: f'contact {i} is pressed at lift-off (multiplier < 0)',
            k.UNLOADS: 'a contact at its yield limit would unload (multiplier < 0)'}[code]


def _correct(kkt: _Kkt, x: np.ndarray, lam: np.ndarray, nu: np.ndarray,
             active: _ActiveSet) -> _ActiveSet | None:
    """The active set after Newton converged at x (3n,) [kN] with multipliers lambda and
    nu (n,): cones with nu_i < 0 released, cones exceeded added, lifted locators that
    [S]^T lambda presses (outside the dual cone) put back in contact
    (:func:`kernels.kkt_correct`, as in the compiled Newton); None when nothing is to
    change."""
    problem = kkt.problem
    new = np.empty((3, kkt.n), dtype=bool)
    if not _kernels().kkt_correct(problem.configuration, problem.mu, problem.no_friction,
                                  kkt.clamp_mask, np.ascontiguousarray(x, dtype=float),
                                  np.ascontiguousarray(lam, dtype=float),
                                  np.ascontiguousarray(nu, dtype=float), active.rows(),
                                  kkt.load, _tolerances(), new):
        return None
    return _ActiveSet(new[0], new[1], new[2])


def _newton_solve(kkt: _Kkt, x: np.ndarray, active: _ActiveSet, changes: int,
                  reference_energy: float | None = None) -> tuple[_NewtonResult, int]:
    """:func:`_kkt_solve` with up to ``changes`` active-set changes, and once more from its
    end point on the set the failed verification implies; (the result, the number of set
    changes). Every set Newton ends on is verified: a change is never accepted unchecked."""
    result, done = _kkt_solve(kkt, x, active, reference_energy, changes)
    if result.failure and result.converged and result.active is not None and done < changes:
        new = _correct(kkt, result.x, result.displacement, result.cone_multiplier,
                       result.active)
        if new is not None:
            again, more = _kkt_solve(kkt, result.x, new, reference_energy,
                                     changes - done - 1)
            return again, done + 1 + more
    return result, done
