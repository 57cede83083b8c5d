"""The fixture-workpiece system assembled from a config: the thesis Fig. 3.2 procedure.

:class:`FixtureModel` takes a :class:`FixtureConfig`, clamp forces and the workpiece's
current mass properties, and holds everything derived from them: the static solution
(eq. 3.19), local and system stiffness (3.27, 3.26), [M] and [dM/dt] (3.3, 3.6), the
modes, and the stability criteria (3.1). Nodes and the CLI use it; nothing here
imports rclpy.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np

from fixture_nodes.model import mre
from fixture_nodes.model.config import BoxShape, FixtureConfig
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.contact import ContactLaw
from fixture_nodes.model.mechanics.stability import Margins, StabilityCriteria
from fixture_nodes.model.mechanics.statics import StaticProblem, StaticSolution


@dataclasses.dataclass(frozen=True)
class MassState:
    """Mass properties of the workpiece at one instant (fixture frame, SI)."""

    mass: float                    # [kg]
    center_of_mass: np.ndarray     # [m]
    inertia: np.ndarray            # (3, 3) [kg m^2] about the CG, fixture axes
    mass_rate: float = 0.0         # [kg/s]
    inertia_rate: np.ndarray = dataclasses.field(default_factory=lambda: np.zeros((3, 3)))

    @classmethod
    def from_schedule(cls, schedule, row: int, rates_from: int | None = None) -> MassState:
        """The part after ``row`` of a geometry schedule; [dM/dt] from row ``rates_from``
        (a forward difference: the increment after that row), zero when None."""
        rates: dict[str, Any] = ({} if rates_from is None else
                 {'mass_rate': float(schedule.mass_rate[rates_from]),
                  'inertia_rate': np.array(schedule.inertia_rate[rates_from])})
        return cls(float(schedule.mass[row]), np.array(schedule.center_of_mass[row]),
                   np.array(schedule.inertia[row]), **rates)

    @classmethod
    def initial(cls, config: FixtureConfig) -> MassState:
        """The uncut workpiece: homogeneous box or mesh of the config's material."""
        wp = config.workpiece
        shape = wp.shape
        if isinstance(shape, BoxShape):
            return cls(wp.mass, shape.center.copy(), dynamics.box_inertia(wp.mass, shape.size))
        mesh = shape.mesh.copy()
        assert wp.material.density is not None      # load_config: the workpiece has one
        mesh.density = float(wp.material.density)
        return cls(float(mesh.mass), np.asarray(mesh.center_mass, dtype=float),
                   np.asarray(mesh.moment_inertia, dtype=float))


class FixtureModel:
    """Static solution, stiffness, inertia and modes of one fixture state."""

    def __init__(self, config: FixtureConfig, clamp_forces=None,
                 mass_state: MassState | None = None, workpiece_stiffness=math.inf,
                 friction: float | None = None, criterion: str | None = None,
                 damping_ratio: float | None = None, yield_limit: bool | None = None,
                 warm_start: StaticSolution | None = None, mre_level: int | None = None,
                 initial_state: MassState | None = None, static_variant: str | None = None):
        """``mass_state`` is the current workpiece (default: uncut); ``workpiece_stiffness``
        k_w [N/m], scalar or (n, 3), from the FE compliance (inf: rigid part).
        ``mre_level`` 0..5 (thesis Section 5.5, :mod:`fixture_nodes.model.mre`) chooses which
        effects of material removal the model includes, relative to ``initial_state``
        (default: the uncut part); None means everything given is used (MRE4, or MRE5
        when k_w is finite). ``static_variant`` is the reading of the static model (3.19),
        one of ``STATIC_VARIANTS`` (default: the config's ``model.static``)."""
        self.config = config
        self.names = [e.name for e in config.elements]
        self.clamp_mask = np.array([e.is_clamp for e in config.elements])
        self.clamp_forces = (np.array([e.force for e in config.clamps], dtype=float)
                             if clamp_forces is None else np.asarray(clamp_forces, dtype=float))
        current = mass_state or MassState.initial(config)
        rigid = bool(np.all(np.isinf(np.asarray(workpiece_stiffness, dtype=float))))
        if mre_level is None:
            self.mre_level = 4 if rigid else 5
            static_state = current
        else:
            self.mre_level = mre.check_level(mre_level)
            if self.mre_level == 5 and rigid:
                raise ValueError('MRE5 needs the workpiece stiffness k_w from the FE '
                                 'compliance (workpiece_stiffness is infinite)')
            if self.mre_level < 5:
                workpiece_stiffness = math.inf
            current, static_state = mre.level_states(
                self.mre_level, initial_state or MassState.initial(config), current)
        self.mass_state = current
        self.workpiece_stiffness = workpiece_stiffness
        self.friction = config.friction_static if friction is None else float(friction)
        options = config.model
        self.criterion = criterion or options.criterion
        self.damping_ratio = options.damping_ratio if damping_ratio is None else damping_ratio
        self.yield_limit = options.yield_limit if yield_limit is None else yield_limit
        self.static_variant = static_variant or options.static
        self.law = ContactLaw.from_config(config)
        self.configuration = config.configuration_matrix(self.mass_state.center_of_mass)
        self._static_configuration = (
            self.configuration if static_state is current else
            config.configuration_matrix(static_state.center_of_mass))
        self._weight = static_state.mass * config.gravity
        ms = self.mass_state
        self.mass_matrix = dynamics.mass_matrix(ms.mass, ms.inertia)
        self.mass_rate_matrix = dynamics.mass_rate_matrix(ms.mass_rate, ms.inertia_rate)
        # The static model (3.19) but its clamp forces: shared by with_clamp_forces().
        self.static_problem = StaticProblem(
            self._static_configuration, self.law, self.clamp_mask, self._weight, self.friction,
            self.names, yield_limit=self.yield_limit, variant=self.static_variant)
        self._clamped(warm_start)

    def with_clamp_forces(self, clamp_forces, warm_start: StaticSolution | None = None,
                          ) -> FixtureModel:
        """The same fixture state with other clamp forces [N] (one per clamp): the static
        solution (3.19) and what depends on it (stiffness, modes, damping) anew; the
        configuration [S], contact law and [M], [dM/dt] shared with this model (they do not
        depend on the clamp forces). Equal to a new FixtureModel with the same arguments
        and these clamp forces; the clamp planner's evaluations use it."""
        other = object.__new__(type(self))        # copy.copy's shallow copy, without its
        other.__dict__.update(self.__dict__)      # protocol lookups (once per evaluation)
        other.clamp_forces = np.asarray(clamp_forces, dtype=float)
        other._clamped(warm_start)
        return other

    def _clamped(self, warm_start: StaticSolution | None) -> None:
        """The parts that depend on the clamp forces: static solution (3.19), local and
        system stiffness (3.27, 3.26), modes and modal damping."""
        self.static = self.static_problem.solve(
            self.clamp_forces, x0=None if warm_start is None else warm_start.forces)
        self.local_stiffness = self.law.stiffness(self.static.normal_force,
                                                  self.workpiece_stiffness)
        self.stiffness_matrix = dynamics.system_stiffness(self.configuration,
                                                          self.local_stiffness)
        self.modes = dynamics.modal_analysis(self.stiffness_matrix, self.mass_matrix)
        self._damping: np.ndarray | None = None         # [C], on first use

    @property
    def damping_matrix(self) -> np.ndarray:
        """[C] = M Phi diag(2 zeta w) Phi^T M (modal damping; zeros when undamped), derived
        on first use (the clamp planner's modal evaluation does not need it)."""
        if self._damping is None:
            self._damping = (dynamics.modal_damping(self.stiffness_matrix, self.mass_matrix,
                                                    self.damping_ratio, self.modes)
                             if self.damping_ratio > 0 else np.zeros((6, 6)))
        return self._damping

    @property
    def natural_frequencies(self) -> np.ndarray:
        """[Hz] ascending."""
        return self.modes.frequencies

    @property
    def mean_pressure_ratio(self) -> np.ndarray:
        """(n,) mean Hertz pressure P / (pi a^2) over the workpiece yield strength S_y (the
        quantity eq. 3.18 bounds by 1); NaN without S_y. First yield is near 1.1 (peak
        1.5 x mean at about 1.6 S_y), fully plastic indentation near 3."""
        limit = np.asarray(self.law.yield_force, dtype=float)
        with np.errstate(divide='ignore', invalid='ignore'):
            ratio = np.cbrt(self.static.normal_force / limit)
        return np.where(np.isfinite(limit), ratio, np.nan)

    @property
    def peak_pressure_ratio(self) -> np.ndarray:
        """(n,) peak Hertz pressure 1.5 P / (pi a^2) over S_y; NaN without S_y."""
        return 1.5 * self.mean_pressure_ratio

    @property
    def velocity_matrix(self) -> np.ndarray:
        """[dM/dt] + [C], the coefficient of q' in eq. 3.8."""
        return self.mass_rate_matrix + self.damping_matrix

    def criteria(self, criterion: str | None = None) -> StabilityCriteria:
        return StabilityCriteria(self.configuration, self.static, self.local_stiffness,
                                 self.friction, criterion or self.criterion)

    def integrator(self, dt: float) -> dynamics.StreamingIntegrator:
        integ = dynamics.StreamingIntegrator(dt)
        integ.set_system(self.mass_matrix, self.velocity_matrix, self.stiffness_matrix)
        return integ

    def generalized_force(self, force, torque, machining_point) -> np.ndarray:
        return dynamics.generalized_force(force, torque, machining_point,
                                          self.mass_state.center_of_mass)


@dataclasses.dataclass(frozen=True)
class OperationResult:
    """Simulated response to a milling operation over a time window."""

    time: np.ndarray           # (N,) [s]
    force: np.ndarray          # (N, 3) [N] tool on workpiece
    torque: np.ndarray         # (N, 3) [N m] about M
    motion: np.ndarray         # (N, 6) q [m, rad]
    velocity: np.ndarray       # (N, 6)
    acceleration: np.ndarray   # (N, 6)
    margins: Margins


def simulate_operation(model: FixtureModel, condition: MillingCondition,
                       machining_point: np.ndarray, revolutions: float = 2.0,
                       samples_per_tooth: int = 64, criterion: str | None = None,
                       steady_state: bool = False) -> OperationResult:
    """Response of the workpiece over ``revolutions`` of the tool with the mechanistic
    milling force applied at ``machining_point`` M [m] (thesis Fig. 3.14).

    From rest (default, as the thesis: the start-up transient is part of max_t in 3.1,
    and undamped it never decays), or with ``steady_state`` the periodic steady state
    (the revolution is the period, runout included; mean force and all harmonics through
    (K - w^2 M + i w C)^-1), repeated over the revolutions: the maxima of a long cut once
    the transient has died out. Undamped, a harmonic exactly on a natural frequency has no
    steady state (the solve then raises)."""
    dt = condition.tooth_period / samples_per_tooth
    n = int(round(revolutions * condition.tool.flutes * samples_per_tooth)) + 1
    t = np.arange(n) * dt
    force, torque = milling_forces(condition, t)
    load = model.generalized_force(force, torque, machining_point)
    if steady_state:
        per_rev = condition.tool.flutes * samples_per_tooth
        period = per_rev * dt
        one = load[:per_rev] if n > per_rev else model.generalized_force(
            *milling_forces(condition, np.arange(per_rev) * dt), machining_point)
        q1, v1, a1 = dynamics.periodic_response(model.stiffness_matrix, model.mass_matrix,
                                                model.velocity_matrix, period, one,
                                                derivatives=True)
        rows = np.arange(n) % per_rev
        q, v, a = q1[rows], v1[rows], a1[rows]
    else:
        q, v, a = model.integrator(dt).step(load)
    margins = model.criteria(criterion).evaluate(q)
    return OperationResult(t, force, torque, q, v, a, margins)


def harmonic_sweep(model: FixtureModel, condition: MillingCondition,
                   machining_point: np.ndarray, spindle_speeds: np.ndarray,
                   samples_per_tooth: int = 32) -> np.ndarray:
    """Steady-state vibration amplitude (peak |q_j| over a revolution) of each DOF versus
    spindle speed [rad/s]: (len(spindle_speeds), 6) [m, rad] (thesis Fig. 3.10).

    The periodic milling force of one revolution (runout makes the revolution the period)
    is decomposed into harmonics and each one is applied to (K - w^2 M + i w C)^-1.
    """
    out = np.empty((len(spindle_speeds), 6))
    damping = model.velocity_matrix
    for j, speed in enumerate(spindle_speeds):
        cond = dataclasses.replace(condition, spindle_speed=float(speed))
        period = 2.0 * math.pi / speed
        samples = samples_per_tooth * cond.tool.flutes
        t = np.arange(samples) * period / samples
        force, torque = milling_forces(cond, t)
        load = model.generalized_force(force, torque, machining_point)
        load = load - load.mean(axis=0)          # the static part is not vibration
        q = dynamics.periodic_response(model.stiffness_matrix, model.mass_matrix, damping,
                                       period, load)
        out[j] = np.abs(q).max(axis=0)
    return out
