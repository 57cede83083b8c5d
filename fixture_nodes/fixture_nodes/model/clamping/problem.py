"""Clamp force optimisation (thesis Chapter 7, eq. 7.1-7.3): the smallest clamp forces that
keep every contact from lifting off and slipping over a tool pass.

Bilevel problem (7.1): minimise ||F_c||_2 over F_c within the clamps' bounds, subject to
the lower level: the static model (3.19) gives deformations and stiffness for F_c, the
dynamic model (3.8) the response to the pass's cutting force, the criteria (3.1) the worst
lift-off and slip values over the pass, which must be <= -margin.

Two methods behind :func:`optimize_clamps`:

- ``'pso'``: particle swarm, the thesis's reference (Table 7.4: 30 particles, inertia
  weight 0.9 -> 0.4, c1 = c2 = 1, at most 50 iterations, stop after 8 without improvement),
  seedable; infeasible particles are penalised.
- ``'ray'``: along a ray F_c = s d (d a direction in the positive orthant) a larger scale
  means more preload and more contact stiffness, so the stability margin improves with s
  and the feasible set is crossed once (the structural assumption). The method works on
  that boundary: (1) a coarse (5 %) boundary scale on the nominal forces' direction, the
  upper bounds' direction and a few grid directions (5 for two clamps, 3 x 3 for three),
  each line search warm-started at the previous boundary (the boundary is not convex:
  the Ch. 3 light cut has two local minima 37 % apart, so one start is not enough);
  (2) from the best, sequential quadratic programming on the boundary: forward-difference
  Jacobian of every contact's lift-off and slip value (one evaluation per clamp), a small
  QP for the smallest ||F|| under the linearised constraints within a trust radius, and a
  line search back onto the boundary along the ray through the QP point (Illinois regula
  falsi, to 0.2 %). Every iterate is a stable boundary point and ||F|| only decreases;
  it stops at a KKT point (no predicted descent) or when the radius collapses. Because
  the lower level is a max over contacts, the QP carries every nearly active contact's
  constraint separately, so a corner where two contacts limit does not zigzag. If no
  direction reaches a stable boundary the pass is infeasible; if the result were unstable
  PSO is run instead and the result says so.

Every evaluation is cached by the forces (rounded to 0.01 N) and counted.
"""

from __future__ import annotations

import dataclasses
import itertools
import math

import numpy as np
from scipy import optimize

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.milling import milling_forces, MillingCondition
from fixture_nodes.model.statics import StaticModelError
from fixture_nodes.model.system import FixtureModel, MassState

LIFTOFF_SCALE = 1e-6     # [m] 1 um of lift-off weighs as much as
SLIP_SCALE = 10.0        # [N] 10 N of slip in the combined margin


@dataclasses.dataclass(frozen=True)
class PassLoad:
    """The cutting load of one pass, as the planner evaluates it: a window of the
    mechanistic (or recorded) force at the machining point, from rest."""

    pass_index: int
    mass_state: MassState
    force: np.ndarray            # (N, 3) [N] tool on workpiece
    torque: np.ndarray | None    # (N, 3) [N m] about M, or None
    machining_point: np.ndarray  # (3,) [m]
    dt: float                    # [s]

    @classmethod
    def from_condition(cls, pass_index: int, mass_state: MassState,
                       condition: MillingCondition, machining_point: np.ndarray,
                       revolutions: float = 4.0, samples_per_tooth: int = 32) -> PassLoad:
        dt = condition.tooth_period / samples_per_tooth
        n = int(round(revolutions * condition.tool.flutes * samples_per_tooth)) + 1
        force, torque = milling_forces(condition, np.arange(n) * dt, slices=8)
        return cls(pass_index, mass_state, force, torque, np.asarray(machining_point), dt)

    @classmethod
    def from_record(cls, pass_index: int, mass_state: MassState, record: RecordedForce,
                    machining_point: np.ndarray, spindle_speed: float,
                    revolutions: float = 4.0) -> PassLoad:
        """A window of a recorded wrench (e.g. the same pass of a part cut before): the
        ``revolutions``-long window (at ``spindle_speed`` [rad/s]) with the largest RMS
        force, from rest, at its own sample period. ValueError when the record is shorter
        than the window or not uniformly sampled."""
        t = np.asarray(record.times, dtype=float)
        force = np.asarray(record.force, dtype=float)
        if t.ndim != 1 or force.shape != (t.size, 3) or t.size < 3:
            raise ValueError(f'recorded force of pass {pass_index}: need (N, 3) samples at N '
                             f'>= 3 times, got {force.shape}')
        steps = np.diff(t)
        dt = float(np.median(steps))
        if not dt > 0 or np.max(np.abs(steps - dt)) > 0.01 * dt:
            raise ValueError(f'recorded force of pass {pass_index} is not uniformly sampled '
                             '(a gap in the record?)')
        if not np.all(np.isfinite(force)):
            raise ValueError(f'recorded force of pass {pass_index} has NaN/inf samples')
        n = int(round(revolutions * 2.0 * math.pi / spindle_speed / dt)) + 1
        if t.size < n:
            raise ValueError(f'recorded force of pass {pass_index} is {t[-1] - t[0]:.4g} s '
                             f'long, shorter than {revolutions:g} revolutions')
        power = np.concatenate(([0.0], np.cumsum(np.einsum('ij,ij->i', force, force))))
        start = int(np.argmax(power[n:] - power[:-n]))
        torque = None if record.torque is None else np.asarray(
            record.torque, dtype=float)[start:start + n]
        return cls(pass_index, mass_state, force[start:start + n], torque,
                   np.asarray(machining_point, dtype=float), dt)


@dataclasses.dataclass(frozen=True)
class RecordedForce:
    """A recorded cutting wrench of one pass: ``times`` (N,) [s], ``force`` (N, 3) [N] of
    the tool on the workpiece and ``torque`` (N, 3) [N m] about the machining point (or
    None), fixture frame."""

    times: np.ndarray
    force: np.ndarray
    torque: np.ndarray | None = None


@dataclasses.dataclass
class Evaluation:
    forces: np.ndarray
    feasible: bool
    liftoff: float               # [m] worst over contacts and the pass (+ margin applied)
    slip: float                  # [N]
    limiting: str                # contact with the worst normalised margin
    kind: str                    # 'liftoff', 'slip' or the static model's failure
    lowest_frequency: float      # [Hz] (nan when the static model failed)
    constraints: np.ndarray | None = None   # lift-off / LIFTOFF_SCALE and slip / SLIP_SCALE
    #                                          of every contact (2 L values; None: failed)

    @property
    def margin(self) -> float:
        """Worst normalised margin (<= 0: stable)."""
        return max(self.liftoff / LIFTOFF_SCALE, self.slip / SLIP_SCALE)


@dataclasses.dataclass
class ClampPlan:
    pass_index: int
    method: str
    forces: np.ndarray           # [N] best found
    objective: float             # ||F||_2 [N]
    feasible: bool
    evaluation: Evaluation
    evaluations: int             # distinct model evaluations
    history: list                # best objective after each iteration (convergence plot)
    note: str = ''


class ClampProblem:
    """The lower level of (7.1) for one pass, with a cache of evaluations."""

    def __init__(self, config: FixtureConfig, load: PassLoad, lower: np.ndarray,
                 upper: np.ndarray, liftoff_margin: float = 0.0, slip_margin: float = 0.0,
                 friction_factor: float = 1.0, criterion: str | None = None,
                 damping_ratio: float | None = None):
        self.config = config
        self.load = load
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        rated = np.array([e.force_range[1] for e in config.clamps])
        if self.lower.shape != rated.shape or self.upper.shape != rated.shape:
            raise ValueError(f'bounds must have {rated.size} values (one per clamp)')
        if np.any(self.upper > rated + 1e-9):
            i = int(np.argmax(self.upper - rated))
            raise ValueError(f'upper bound {self.upper[i]:g} N of {config.clamps[i].name} is '
                             f'above its rated force {rated[i]:g} N')
        if np.any(self.lower < 0) or np.any(self.lower > self.upper):
            raise ValueError('bounds must satisfy 0 <= lower <= upper')
        self.liftoff_margin = liftoff_margin
        self.slip_margin = slip_margin
        self.friction = config.friction_static * friction_factor
        self.criterion = criterion
        self.damping_ratio = damping_ratio
        self.cache: dict[tuple, Evaluation] = {}
        self._warm = None

    @property
    def evaluations(self) -> int:
        return len(self.cache)

    def evaluate(self, forces) -> Evaluation:
        forces = np.clip(np.asarray(forces, dtype=float), self.lower, self.upper)
        key = tuple(np.round(forces, 2))
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        try:
            model = FixtureModel(self.config, clamp_forces=forces,
                                 mass_state=self.load.mass_state, friction=self.friction,
                                 criterion=self.criterion, damping_ratio=self.damping_ratio,
                                 warm_start=self._warm)
        except (StaticModelError, ValueError) as exc:
            result = Evaluation(forces, False, math.inf, math.inf, '', f'static: {exc}',
                                math.nan)
            self.cache[key] = result
            return result
        self._warm = model.static
        load = model.generalized_force(self.load.force, self.load.torque,
                                       self.load.machining_point)
        q, _, _ = model.integrator(self.load.dt).step(load)
        m = model.criteria().evaluate(q)
        lift = m.liftoff + self.liftoff_margin
        slip = m.slip + self.slip_margin
        norm = np.maximum(lift / LIFTOFF_SCALE, slip / SLIP_SCALE)
        worst = int(np.argmax(norm))
        kind = 'liftoff' if lift[worst] / LIFTOFF_SCALE >= slip[worst] / SLIP_SCALE else 'slip'
        result = Evaluation(forces, bool(norm.max() <= 0), float(lift.max()),
                            float(slip.max()), model.names[worst], kind,
                            float(model.natural_frequencies[0]),
                            np.concatenate((lift / LIFTOFF_SCALE, slip / SLIP_SCALE)))
        self.cache[key] = result
        return result

    def penalised(self, forces) -> float:
        """PSO objective: ||F|| when stable, else ||F|| + a penalty that grows with the
        violation (so that the swarm is pulled towards the feasible side)."""
        e = self.evaluate(forces)
        value = float(np.linalg.norm(e.forces))
        if e.feasible:
            return value
        violation = e.margin if math.isfinite(e.margin) else 1e6
        return value + 1e4 + 100.0 * min(violation, 1e6)


def pass_load(config: FixtureConfig, condition: MillingCondition, pass_index: int,
              schedule=None, machining_point: np.ndarray | None = None,
              record: RecordedForce | None = None) -> PassLoad:
    """The load of pass ``pass_index``: pass 1 on the uncut part at ``machining_point``
    (default: the config's); later passes on the part of the geometry ``schedule`` at the
    start of the pass, at the centroid of the pass's largest chip. The force is the
    mechanistic model's for ``condition`` (preset or fitted coefficients), or a window of
    ``record`` (recorded forces of the pass). ValueError names a pass that the schedule
    does not have."""
    if pass_index == 1 and schedule is None:
        point = machining_point if machining_point is not None else (
            config.operation.machining_point if config.operation else None)
        if point is None:
            raise ValueError('no machining point for pass 1 (operation.machining_point)')
        mass = MassState.initial(config)
    else:
        if schedule is None:
            raise ValueError(f'pass {pass_index} needs the tool path (geometry schedule)')
        rows = np.flatnonzero(schedule.pass_index == pass_index)
        if rows.size == 0 or pass_index < 1:
            raise ValueError(f'unknown pass {pass_index} (the path has passes 1..'
                             f'{int(schedule.pass_index.max())})')
        start = max(int(rows[0]) - 1, 0)
        cut = rows[np.argmax(schedule.removed_volume[rows])]
        # Rates are forward differences: row k holds (row k+1 - row k) / dt, so the
        # increment that ends at ``cut`` is described by row cut - 1.
        rate_row = max(int(cut) - 1, 0)
        mass = MassState.from_schedule(schedule, start, rates_from=rate_row)
        point = schedule.machining_point[cut]
        if not np.all(np.isfinite(point)):
            raise ValueError(f'pass {pass_index} removes no material')
    if record is not None:
        return PassLoad.from_record(pass_index, mass, record, point, condition.spindle_speed)
    return PassLoad.from_condition(pass_index, mass, condition, point)


def particle_swarm(problem: ClampProblem, seed: int = 0, particles: int = 30,
                   iterations: int = 50, patience: int = 8, w=(0.9, 0.4), c1: float = 1.0,
                   c2: float = 1.0, tolerance: float = 1e-3) -> ClampPlan:
    """The thesis's PSO (Section 7.3, Table 7.4 defaults)."""
    rng = np.random.default_rng(seed)
    lo, hi = problem.lower, problem.upper
    x = lo + rng.random((particles, lo.size)) * (hi - lo)
    v = np.zeros_like(x)
    f = np.array([problem.penalised(p) for p in x])
    pbest, pbest_f = x.copy(), f.copy()
    g = int(np.argmin(f))
    history = [float(pbest_f[g])]
    stale = 0
    for it in range(iterations):
        inertia = w[0] + (w[1] - w[0]) * it / max(iterations - 1, 1)
        r1, r2 = rng.random(x.shape), rng.random(x.shape)
        v = inertia * v + c1 * r1 * (pbest - x) + c2 * r2 * (pbest[g] - x)
        v = np.clip(v, -(hi - lo), hi - lo)
        x = np.clip(x + v, lo, hi)
        f = np.array([problem.penalised(p) for p in x])
        better = f < pbest_f
        pbest[better], pbest_f[better] = x[better], f[better]
        new_g = int(np.argmin(pbest_f))
        improvement = history[-1] - pbest_f[new_g]
        g = new_g
        history.append(float(pbest_f[g]))
        stale = stale + 1 if improvement <= tolerance * history[-1] else 0
        if stale >= patience:
            break
    best = problem.evaluate(pbest[g])
    return ClampPlan(problem.load.pass_index, 'pso', best.forces, float(np.linalg.norm(
        best.forces)), best.feasible, best, problem.evaluations, history)


def _direction(angles: np.ndarray, n: int) -> np.ndarray:
    """Unit vector in the positive orthant from n-1 angles in [0, pi/2]."""
    a = np.clip(angles, 0.0, math.pi / 2)
    d = np.ones(n)
    for i, t in enumerate(a):
        d[i] *= math.cos(t)
        d[i + 1:] *= math.sin(t)
    return d


def _boundary(problem: ClampProblem, d: np.ndarray, guess: float | None = None,
              tolerance: float = 2e-3, origin: np.ndarray | None = None,
              ) -> tuple[float, Evaluation | None]:
    """Smallest stable scale s along the ray F = origin + s d (d >= 0; origin: the lower
    bounds by default) within the bounds, to the
    relative ``tolerance``, and the evaluation there; (inf, None) when even the largest
    scale is unstable. Bracketing: the far end first, then ``guess`` (the previous
    boundary): if stable, downwards in steps growing 3 % (or twice the tolerance), 6 %,
    12 % ...; then the Illinois
    variant of regula falsi on the worst normalised margin (superlinear where one contact
    limits)."""
    o = problem.lower if origin is None else np.asarray(origin, dtype=float)
    with np.errstate(divide='ignore', invalid='ignore'):
        s_hi = float(np.min(np.where(d > 0, (problem.upper - o) / d, np.inf)))
        s_lo = max(float(np.max(np.where(d > 0, (problem.lower - o) / d, 0.0))), 0.0)

    def margin(e: Evaluation) -> float:
        return e.margin if math.isfinite(e.margin) else 1e6

    # Monotone along the ray: if the far end is unstable, no scale is stable (one
    # evaluation settles the rays that never reach the stable set).
    top = problem.evaluate(o + s_hi * d)
    if not top.feasible:
        return math.inf, None
    a = fa = None
    b, fb, eb = s_hi, margin(top), top
    if guess is not None and s_lo < guess < s_hi:
        e = problem.evaluate(o + guess * d)
        if e.feasible:
            b, fb, eb = guess, margin(e), e
            step = max(0.03, 2.0 * tolerance) * guess
            while a is None:
                s = max(b - step, s_lo)
                e = problem.evaluate(o + s * d)
                if e.feasible:
                    b, fb, eb = s, margin(e), e
                    if s <= s_lo:
                        return s, e
                    step *= 2.0
                else:
                    a, fa = s, margin(e)
        else:
            a, fa = guess, margin(e)
    if a is None:
        e = problem.evaluate(o + s_lo * d)
        if e.feasible:
            return s_lo, e
        a, fa = s_lo, margin(e)
    side = 0
    while b - a > tolerance * b:
        if math.isfinite(fa) and fa > fb and fa < 1e6:
            s = b - fb * (b - a) / (fb - fa)       # regula falsi
            s = min(max(s, a + 0.05 * (b - a)), b - 0.05 * (b - a))
        else:
            s = 0.5 * (a + b)
        e = problem.evaluate(o + s * d)
        if e.feasible:
            b, fb, eb = s, margin(e), e
            if side == 1:
                fa *= 0.5                          # Illinois: the stale end counts less
            side = 1
        else:
            a, fa = s, margin(e)
            if side == -1:
                fb *= 0.5
            side = -1
    return b, eb


def _qp_step(x: np.ndarray, c: np.ndarray, jac: np.ndarray, lower: np.ndarray,
             upper: np.ndarray, radius: float) -> np.ndarray | None:
    """The step d minimising ||x + d||^2 subject to the linearised constraints
    c + J d <= 0, the bounds and |d_j| <= radius (a small QP, SLSQP in units of ||x||);
    None if it fails."""
    scale = float(np.linalg.norm(x))
    xs, js = x / scale, jac * scale
    lo = np.maximum(lower - x, -radius) / scale
    hi = np.minimum(upper - x, radius) / scale
    res = optimize.minimize(
        lambda u: float(np.dot(xs + u, xs + u)), np.zeros_like(x),
        jac=lambda u: 2.0 * (xs + u), method='SLSQP', bounds=list(zip(lo, hi, strict=True)),
        constraints=[{'type': 'ineq', 'fun': lambda u: -(c + js @ u),
                      'jac': lambda u: -js}], options={'maxiter': 100, 'ftol': 1e-12})
    if not res.success and res.status != 9:      # 9: iteration limit, still usable
        return None
    return np.clip(res.x, lo, hi) * scale


def ray_search(problem: ClampProblem, start: np.ndarray | None = None,
               tolerance: float = 2e-3, max_iterations: int = 15,
               coarse: float = 0.05) -> ClampPlan:
    """Minimum-norm stable forces by a boundary search; see the module docstring.

    1. The boundary along the ray of the clamps' nominal forces (``start``), else of the
       upper bounds (if that is unstable too, the pass is infeasible).
    2. Sequential quadratic programming on the boundary: at the current boundary point x
       the Jacobian of every contact's lift-off and slip values (normalised) by forward
       differences (one evaluation per clamp), the QP step to the smallest ||x + d|| under
       the linearised constraints, the bounds and a trust radius; then back onto the
       boundary along the ray through x + d (warm-started line search). A step is kept
       only if it lowers ||F||, so every iterate is a stable boundary point; the radius
       grows after a kept step and shrinks after a refused one.
    """
    n = problem.lower.size
    nominal = np.array([e.force for e in problem.config.clamps]) if start is None else \
        np.asarray(start, dtype=float)
    history: list[float] = []
    lower, span = problem.lower, problem.upper - problem.lower
    best_e, guess = None, None
    # Coarse boundary (5 %) on rays from the lower-bound corner: the nominal forces'
    # direction, each clamp alone and every subset of clamps together (two clamps: also
    # 1 : 4 and 4 : 1; more than three: the axes and the diagonal only), in units of
    # the bounds' span; the distance found is the next ray's guess.
    levels = (0.0, 0.25, 1.0) if n == 2 else (0.0, 1.0)
    subsets = [np.array(m) for m in itertools.product(levels, repeat=n)
               if max(m) == 1.0] if n <= 3 else \
        [np.eye(n)[j] for j in range(n)] + [np.ones(n)]
    directions = [m * span for m in subsets]
    own = np.maximum(nominal - lower, 0.0)
    if np.any(own > 0) and max(float(np.dot(own, d) / np.linalg.norm(own) / np.linalg.norm(d))
                               for d in directions) < 0.95:
        directions.insert(0, own)           # the nominal forces, unless close to another
    for candidate in directions:
        if not np.any(candidate > 0):
            continue
        d = candidate / np.linalg.norm(candidate)
        s, e = _boundary(problem, d, guess=guess, tolerance=coarse)
        if e is not None:
            guess = s
            if best_e is None or np.linalg.norm(e.forces) < np.linalg.norm(best_e.forces):
                best_e = e
        history.append(float(np.linalg.norm(best_e.forces)) if best_e is not None
                       else math.nan)       # nothing stable yet (a gap in the plot)
    note = ''
    if best_e is None:
        upper = problem.evaluate(problem.upper)
        note = (f'infeasible: even the upper bounds are unstable ({upper.kind} at '
                f'{upper.limiting})')
        return ClampPlan(problem.load.pass_index, 'ray', upper.forces,
                         float(np.linalg.norm(upper.forces)), False, upper,
                         problem.evaluations, history, note)
    loose = 4.0 * tolerance                    # line searches of the SQP; polished at the end
    x, ex = best_e.forces, best_e
    history.append(float(np.linalg.norm(x)))
    radius = 0.25 * float(np.linalg.norm(x))
    for _ in range(max_iterations):
        if ex.constraints is None or radius < tolerance * np.linalg.norm(x):
            break
        c = ex.constraints
        h = np.maximum(0.01 * x, 1e-3 * span)
        jac = np.empty((c.size, n))
        ok = True
        for j in range(n):
            # Forward difference; where the static model fails at that point (its SLSQP
            # occasionally stops on a line-search error), the other side or twice the step.
            for step in (h[j], -h[j], 2.0 * h[j], -2.0 * h[j]):
                xj = x.copy()
                xj[j] += step
                if not problem.lower[j] <= xj[j] <= problem.upper[j]:
                    continue
                ej = problem.evaluate(xj)
                if ej.constraints is not None:
                    jac[:, j] = (ej.constraints - c) / step
                    break
            else:
                ok = False
                break
        if not ok:
            break
        near = c > c.max() - 50.0             # constraints that can become active
        dstep = _qp_step(x, c[near], jac[near], problem.lower, problem.upper, radius)
        if dstep is None:
            break
        y = x + dstep
        if np.linalg.norm(y) >= np.linalg.norm(x) * (1.0 - 0.5 * tolerance):
            break                             # no descent predicted: a KKT point
        rel = y - lower
        if not np.any(rel > 1e-9):
            break
        s, ey = _boundary(problem, rel / np.linalg.norm(rel), guess=float(np.linalg.norm(rel)),
                          tolerance=loose)
        if ey is not None and np.linalg.norm(ey.forces) < np.linalg.norm(x):
            x, ex = ey.forces, ey
            radius = min(2.0 * radius, float(np.linalg.norm(span)))
        else:
            radius *= 0.3
        history.append(float(np.linalg.norm(x)))
    rel = x - lower
    if np.any(rel > 0):                       # polish: the boundary on the last ray, to tol.
        _, ep = _boundary(problem, rel / np.linalg.norm(rel), guess=float(np.linalg.norm(rel)),
                          tolerance=tolerance)
        if ep is not None and np.linalg.norm(ep.forces) <= np.linalg.norm(x):
            x = ep.forces
            history.append(float(np.linalg.norm(x)))
    best = problem.evaluate(x)
    if not best.feasible:
        plan = particle_swarm(problem)
        plan.method = 'ray->pso'
        plan.note = 'boundary search lost feasibility; PSO fallback'
        return plan
    return ClampPlan(problem.load.pass_index, 'ray', best.forces,
                     float(np.linalg.norm(best.forces)), True, best, problem.evaluations,
                     history, note)


def optimize_clamps(problem: ClampProblem, method: str = 'ray', seed: int = 0) -> ClampPlan:
    """Minimum-norm stable clamp forces for the problem's pass ('ray' or 'pso')."""
    if method == 'pso':
        plan = particle_swarm(problem, seed=seed)
        if not plan.feasible:
            upper = problem.evaluate(problem.upper)
            plan.note = (f'infeasible: no stable forces found; limiting: {upper.kind} at '
                         f'{upper.limiting}')
        return plan
    if method == 'ray':
        return ray_search(problem)
    raise ValueError(f'method must be ray or pso, got {method!r}')
