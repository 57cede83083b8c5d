"""Truth simulator for synthetic bags: a nonlinear fixture model that is NOT the predictor.

The predictor (``system.FixtureModel`` + ``dynamics.StreamingIntegrator``) linearises every
contact about the static solution (eq. 3.26-3.28) and never lets a contact open or slide.
This model keeps what the linearisation drops, so that bags made with it test the
predictor against physics it does not contain:

- rigid workpiece, 6 DOF, q = (dx, dy, dz, rx, ry, rz) at the CG in fixture axes [m, rad],
  [M] from the :class:`~fixture_nodes.model.mechanics.system.MassState` (constant over the
  window; the mass removed in a few seconds is < 0.1 % of the part, so no [dM/dt] term);
- every locator is a unilateral nonlinear spring: the Hertz contact (eq. 3.10) in series
  with the element's axial spring (eq. 3.29); with u = u_0 - d_z the normal approach left,

      u = c P^(2/3) + P / k_zf,  c = (9 / (16 R E*^2))^(1/3),     P = 0 for u <= 0 (lift-off)

  and u_0 the static approach of the static model (eq. 3.19), so at q = 0 every contact
  carries exactly the static solution's force;
- every contact has a tangential elastic-plastic friction element (Cundall-Strack): a
  linear spring T = -k_t (d_t - a) with k_t the Mindlin stiffness at the static normal
  force in series with the element's bending spring (eq. 3.27, 3.28), capped at
  |T| <= mu N(t). When the trial force exceeds the cap the anchor a moves so that |T| =
  mu N (return mapping): that anchor travel is the slip. The anchor starts at the static
  tangential force, a_0 = Q_0 / k_t;
- clamps are hydraulic: the piston keeps the clamp's normal FORCE at its set value P_c(t)
  (constant, or a prescribed ramp) whatever the workpiece does, so a clamp adds no normal
  stiffness and cannot lift off; its friction element is capped at mu P_c(t).
  ``clamp_model='spring'`` makes clamps unilateral springs like the locators (for
  comparisons with the linear predictor, whose [K] includes the clamps' normal stiffness);
- viscous modal damping: [C] = [M][Phi] diag(2 zeta w) [Phi]^T [M] on the modes of the
  model linearised at the static state (``dynamics.modal_damping``), zeta = 4 % by default
  (the thesis measured 3-9 %).

Equation of motion, with the cutting wrench Q(t) = (F, Gamma + r_m x F) (eq. 3.9), the
weight w = (m g, 0) and [S_i] the contact's configuration matrix (eq. 3.20):

    [M] q'' + [C] q' = Q(t) + w + sum_i [S_i] (T_xi, T_yi, N_i),   d_i = [S_i]^T q

Integrator: velocity Verlet (second order, explicit in the contact forces, the damping
term implicit over the half step) at a fixed internal step h = dt / ``substeps``
(default 10, i.e. 100 kHz for 10 kHz output), with the friction return mapping after
every position update, as in discrete-element codes. An adaptive ``solve_ivp`` is the
wrong tool here: the friction law is a projection (the anchor jumps when the cone is
reached) and lift-off is a kink in the force, so an adaptive RK method either steps over
the transitions or grinds on them, and it cannot carry the anchors as states without an
event per stick-slip transition. With the highest natural frequency f_max of these
fixtures (<= 1.4 kHz) the step gives 2 pi f_max h < 0.1 (phase error below 1e-3, far from
the stability limit 2); the cutting force is evaluated at every internal step.
The step loop is compiled (numba, :func:`_verlet_steps`, as the predictor's kernels): it
is sequential and branchy (return mapping, lift-off), where numpy can only pay its
per-call overhead for every 6-vector; the cutting wrench is evaluated in chunks in numpy.

Events: a contact lifts off when its normal force reaches 0 (locators only); it
macro-slips when its anchor has travelled more than ``slip_threshold`` (default 20 um)
while in contact. The threshold is needed because the static model puts most contacts
exactly on the friction cone (|Q| = mu P): as soon as a cut starts they give way until
the normal stiffness of the other contacts takes the load, a bounded shakedown of a few
micrometres (2-15 um in the bundled examples at ~1 kN), after which they stick again;
sliding that goes on (gross slip, cyclic fretting slip at a weak clamp) passes 20 um
within milliseconds. Each event is reported once, at its first occurrence (the internal
step), and every contact's total anchor travel is in the result.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
import dataclasses
import math

import numba
import numpy as np

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.contact import (
    composite_stiffness,
    ContactLaw,
    hertz_stiffness,
    mindlin_stiffness,
)
from fixture_nodes.model.mechanics.system import FixtureModel, MassState

CLAMP_MODELS = ('hydraulic', 'spring')
LIFTOFF, SLIP = 'liftoff', 'slip'
# Normal force used for the Mindlin stiffness of a contact that carries nothing statically.
_MIN_FORCE = 1.0       # [N]
_NEWTON_STEPS = 2      # from the Hertz-only estimate (within 1 %): relative error < 1e-9;
#                      doubled when a workpiece spring (~15 % of u) is in series
_CHUNK = 4096          # internal steps whose cutting wrench is evaluated at once

# (times [s]) -> force (k, 3) [N], torque about M (k, 3) [N m], machining point M (k, 3) [m]
WrenchInput = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray, np.ndarray]]
# (times [s]) -> clamp normal forces (k, C) [N]
ClampInput = Callable[[np.ndarray], np.ndarray]


@dataclasses.dataclass(frozen=True)
class TruthSettings:
    """Choices of the truth model."""

    damping_ratio: float = 0.04         # modal damping ratio zeta
    substeps: int = 10                  # internal steps per output sample
    clamp_model: str = 'hydraulic'      # 'hydraulic' (constant force) or 'spring'
    slip_threshold: float = 20.0e-6     # [m] anchor travel that counts as macro-slip

    def __post_init__(self):
        if self.clamp_model not in CLAMP_MODELS:
            raise ValueError(f'clamp_model must be one of {", ".join(CLAMP_MODELS)}, '
                             f'got {self.clamp_model!r}')
        if self.substeps < 1:
            raise ValueError(f'substeps must be >= 1, got {self.substeps}')
        if not 0.0 <= self.damping_ratio < 1.0:
            raise ValueError(f'damping ratio must be in [0, 1), got {self.damping_ratio}')


@dataclasses.dataclass(frozen=True)
class ContactEvent:
    """First lift-off or macro-slip of one contact."""

    contact: str
    kind: str               # 'liftoff' or 'slip'
    time: float             # [s] since the start of the simulation


@dataclasses.dataclass(frozen=True)
class TruthResult:
    """Simulated motion and contact states at the output samples (every ``dt``)."""

    time: np.ndarray              # (N,) [s]
    motion: np.ndarray            # (N, 6) q [m, rad], from the static equilibrium
    velocity: np.ndarray          # (N, 6) q' [m/s, rad/s]
    acceleration: np.ndarray      # (N, 6) q'' [m/s^2, rad/s^2]
    force: np.ndarray             # (N, 3) [N] cutting force, tool on workpiece
    torque: np.ndarray            # (N, 3) [N m] about the machining point
    machining_point: np.ndarray   # (N, 3) [m]
    normal_force: np.ndarray      # (N, n) [N] every contact, config order
    tangential_force: np.ndarray  # (N, n, 2) [N] contact frame x_i, y_i
    slip_distance: np.ndarray     # (N, n) [m] cumulative anchor travel in contact
    names: list[str]
    events: list[ContactEvent]

    @property
    def stable(self) -> bool:
        """Nothing lifted off or macro-slipped."""
        return not self.events

    def first(self, kind: str) -> ContactEvent | None:
        """The earliest event of ``kind`` ('liftoff' or 'slip'), or None."""
        found = [e for e in self.events if e.kind == kind]
        return min(found, key=lambda e: e.time) if found else None


def sampled_input(dt: float, force: np.ndarray, torque: np.ndarray | None,
                  machining_point: np.ndarray) -> WrenchInput:
    """A wrench input from samples every ``dt`` [s], linear in between (first-order hold,
    as the streaming predictor assumes). ``machining_point`` is (3,) or (N, 3) [m]."""
    force = np.atleast_2d(np.asarray(force, dtype=float))
    n = force.shape[0]
    torque = np.zeros_like(force) if torque is None else np.atleast_2d(torque)
    point = np.broadcast_to(np.asarray(machining_point, dtype=float), (n, 3))
    data = np.hstack((force, torque, point))
    grid = np.arange(n) * dt

    def wrench(times: np.ndarray):
        values = np.column_stack([np.interp(times, grid, col) for col in data.T])
        return values[:, :3], values[:, 3:6], values[:, 6:]
    return wrench


class TruthModel:
    """The nonlinear contact model of one fixture state, ready to simulate."""

    def __init__(self, config: FixtureConfig, clamp_forces: Sequence[float] | None = None,
                 mass_state: MassState | None = None, friction: float | None = None,
                 settings: TruthSettings = TruthSettings(), workpiece_stiffness=math.inf):
        """``clamp_forces`` [N] in config order (default: the config's), ``mass_state``
        the part (default: uncut), ``friction`` mu_s (default: the config's),
        ``workpiece_stiffness`` k_w [N/m] (scalar or (n, 3) in contact frames) of the
        part's structural compliance, a linear spring in series with each contact (3.27)."""
        self.config = config
        self.settings = settings
        # The static solution is the pre-load (eq. 3.19); no damping or criteria needed.
        static_model = FixtureModel(config, clamp_forces, mass_state, friction=friction,
                                    damping_ratio=0.0)
        self.static_model = static_model
        self.static = static_model.static
        self.names = list(static_model.names)
        self.mass_state = static_model.mass_state
        self.mass_matrix = static_model.mass_matrix
        self.configuration = static_model.configuration
        self.friction = static_model.friction
        self.clamp_forces = static_model.clamp_forces.copy()
        self.weight = self.mass_state.mass * np.asarray(config.gravity, dtype=float)
        law = ContactLaw.from_config(config)
        self.law = law
        n = len(self.names)
        p0 = self.static.normal_force
        hydraulic = settings.clamp_model == 'hydraulic'
        self.clamp_mask = static_model.clamp_mask.copy()
        self.spring_mask = ~self.clamp_mask if hydraulic else np.ones(n, dtype=bool)
        self.clamp_index = np.flatnonzero(self.clamp_mask)
        # Normal law u = c P^(2/3) + P / k_zf and its static approach u_0.
        self.hertz_coefficient = np.cbrt(9.0 / (16.0 * law.radius * law.modulus ** 2))
        k_w = np.broadcast_to(np.asarray(workpiece_stiffness, dtype=float), (n, 3))
        self.element_normal = composite_stiffness(law.element[:, 2], k_w[:, 2])
        self._newton_steps = _NEWTON_STEPS if np.all(np.isinf(k_w)) else 2 * _NEWTON_STEPS
        self.approach0 = self.hertz_coefficient * np.cbrt(p0) ** 2 + p0 / self.element_normal
        # Tangential spring: Mindlin at the static normal force, element bending in series.
        p_t = np.maximum(p0, _MIN_FORCE)
        k_mindlin = mindlin_stiffness(p_t, law.radius, law.modulus, law.compliance_factor)
        self.tangential_stiffness = composite_stiffness(
            law.element[:, :2], np.column_stack((k_mindlin, k_mindlin)), k_w[:, :2])
        self.anchor0 = self.static.tangential_force / self.tangential_stiffness
        # Linearisation at the static state, for the damping and the natural frequencies.
        k_normal = composite_stiffness(self.element_normal,
                                       hertz_stiffness(p_t, law.radius, law.modulus))
        k_normal = np.where(self.spring_mask, k_normal, 0.0)
        self.local_stiffness = np.column_stack((self.tangential_stiffness, k_normal))
        self.stiffness_matrix = dynamics.system_stiffness(self.configuration,
                                                          self.local_stiffness)
        self.modes = dynamics.modal_analysis(self.stiffness_matrix, self.mass_matrix)
        self.damping_matrix = (dynamics.modal_damping(self.stiffness_matrix, self.mass_matrix,
                                                      settings.damping_ratio)
                               if settings.damping_ratio > 0 else np.zeros((6, 6)))

    @property
    def natural_frequencies(self) -> np.ndarray:
        """[Hz] of the model linearised at the static state (hydraulic clamps: no normal
        stiffness), ascending."""
        return self.modes.frequencies

    def normal_force(self, approach: np.ndarray) -> np.ndarray:
        """Normal force [N] of the spring contacts for the normal approach ``approach`` [m]
        (u = c P^(2/3) + P / k_zf, P = 0 for u <= 0). Newton on s = P^(1/3) from the
        Hertz-only estimate sqrt(u / c), which lies above the root of the convex cubic, so
        the iteration decreases monotonically; two steps give 1e-9 relative here (the
        element takes about 1 % of u)."""
        c, k = self.hertz_coefficient[self.spring_mask], self.element_normal[self.spring_mask]
        return _normal_force(np.asarray(approach, dtype=float), c, k, self._newton_steps)

    def simulate(self, dt: float, samples: int, wrench: WrenchInput | None = None,
                 clamp_forces: ClampInput | None = None) -> TruthResult:
        """Integrate ``samples`` output samples every ``dt`` [s] from the static equilibrium
        at rest (t = 0). ``wrench(times)`` gives the cutting force, torque about M and M
        (None: no cut); ``clamp_forces(times)`` the hydraulic clamps' normal forces (None:
        the static model's)."""
        if samples < 1:
            raise ValueError(f'need at least one sample, got {samples}')
        st = self.settings
        sub = st.substeps
        h = dt / sub
        n = len(self.names)
        s = self.configuration
        springs = self.spring_mask
        clamp_idx = self.clamp_index if st.clamp_model == 'hydraulic' else np.zeros(0, int)
        c_n = self.hertz_coefficient[springs]
        k_zf = self.element_normal[springs]
        u0 = self.approach0[springs]
        k_t = self.tangential_stiffness
        mu = self.friction
        m = self.mass_matrix
        m_inv = np.linalg.inv(m)
        c_d = self.damping_matrix
        v_solve = np.linalg.inv(m + 0.5 * h * c_d)        # implicit damping over h / 2
        gravity = np.concatenate((self.weight, np.zeros(3)))
        cg = self.mass_state.center_of_mass
        threshold = st.slip_threshold

        q = np.zeros(6)
        v = np.zeros(6)
        anchor = self.anchor0.copy()
        forces = np.column_stack((self.static.tangential_force, self.static.normal_force))
        travel = np.zeros(n)
        liftoff_time = np.full(n, np.nan)
        slip_time = np.full(n, np.nan)

        total = (samples - 1) * sub + 1
        out_q, out_v, out_a, out_f, out_g, out_m = (np.empty((samples, k))
                                                    for k in (6, 6, 6, 3, 3, 3))
        out_n = np.empty((samples, n))
        out_t = np.empty((samples, n, 2))
        out_s = np.empty((samples, n))

        def loads(start: int):
            """Cutting wrench + weight (k, 6), clamp forces (k, C), F, (Gamma, M) from
            internal step ``start`` on."""
            times = np.arange(start, min(start + _CHUNK, total)) * h
            if wrench is None:
                f = g = np.zeros((times.size, 3))
                r = np.broadcast_to(cg, (times.size, 3))
            else:
                f, g, r = (np.asarray(x, dtype=float) for x in wrench(times))
            load = dynamics.generalized_force(f, g, r, cg) + gravity
            if clamp_forces is None or clamp_idx.size == 0:
                pc = np.broadcast_to(self.clamp_forces, (times.size, self.clamp_forces.size))
            else:
                pc = np.asarray(clamp_forces(times), dtype=float)
            return load, pc, f, np.column_stack((g, r))

        spring_idx = np.flatnonzero(springs)
        mu_n = np.broadcast_to(np.asarray(mu, dtype=float), (n,)).copy()
        state = (q, v, np.zeros(6), anchor, forces, travel, liftoff_time, slip_time)
        model = (s, spring_idx, clamp_idx, c_n, k_zf, u0, k_t, mu_n, threshold,
                 self._newton_steps, m, m_inv, c_d, v_solve)
        outputs = (out_q, out_v, out_a, out_f, out_g, out_m, out_n, out_t, out_s)
        for base in range(0, total, _CHUNK):
            load, pc, f_chunk, gr_chunk = loads(base)
            _verlet_steps(base, sub, h, load, np.ascontiguousarray(pc),
                          np.ascontiguousarray(f_chunk),
                          np.ascontiguousarray(gr_chunk), *state, *model, *outputs)

        events = [ContactEvent(self.names[i], LIFTOFF, float(liftoff_time[i]))
                  for i in range(n) if not np.isnan(liftoff_time[i])]
        events += [ContactEvent(self.names[i], SLIP, float(slip_time[i]))
                   for i in range(n) if not np.isnan(slip_time[i])]
        events.sort(key=lambda e: (e.time, e.kind, e.contact))
        return TruthResult(
            time=np.arange(samples) * dt, motion=out_q, velocity=out_v,
            acceleration=out_a, force=out_f, torque=out_g, machining_point=out_m,
            normal_force=out_n, tangential_force=out_t, slip_distance=out_s,
            names=list(self.names), events=events)


@numba.njit(cache=True, nogil=True)
def _contact_wrench(q, pc, t, anchor, forces, travel, liftoff_time, slip_time, s, spring_idx,
                    clamp_idx, c_n, k_zf, u0, k_t, mu, threshold, newton_steps, wrench):
    """Contact forces at q with the friction return mapping (the module docstring's
    contact laws), written into ``forces`` (n, 3) = (T_x, T_y, N); their wrench at the CG
    into ``wrench`` (6,); ``anchor``, ``travel`` and the event times updated at time t."""
    n = forces.shape[0]
    d = np.zeros((n, 3))
    for i in range(n):
        for j in range(3):
            acc = 0.0
            for r in range(6):
                acc += q[r] * s[r, 3 * i + j]
            d[i, j] = acc
    for jj in range(spring_idx.size):
        i = spring_idx[jj]
        forces[i, 2] = _hertz_series_force(u0[jj] - d[i, 2], c_n[jj], k_zf[jj], newton_steps)
    for jj in range(clamp_idx.size):
        forces[clamp_idx[jj], 2] = pc[jj]
    trial = np.empty((n, 2))
    any_over = False
    for i in range(n):
        tx = -k_t[i, 0] * (d[i, 0] - anchor[i, 0])
        ty = -k_t[i, 1] * (d[i, 1] - anchor[i, 1])
        magnitude = math.hypot(tx, ty)
        cap = mu[i] * forces[i, 2]
        if magnitude > cap:
            tx *= cap / magnitude
            ty *= cap / magnitude
            any_over = True
        trial[i, 0] = tx
        trial[i, 1] = ty
    if any_over:
        # Every anchor follows (moved = anchor for a sticking contact, up to rounding).
        for i in range(n):
            mx = d[i, 0] + trial[i, 0] / k_t[i, 0]
            my = d[i, 1] + trial[i, 1] / k_t[i, 1]
            if forces[i, 2] > 0.0:
                travel[i] += math.hypot(mx - anchor[i, 0], my - anchor[i, 1])
            anchor[i, 0] = mx
            anchor[i, 1] = my
            if travel[i] > threshold and slip_time[i] != slip_time[i]:
                slip_time[i] = t
    for i in range(n):
        forces[i, 0] = trial[i, 0]
        forces[i, 1] = trial[i, 1]
    for jj in range(spring_idx.size):
        i = spring_idx[jj]
        if forces[i, 2] <= 0.0 and liftoff_time[i] != liftoff_time[i]:
            liftoff_time[i] = t
    for r in range(6):
        acc = 0.0
        for i in range(n):
            for j in range(3):
                acc += s[r, 3 * i + j] * forces[i, j]
        wrench[r] = acc


@numba.njit(cache=True, nogil=True, inline='always')
def _hertz_series_force(approach, c, k, steps):
    """P [N] with approach = c P^(2/3) + P / k, 0 for approach <= 0, for one contact (the
    law of :meth:`TruthModel.normal_force`)."""
    if not approach > 0.0:
        return 0.0
    s = math.sqrt(approach / c)
    for _ in range(steps):
        w = s / k
        s = s - (s * s * (c + w) - approach) / (s * (2.0 * c + 3.0 * w))
    return s * s * s


@numba.vectorize(['float64(float64, float64, float64, int64)'], cache=True)
def _normal_force(approach, c, k, steps):
    """:func:`_hertz_series_force` element-wise: P [N] for arrays of approach [m] and
    coefficients (see :meth:`TruthModel.normal_force`)."""
    return _hertz_series_force(approach, c, k, steps)


@numba.njit(cache=True, nogil=True)
def _verlet_steps(base, sub, h, load, pc, f_chunk, gr_chunk, q, v, a, anchor, forces, travel,
                  liftoff_time, slip_time, s, spring_idx, clamp_idx, c_n, k_zf, u0, k_t, mu,
                  threshold, newton_steps, m, m_inv, c_d, v_solve, out_q, out_v, out_a, out_f,
                  out_g, out_m, out_n, out_t, out_s):
    """Internal steps base .. base + len(load) - 1 of :meth:`TruthModel.simulate` (velocity
    Verlet, damping implicit over the half step), state arrays updated in place, every
    ``sub``-th step written to the outputs. Step 0 only evaluates the initial
    acceleration."""
    wrench = np.empty(6)
    v_half = np.empty(6)
    rhs = np.empty(6)
    for j in range(load.shape[0]):
        step = base + j
        if step == 0:
            _contact_wrench(q, pc[j], 0.0, anchor, forces, travel, liftoff_time, slip_time, s,
                            spring_idx, clamp_idx, c_n, k_zf, u0, k_t, mu, threshold,
                            newton_steps, wrench)
        else:
            for r in range(6):
                v_half[r] = v[r] + 0.5 * h * a[r]
                q[r] = q[r] + h * v_half[r]
            _contact_wrench(q, pc[j], step * h, anchor, forces, travel, liftoff_time,
                            slip_time, s, spring_idx, clamp_idx, c_n, k_zf, u0, k_t, mu,
                            threshold, newton_steps, wrench)
            for r in range(6):
                acc = 0.0
                for c in range(6):
                    acc += m[r, c] * v_half[c]
                rhs[r] = acc + 0.5 * h * (load[j, r] + wrench[r])
            for r in range(6):
                acc = 0.0
                for c in range(6):
                    acc += v_solve[r, c] * rhs[c]
                v[r] = acc
        for r in range(6):
            rhs[r] = load[j, r] + wrench[r]
            acc = 0.0
            for c in range(6):
                acc += c_d[r, c] * v[c]
            rhs[r] -= acc
        for r in range(6):
            acc = 0.0
            for c in range(6):
                acc += m_inv[r, c] * rhs[c]
            a[r] = acc
        if step % sub == 0:
            k = step // sub
            for r in range(6):
                out_q[k, r] = q[r]
                out_v[k, r] = v[r]
                out_a[k, r] = a[r]
            for r in range(3):
                out_f[k, r] = f_chunk[j, r]
                out_g[k, r] = gr_chunk[j, r]
                out_m[k, r] = gr_chunk[j, 3 + r]
            for i in range(forces.shape[0]):
                out_n[k, i] = forces[i, 2]
                out_t[k, i, 0] = forces[i, 0]
                out_t[k, i, 1] = forces[i, 1]
                out_s[k, i] = travel[i]
