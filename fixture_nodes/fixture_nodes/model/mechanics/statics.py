"""The static model (thesis Section 3.4.1, eq. 3.10-3.19): contact forces due to clamping.

Minimise the total complementary energy of contacts (Hertz normal, Mindlin tangential) and
fixture elements (linear springs) subject to equilibrium with gravity and the clamp
forces, the friction cone, unilateral contact and the yield limit. The problem is convex
(P^(5/3) and Q^2 / P^(1/3) are convex for P > 0, the cone is second-order), so it has
one optimum; it is solved by scipy's SLSQP in kN and mJ with analytic gradients, and every
solution is checked against the equilibrium residual and the constraints.

Force vector layout: contact i owns entries 3i, 3i+1, 3i+2 = (Q_xi, Q_yi, P_i) in its
contact frame (x_i, y_i, z_i = inward normal), the forces the elements apply to the
workpiece, the same order as the columns of [S].
"""

from __future__ import annotations

import dataclasses

import numpy as np
from scipy import optimize

from fixture_nodes.model.mechanics.contact import ContactLaw

FORCE_SCALE = 1.0e3      # N per solver unit (kN)
ENERGY_SCALE = 1.0e3     # solver units per J (mJ)
RESIDUAL_TOLERANCE = 1.0e-6   # equilibrium residual / applied load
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
                 yield_limit: bool = True) -> StaticSolution:
    """Solve the static model (eq. 3.19).

    ``configuration`` is [S] (6 x 3n) about the CG, ``clamp_mask`` (n,) marks the clamps
    whose normal forces are fixed to ``clamp_forces`` [N] (one per clamp, config order),
    ``weight`` [N] is m g in the fixture frame, ``friction`` is mu_s (scalar or per
    contact). ``x0`` is an optional warm start (3n force vector [N]). Raises
    StaticModelError with the reason when no valid solution exists. ``yield_limit``
    False drops constraint (3.18); the solution still reports each contact's yield
    utilisation P / (S_y pi a^2).
    """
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
    clamp_idx = np.flatnonzero(clamp_mask)
    yield_force = law.yield_force
    if not yield_limit:
        law = dataclasses.replace(law, yield_force=np.full(n, np.inf))
    for i, force in zip(clamp_idx.tolist(), clamp_forces, strict=True):
        if force > law.yield_force[i]:
            raise StaticModelError(
                f'yield exceeded at {names[i]}: clamp force {force:.1f} N is above the '
                f'contact yield limit {law.yield_force[i]:.1f} N (eq. 3.18)')

    fixed = 3 * clamp_idx + 2                  # clamp normal components
    free = np.setdiff1d(np.arange(3 * n), fixed)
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

    def objective(z):
        value, grad = _energy_and_gradient(unpack(z), law, coef)
        return value, grad[free]

    # Cone mu P - |Q| >= 0 for every contact, and its Jacobian with respect to z.
    col = np.full(3 * n, -1)
    col[free] = np.arange(free.size)
    rows = np.arange(n)
    qx_col, qy_col, p_col = col[0::3], col[1::3], col[2::3]
    has_p = p_col >= 0
    jac = np.zeros((n, free.size))
    jac[rows[has_p], p_col[has_p]] = mu[has_p]

    def cone(z):
        f = unpack(z).reshape(-1, 3)
        return mu * f[:, 2] - np.sqrt(f[:, 0] ** 2 + f[:, 1] ** 2 + _CONE_EPS ** 2)

    def cone_jac(z):
        f = unpack(z).reshape(-1, 3)
        norm = np.sqrt(f[:, 0] ** 2 + f[:, 1] ** 2 + _CONE_EPS ** 2)
        jac[rows, qx_col] = -f[:, 0] / norm
        jac[rows, qy_col] = -f[:, 1] / norm
        return jac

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

    applied = float(np.linalg.norm(weight) + clamp_forces.sum())
    tol = 1e-6 * max(applied, 1.0)
    start = z0
    for attempt in range(2):
        result = optimize.minimize(
            objective, start, jac=True, method='SLSQP', bounds=bounds,
            constraints=[{'type': 'eq', 'fun': lambda z: a_free @ z + b,
                          'jac': lambda z: a_free},
                         {'type': 'ineq', 'fun': cone, 'jac': cone_jac}],
            options={'ftol': 1e-12, 'maxiter': 500})
        forces = unpack(result.x).copy() * s
        residual = float(np.linalg.norm(configuration @ forces + wrench))
        f = forces.reshape(-1, 3)
        q_norm = np.hypot(f[:, 0], f[:, 1])
        cone_violation = q_norm - mu * f[:, 2]
        ok = (residual <= RESIDUAL_TOLERANCE * max(applied, 1.0) and np.all(f[:, 2] >= -tol)
              and np.all(cone_violation <= tol))
        # SLSQP sometimes stops in equilibrium with a contact a hair outside its friction
        # cone (contacts sit on the cone here); one restart from that point finishes it.
        if ok or attempt or residual > RESIDUAL_TOLERANCE * max(applied, 1.0) \
                or cone_violation.max() > 1e-3 * max(applied, 1.0):
            break
        start = result.x
    if not ok:
        raise StaticModelError(_diagnose(configuration, clamp_idx, clamp_forces, wrench, mu,
                                         law, names, result, residual, applied))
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
        complementary_energy=float(result.fun) / ENERGY_SCALE, iterations=int(result.nit),
        friction_utilisation=utilisation,
        yield_utilisation=np.cbrt(p / yield_force))


def _diagnose(configuration, clamp_idx, clamp_forces, wrench, mu, law, names, result,
              residual, applied) -> str:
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
    bounds: list[tuple[float | None, float | None]] = []
    for k in range(3 * n):
        i, j = divmod(k, 3)
        if j != 2:
            bounds.append((None, None))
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
        return (f'the clamps cannot hold the workpiece: no contact forces balance the weight '
                f'and the clamp forces ({clamp_text}) within the friction cones '
                f'(mu = {mu.min():g}) with every contact in compression')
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
