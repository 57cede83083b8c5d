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
- ``'ray'`` (the default): along a ray F_c = s d (d a direction in the positive orthant) a
  larger scale means more preload and more contact stiffness, so the stability margin
  improves with s and the feasible set is crossed once (the structural assumption). The
  method works on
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
  constraint separately, so a corner where two contacts limit does not zigzag. Every
  iterate is stable. The monotonicity holds with damping; undamped, resonance bands cut
  the stable set into islands, so the search is local and
  :func:`~fixture_nodes.model.clamping.plan.optimize_clamps` checks it against a global
  safeguard (:mod:`.safeguard`: a refined grid of the bounds box, SQP from its best
  points); the plan is the least-norm stable point evaluated, and infeasible only if no
  evaluated point is stable.

Every evaluation is cached by the forces (rounded to 0.01 N) and counted."""

from __future__ import annotations

import dataclasses
import functools
import math

import numpy as np

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.dynamics import StreamingIntegrator
from fixture_nodes.model.mechanics.stability import Margins
from fixture_nodes.model.mechanics.statics import StaticModelError, StaticSolution
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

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


def force_norm(forces: np.ndarray) -> float:
    """||F||_2 [N] of a 1-D force vector: np.linalg.norm's number (the square root of the
    dot product, bit for bit) without its argument handling (the planner takes a few
    thousand norms per pass)."""
    return math.sqrt(forces.dot(forces))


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

    @functools.cached_property
    def norm(self) -> float:
        """||F||_2 [N] (:func:`force_norm`), the objective of (7.1)."""
        return force_norm(self.forces)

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
                 damping_ratio: float | None = None, reuse: bool = True, modal: bool = True):
        """``reuse`` (default) evaluates with what does not depend on the clamp forces
        computed once per problem: the configuration [S], contact law and [M] of the pass's
        part (:meth:`FixtureModel.with_clamp_forces`), the generalised force of the pass's
        load (eq. 3.9: it depends on the force record, the machining point and the centre
        of mass, all fixed for the pass) and the integrator; False builds everything per
        evaluation (the reference path: the same numbers, bench/bench_clamps.py's
        baseline). ``modal`` (default) evaluates the response and its criteria by modal
        superposition where the system decouples in its modes (no [dM/dt], modal damping:
        :func:`dynamics.modal_margins`, one compiled call); False through the streaming
        integrator (the reference: the same numbers to rounding)."""
        self.config = config
        self.load = load
        self.lower = np.asarray(lower, dtype=float)
        self.upper = np.asarray(upper, dtype=float)
        # Every clamp has a force_range (load_config).
        rated = np.array([e.force_range[1] for e in config.clamps])  # type: ignore[index]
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
        # Static solutions so far and their clamp forces: the warm start of a solve.
        self._solved: list[StaticSolution] = []
        self._solved_at = np.empty((self.lower.size, 16))     # one row per clamp
        self.reuse = reuse
        self.modal = modal
        self._base: FixtureModel | None = None          # a model of the pass (reuse)
        self._load: np.ndarray | None = None            # Q(t) (N, 6) of the pass (reuse)
        self._integrator: StreamingIntegrator | None = None
        self._decoupled: bool | None = None

    @property
    def evaluations(self) -> int:
        return len(self.cache)

    def evaluate(self, forces) -> Evaluation:
        # np.clip and tuple(np.round(forces, 2)), the same values at half the cost (the
        # planner asks again for most points: 3 of 4 calls are cache hits).
        forces = np.minimum(np.maximum(np.asarray(forces, dtype=float), self.lower),
                            self.upper)
        key = tuple(forces.round(2).tolist())
        hit = self.cache.get(key)
        if hit is not None:
            return hit
        try:
            model = self._model(forces)
        except (StaticModelError, ValueError) as exc:
            result = Evaluation(forces, False, math.inf, math.inf, '', f'static: {exc}',
                                math.nan)
            self.cache[key] = result
            return result
        self._solved_store(forces, model.static)
        m = self._margins(model)
        lift = m.liftoff + self.liftoff_margin
        slip = m.slip + self.slip_margin
        constraints = np.concatenate((lift / LIFTOFF_SCALE, slip / SLIP_SCALE))
        n = lift.size
        norm = np.maximum(constraints[:n], constraints[n:])
        worst = int(np.argmax(norm))
        kind = 'liftoff' if constraints[worst] >= constraints[n + worst] else 'slip'
        result = Evaluation(forces, bool(norm.max() <= 0), float(lift.max()),
                            float(slip.max()), model.names[worst], kind,
                            float(model.natural_frequencies[0]), constraints)
        self.cache[key] = result
        return result

    def _model(self, forces: np.ndarray) -> FixtureModel:
        """The fixture model of the pass's part with clamp forces ``forces`` [N]."""
        if self.reuse and self._base is not None:
            return self._base.with_clamp_forces(forces, warm_start=self._warm(forces))
        model = FixtureModel(self.config, clamp_forces=forces,
                             mass_state=self.load.mass_state, friction=self.friction,
                             criterion=self.criterion, damping_ratio=self.damping_ratio,
                             warm_start=self._warm(forces))
        if self.reuse:
            self._base = model
        return model

    def _warm(self, forces: np.ndarray) -> StaticSolution | None:
        """The static solution at the nearest clamp forces solved so far (L1 distance): the
        warm start whose active set is most likely the solution's (the Newton's answer
        does not depend on the start, :mod:`~fixture_nodes.model.mechanics.statics`; a
        start from the previous evaluation, often across the bounds box, needed the conic
        fallback about three times as often)."""
        count = len(self._solved)
        if not count:
            return None
        # Clamp by clamp over contiguous rows: the sum of |differences| in the order of
        # .sum(axis=1) (the same distances bit for bit) in a third of the time.
        at = self._solved_at[:, :count]
        distance = np.abs(at[0] - forces[0])
        step = np.empty(count)
        for j in range(1, forces.size):
            np.subtract(at[j], forces[j], out=step)
            distance += np.abs(step, out=step)
        return self._solved[int(np.argmin(distance))]

    def _solved_store(self, forces: np.ndarray, static: StaticSolution) -> None:
        count = len(self._solved)
        if count == self._solved_at.shape[1]:
            self._solved_at = np.concatenate((self._solved_at, np.empty_like(self._solved_at)),
                                             axis=1)
        self._solved_at[:, count] = forces
        self._solved.append(static)

    def _margins(self, model: FixtureModel) -> Margins:
        """The criteria's worst values (eq. 3.1) over the response to the pass's load from
        rest (eq. 3.8): with ``modal``, where the system decouples in its modes (no
        [dM/dt], modal damping: :func:`dynamics.decoupled`), by modal superposition in one
        compiled call (:func:`dynamics.modal_margins`); else through the streaming
        integrator (:meth:`_response`), the same numbers to rounding."""
        if self._decoupled is None:     # the pass's [dM/dt] and damping: one answer
            self._decoupled = dynamics.decoupled(model.mass_rate_matrix, model.damping_ratio)
        if self.modal and self._decoupled:
            load = self._load if self.reuse else None
            if load is None:
                load = model.generalized_force(self.load.force, self.load.torque,
                                               self.load.machining_point)
                if self.reuse:
                    self._load = load
            return dynamics.modal_margins(load, self.load.dt, model.modes,
                                          model.damping_ratio, model.criteria())
        return model.criteria().evaluate(self._response(model))

    def _response(self, model: FixtureModel) -> np.ndarray:
        """q (N, 6) [m, rad] over the pass's load from rest (eq. 3.8)."""
        if not self.reuse:
            load = model.generalized_force(self.load.force, self.load.torque,
                                           self.load.machining_point)
            return model.integrator(self.load.dt).step(load)[0]
        if self._load is None:
            self._load = model.generalized_force(self.load.force, self.load.torque,
                                                 self.load.machining_point)
        if self._integrator is None:
            self._integrator = StreamingIntegrator(self.load.dt)
        self._integrator.reset()                        # from rest
        self._integrator.set_system(model.mass_matrix, model.velocity_matrix,
                                    model.stiffness_matrix)
        return self._integrator.step(self._load)[0]

    def penalised(self, forces) -> float:
        """PSO objective: ||F|| when stable, else ||F|| + a penalty that grows with the
        violation (so that the swarm is pulled towards the feasible side)."""
        e = self.evaluate(forces)
        value = e.norm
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
