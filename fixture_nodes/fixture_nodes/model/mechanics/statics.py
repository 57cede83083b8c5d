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
METHODS = ('conic', 'slsqp')  # how solve_static solves (3.19)
GAP_TOLERANCE = 1.0e-7        # conic: primal-dual objective gap / objective (optimality)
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
    method: str = 'slsqp'             # the solver that produced it: 'conic' or 'slsqp'

    @property
    def forces(self) -> np.ndarray:
        """(3n,) force vector (Q_x, Q_y, P per contact), the layout of [S]'s columns."""
        return np.column_stack((self.tangential_force, self.normal_force)).ravel()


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


def _energy_and_gradient(x: np.ndarray, law: ContactLaw, coef=None):
    """Energy [mJ] and its gradient for the scaled force vector x [kN]."""
    normal, tangential, spring = coef if coef is not None else _coefficients(law)
    f = x.reshape(-1, 3)
    qx, qy, p = f[:, 0], f[:, 1], np.maximum(f[:, 2], 1e-12)
    q2 = qx * qx + qy * qy
    p13 = np.cbrt(p)
    p23 = p13 * p13
    energy = (np.sum(normal * p * p23)                       # (3/5) c P^(5/3)
              + np.sum(tangential * q2 / p13) + np.sum(spring * f * f))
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
                 method: str = 'conic') -> StaticSolution:
    """Solve the static model (eq. 3.19).

    ``configuration`` is [S] (6 x 3n) about the CG, ``clamp_mask`` (n,) marks the clamps
    whose normal forces are fixed to ``clamp_forces`` [N] (one per clamp, config order),
    ``weight`` [N] is m g in the fixture frame, ``friction`` is mu_s (scalar or per
    contact). ``x0`` is an optional warm start (3n force vector [N]). Raises
    StaticModelError with the reason when no valid solution exists. ``yield_limit``
    False drops constraint (3.18); the solution still reports each contact's yield
    utilisation P / (S_y pi a^2). ``variant`` is one of :data:`STATIC_VARIANTS` (module
    docstring): which tangential forces are fixed to zero. ``method`` ``'conic'``
    (Clarabel; SLSQP when it fails) or ``'slsqp'`` (SLSQP only, warm-started from ``x0``).
    """
    if variant not in STATIC_VARIANTS:
        raise ValueError(f'static variant must be one of {", ".join(STATIC_VARIANTS)}, '
                         f'got {variant!r}')
    if method not in METHODS:
        raise ValueError(f'static method must be one of {", ".join(METHODS)}, got {method!r}')
    n = configuration.shape[1] // 3
    names = names or [f'contact {i + 1}' for i in range(n)]
    mu = np.broadcast_to(np.asarray(friction, dtype=float), (n,))
    clamp_mask = np.asarray(clamp_mask, dtype=bool)
    clamp_forces = np.asarray(clamp_forces, dtype=float)
    if clamp_forces.shape != (int(clamp_mask.sum()),):
        raise StaticModelError(f'expected {int(clamp_mask.sum())} clamp forces, got '
                               f'{clamp_forces.shape[0]}')
    if not np.all(np.isfinite(clamp_forces)) or np.any(clamp_forces < 0):
        raise StaticModelError(f'clamp forces must be finite and >= 0 N, got {clamp_forces}')
    weight = np.asarray(weight, dtype=float)
    if not np.all(np.isfinite(weight)) or not np.all(np.isfinite(configuration)):
        raise StaticModelError(f'the weight {weight} N and [S] must be finite')
    clamp_idx = np.flatnonzero(clamp_mask)
    yield_force = law.yield_force
    if not yield_limit:
        law = dataclasses.replace(law, yield_force=np.full(n, np.inf))
    for i, force in zip(clamp_idx.tolist(), clamp_forces, strict=True):
        if force > law.yield_force[i]:
            raise StaticModelError(
                f'yield exceeded at {names[i]}: clamp force {force:.1f} N is above the '
                f'contact yield limit {law.yield_force[i]:.1f} N (eq. 3.18)')

    no_friction = _no_friction_mask(variant, clamp_mask)      # (n,) Q fixed to 0
    fixed = 3 * clamp_idx + 2                  # clamp normal components
    zero = np.concatenate((3 * np.flatnonzero(no_friction), 3 * np.flatnonzero(no_friction)
                           + 1))
    free = np.setdiff1d(np.arange(3 * n), np.concatenate((fixed, zero)))
    s = FORCE_SCALE
    a_free = configuration[:, free]
    wrench = np.concatenate((weight, np.zeros(3)))
    b = (configuration[:, fixed] @ clamp_forces + wrench) / s   # S f + w = 0
    coef = _coefficients(law)

    x_full = np.zeros(3 * n)
    x_full[fixed] = clamp_forces / s

    def unpack(z):
        x_full[free] = z
        return x_full

    with np.errstate(over='ignore'):     # an absurd weight overflows: the check below says so
        applied = float(np.linalg.norm(weight) + clamp_forces.sum())
    tol = 1e-6 * max(applied, 1.0)

    if not np.isfinite(applied) or not np.all(np.isfinite(b)):
        raise StaticModelError(f'the applied load ({applied:.3g} N) is out of the range the '
                               f'static model can represent')
    if method == 'conic':
        conic = _solve_conic(configuration, law, coef, x_full, free, b, mu, no_friction)
        if conic is not None:
            forces = unpack(conic[0]).copy() * s
            residual = float(np.linalg.norm(configuration @ forces + wrench))
            f = forces.reshape(-1, 3)
            q_norm = np.hypot(f[:, 0], f[:, 1])
            if _acceptable(residual, f, q_norm - mu * f[:, 2], applied, tol):
                energy = _energy_and_gradient(unpack(conic[0]), law, coef)[0]
                return _solution(f, q_norm, residual, applied, energy, conic[1], law, mu,
                                 yield_force, variant, 'conic')

    # SLSQP: the fallback when the conic programme is not certified, and the reference.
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
    return _solution(f, q_norm, residual, applied, float(result.fun), int(result.nit), law,
                     mu, yield_force, variant, 'slsqp')


def _acceptable(residual: float, f: np.ndarray, cone_violation: np.ndarray, applied: float,
                tol: float) -> bool:
    """Equilibrium, compression and the friction cone hold, and every number is finite."""
    return bool(np.isfinite(residual) and np.all(np.isfinite(f))
                and residual <= RESIDUAL_TOLERANCE * max(applied, 1.0)
                and np.all(f[:, 2] >= -tol) and np.all(cone_violation <= tol))


def _solution(f, q_norm, residual, applied, energy, iterations, law, mu, yield_force, variant,
              method) -> StaticSolution:
    """The StaticSolution of checked forces ``f`` (n, 3) [N]; ``energy`` in mJ."""
    p = np.maximum(f[:, 2], 0.0)
    a = np.cbrt(0.75 * p * law.radius / law.modulus)
    with np.errstate(divide='ignore', invalid='ignore'):
        tangential_def = np.where(a[:, None] > 0, f[:, :2] * law.compliance_factor[:, None]
                                  / (8.0 * a[:, None]), 0.0)
        utilisation = np.where(p > 0, q_norm / (mu * p), 0.0)
    contact_def = np.column_stack((tangential_def, law.normal_deformation(p)))
    return StaticSolution(
        normal_force=p, tangential_force=f[:, :2].copy(), contact_deformation=contact_def,
        element_deformation=f / law.element, residual=residual,
        relative_residual=residual / max(applied, 1.0), applied_load=applied,
        complementary_energy=energy / ENERGY_SCALE, iterations=iterations,
        friction_utilisation=utilisation,
        yield_utilisation=np.cbrt(p / yield_force), variant=variant, method=method)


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
            quad[qx] += 2.0 * self.tangential[i] / np.cbrt(p_fixed)
            quad[qy] += 2.0 * self.tangential[i] / np.cbrt(p_fixed)
            rhs[r] = self.mu[i] * p_fixed
        size = quad.size
        p_mat = sparse.csc_matrix((quad, np.arange(size), np.arange(size + 1)),
                                  shape=(size, size))
        return p_mat, self.q_vec, self.a_mat, rhs, self.cones


class _ProgramCache:
    """The last ``size`` conic programmes (:class:`_ConicProgram`), by the exact bytes of
    what defines them. ``size`` 0 builds every programme anew (the reference path of the
    benchmarks). Thread-safe: nodes may solve in worker threads."""

    def __init__(self, size: int = 8):
        self.size = size
        self._programs: collections.OrderedDict = collections.OrderedDict()
        self._lock = threading.Lock()

    def get(self, configuration, law, coef, free, mu, no_friction) -> _ConicProgram:
        if self.size <= 0:
            return _ConicProgram(configuration, law, coef, free, mu, no_friction)
        key = b''.join(np.ascontiguousarray(a, dtype=float).tobytes() for a in (
            configuration, *coef, free, mu, no_friction, law.yield_force)) + \
            repr(np.shape(configuration)).encode()
        with self._lock:
            program = self._programs.get(key)
            if program is not None:
                self._programs.move_to_end(key)
                return program
        program = _ConicProgram(configuration, law, coef, free, mu, no_friction)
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
