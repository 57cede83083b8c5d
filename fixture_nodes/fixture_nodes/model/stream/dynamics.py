"""The dynamics stream core: stamped wrench samples and state changes in, predicted
workpiece motion (eq. 3.8), accelerometer signal (eq. 5.1) and fixture states out.

Every output is a function of the inputs' stamps, never of their arrival order:

- State changes (clamp forces, mass properties, tool positions, the engagement the
  geometry model reports) are kept on :class:`~fixture_nodes.model.stream.timeline.Timeline`
  s and apply to the samples at and after their stamp. A change inside a batch splits it:
  the samples before it use the old static solution and [K], [M], the ones from it on the
  new one (eq. 3.19 re-solved, warm-started); the integrator's state carries over.
- Wrench batches are held, in stamp order, until the state streams are known up to their
  last sample (their watermark). ``exact`` (replays): until every expected stream has
  passed it or :meth:`DynamicsStream.end_of_input`; live: at most ``reorder_window`` [s]
  of data time, after which the batch goes on with the states known and a state message
  that arrives later for samples already processed is reported with its lateness.
- The torque arm (eq. 3.9) is taken about the machining point M(t): the reported tool tip
  interpolated to each sample plus the engagement offset of thesis Fig. 3.5 that the
  geometry model derives from the material the tool removes (MassProperties
  ``engagement_offset``), turned with the direction of travel. No ``operation`` section is
  needed; what is missing is said in a notice, never silently replaced.
- A batch whose stamp jumps backwards, or forwards by more than ``resync_jump`` [s],
  starts a new stream segment from rest (a clock jump; the batches received before it are
  finished first); a gap up to ``max_gap`` [s] is bridged, a longer one restarts the
  prediction from rest. A batch a little behind the processed samples (less than
  ``resync_jump``) is rejected as out of order, once: a second one that continues it is a
  stream restarted in the past, and starts a new segment.
"""

from __future__ import annotations

import bisect
from collections.abc import Callable
import dataclasses
import heapq
import itertools
import math
from typing import Any

import numpy as np

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.mechanics import dynamics
from fixture_nodes.model.mechanics.statics import StaticModelError
from fixture_nodes.model.mechanics.system import FixtureModel, MassState
from fixture_nodes.model.stream.inputs import MassInput, Samples
from fixture_nodes.model.stream.timeline import NEVER, Timeline

OK, WARN, ERROR = 0, 1, 2
GAP_TOLERANCE = 0.25         # a batch this many periods early or late is out of sequence
MAX_EXTRAPOLATION = 0.05     # [s] the tool tip is extrapolated at most this far
STREAMS = ('tool_position', 'clamp_state', 'mass_properties')
MAX_RUN = 4096               # samples integrated at once at most


@dataclasses.dataclass(frozen=True)
class Notice:
    """Something the node reports on /diagnostics: ``level`` OK, WARN or ERROR, ``key`` the
    kind (for counters and de-duplication)."""

    level: int
    key: str
    text: str


@dataclasses.dataclass(frozen=True)
class StateOutput:
    """A static solution and its system matrices, applying from ``stamp`` [ns] on."""

    stamp: int
    model: FixtureModel
    reason: str


@dataclasses.dataclass(frozen=True)
class MotionOutput:
    """The predicted response to one input batch (same stamp and period)."""

    stamp: int                      # [ns] first sample
    period: float                   # [s]
    motion: np.ndarray              # (N, 6) q [m, rad], CG, fixture axes
    velocity: np.ndarray            # (N, 6)
    acceleration: np.ndarray        # (N, 6)
    accelerometer: np.ndarray | None   # (N, 3) [m/s^2] eq. 5.1 in the sensor's frame
    state_stamp: int                # [ns] the fixture state in force at the last sample


def _joined(parts: list[Any]) -> Any:
    """The pieces' arrays as one (the predictor's own array when there is one piece: no
    state change inside the run); None when they are None."""
    if parts[0] is None:
        return None
    return parts[0] if len(parts) == 1 else np.vstack(parts)


@dataclasses.dataclass
class _Applied:
    """The state the models are built from."""

    forces: np.ndarray
    mass: MassInput | None          # None: the uncut part of the config


class DynamicsStream:
    """See the module docstring. Feed inputs with the ``add_*`` methods, collect outputs
    (StateOutput and MotionOutput, in order) with :meth:`poll`; :attr:`notices` collects
    what went wrong, for the caller to report (it empties them)."""

    def __init__(self, config: FixtureConfig, *, damping_ratio: float | None = None,
                 mre_level: int = 4, exact: bool = False, reorder_window: float = 0.05,
                 max_gap: float = 0.05, resync_jump: float = 1.0,
                 clamp_resolution: float = 0.5, expected: tuple[str, ...] = (),
                 workpiece_stiffness: Callable[[MassState], object] | None = None):
        from fixture_nodes.model.mechanics import kernels
        kernels.warm_up()       # the compiled predictor loads now, not in the first batch
        unknown = set(expected) - set(STREAMS)
        if unknown:
            raise ValueError(f'unknown expected streams {sorted(unknown)} (known: {STREAMS})')
        self.config = config
        self.damping_ratio = damping_ratio
        self.mre_level = mre_level
        self.exact = exact
        self.reorder = int(round(reorder_window * 1e9))
        self.max_gap = float(max_gap)
        self.resync = int(round(resync_jump * 1e9))
        self.clamp_resolution = float(clamp_resolution)
        self.expected = frozenset(expected)
        self.workpiece_stiffness = workpiece_stiffness or (lambda state: math.inf)
        self.clamp_names = [e.name for e in config.clamps]
        self.initial_mass = MassState.initial(config)
        self.accelerometer = config.sensors.get('accelerometer')
        mount = self.accelerometer
        self._sensor = (None if mount is None or mount.position is None else
                        (mount.position, mount.rotation))
        self.tool_axis = np.array([0.0, 0.0, 1.0])     # the direction of travel is measured
        forces0 = np.array([e.force for e in config.clamps], dtype=float)
        self.positions: Timeline[np.ndarray] = Timeline()
        self.clamps: Timeline[np.ndarray] = Timeline(forces0)
        self.mass: Timeline[MassInput] = Timeline()
        self._lines = (('tool_position', self.positions), ('clamp_state', self.clamps),
                       ('mass_properties', self.mass))
        self.notices: list[Notice] = []
        self.late: dict[str, tuple[int, float]] = {}   # stream -> (count, worst [s])
        self.rejected = 0               # batches refused for their stamps
        self.rejected_samples = 0
        self._pending: list = []        # heap of (stamp, seq, Samples)
        self._seq = 0
        self._data_now = NEVER          # [ns] latest wrench sample received
        self._processed = NEVER         # [ns] last sample processed
        self._next: int | None = None   # [ns] expected stamp of the next sample
        self._behind: int | None = None  # [ns] where a batch rejected as late would go on
        # State values received since the last wrench batch: at a clock jump they belong to
        # the new time base (a source publishes its state before the batches it applies to).
        self._since_wrench: list[tuple[Timeline, int, Any]] = []
        self._applied = _Applied(forces0, None)
        self._models: dict = {}
        self._integrators: dict[float, dynamics.StreamingIntegrator] = {}
        self._integrated: dict[float, FixtureModel] = {}   # the model each one runs
        self._state_stamp: int | None = None      # stamp of the state last output
        self._m_source = ''
        self._direction: np.ndarray | None = None
        self._compliance_version = 0
        self._single: tuple[int, np.ndarray] | None = None
        self._carry: list = []          # outputs of a segment finished by a clock jump
        self.blocked = False            # the caller holds every batch (e.g. FE levels due)
        self._pressure_level = 0
        # The uncut part's solution: an invalid static model fails here, loudly.
        self.model = self._solve(self._applied)

    # --- inputs ------------------------------------------------------------------------

    def add_wrench(self, samples: Samples) -> None:
        """A batch of wrench samples, force [N] (and torque [N m]) in the fixture frame."""
        if self._data_now != NEVER:
            jump = samples.stamp - self._data_now
            if jump < -self.resync or jump > self.resync:
                self._restart(samples.stamp, f'wrench stream stamp jumped by '
                              f'{jump * 1e-9:+.3f} s (more than the resync limit '
                              f'{self.resync * 1e-9:g} s): a new stream segment from rest')
            elif samples.stamp < self._processed and self._behind is not None and abs(
                    samples.stamp - self._behind) <= GAP_TOLERANCE * samples.period_ns:
                behind = (self._processed - samples.stamp) * 1e-9
                self._restart(samples.stamp, f'wrench stream went on {behind:.3f} s '
                              f'in the past (a second batch behind the processed samples, '
                              f'continuing the first): a new stream segment from rest')
            elif samples.stamp < self._processed:
                self._behind = samples.next
                self.rejected += 1
                self.rejected_samples += len(samples)
                self._notice(WARN, 'wrench_rejected', f'wrench batch stamped '
                             f'{samples.stamp * 1e-9:.6f} s arrived after samples up to '
                             f'{self._processed * 1e-9:.6f} s were processed: rejected')
                return
        self._behind = None
        self._since_wrench = []
        heapq.heappush(self._pending, (samples.stamp, self._seq, samples))
        self._seq += 1
        self._data_now = max(self._data_now, samples.end)

    def add_single(self, stamp: int, wrench: np.ndarray, period: float | None) -> None:
        """One wrench sample (geometry_msgs/WrenchStamped); ``period`` [s] or None: from the
        stamps of consecutive samples (the sample is held until the next one arrives)."""
        if period:
            self.add_wrench(Samples(stamp, period, np.asarray(wrench)[None, :], True))
            return
        held = self._single
        self._single = (stamp, np.asarray(wrench, dtype=float))
        if held is not None and stamp > held[0]:
            self.add_wrench(Samples(held[0], (stamp - held[0]) * 1e-9, held[1][None, :], True))

    def add_position(self, stamp: int, tip: np.ndarray) -> None:
        self._add_state(self.positions, 'tool_position', stamp, np.asarray(tip, dtype=float))

    def add_clamps(self, stamp: int, forces: np.ndarray) -> None:
        self._add_state(self.clamps, 'clamp_state', stamp, np.asarray(forces, dtype=float))

    def add_mass(self, stamp: int, mass: MassInput) -> None:
        self._add_state(self.mass, 'mass_properties', stamp, mass)

    def _add_state(self, line: Timeline, name: str, stamp: int, value: Any) -> None:
        self._since_wrench.append((line, stamp, value))
        line.add(self._check_late(name, stamp), value)

    def compliance_changed(self) -> None:
        """The workpiece stiffness function gives new values (MRE5 levels of a new path):
        the next samples use them."""
        self._compliance_version += 1
        self._models.clear()

    # --- processing --------------------------------------------------------------------

    def poll(self, flush: bool = False) -> list:
        """Process the batches that are ready, in stamp order; ``flush`` processes all
        (live: the wrench stream paused for longer than the reorder window)."""
        out, self._carry = self._carry, []
        while self._pending and not self.blocked and (
                flush or self._ready(self._pending[0][2])):
            run = [heapq.heappop(self._pending)[2]]
            # Consecutive ready batches are integrated in one go (fewer, larger numpy
            # calls); each still gets its own output, with its own stamp.
            size = len(run[0])
            while self._pending and size < MAX_RUN:
                nxt = self._pending[0][2]
                last = run[-1]
                if not (nxt.period == last.period and nxt.has_torque == last.has_torque
                        and abs(nxt.stamp - last.next) <= GAP_TOLERANCE * last.period_ns
                        and (flush or self._ready(nxt))):
                    break
                run.append(heapq.heappop(self._pending)[2])
                size += len(nxt)
            self._process(run, out)
        return out

    @property
    def pending(self) -> int:
        return len(self._pending)

    def _ready(self, batch: Samples) -> bool:
        end = batch.end
        for name, line in self._lines:
            if line.watermark >= end:
                continue
            if self.exact:
                if name in self.expected or line.count:     # count: line.seen, inlined
                    return False
            elif line.count and self._data_now < end + self.reorder:
                return False
        return True

    def _process(self, run: list[Samples], out: list) -> None:
        """Integrate a run of contiguous batches (one or more) and output each batch."""
        batch = run[0]
        dt = batch.period
        single = len(run) == 1
        values = batch.values if single else np.vstack([b.values for b in run])
        n = len(values)
        end = run[-1].end
        # The stamps [ns] of every sample, formed only where a state change or the tool
        # position needs them (most batches need neither).
        stamps_of = (batch.sample_stamps if single else
                     lambda: np.concatenate([b.sample_stamps() for b in run]))
        first_interval = None
        if self._next is not None:
            gap = batch.stamp - self._next
            tol = GAP_TOLERANCE * batch.period_ns
            if gap < -tol:
                self.rejected += 1
                self.rejected_samples += len(batch)
                self._notice(WARN, 'wrench_rejected', f'wrench batch stamped '
                             f'{batch.stamp * 1e-9:.6f} s overlaps the previous one (expected '
                             f'{self._next * 1e-9:.6f} s): rejected')
                if len(run) > 1:
                    self._process(run[1:], out)
                return
            if gap > tol:
                if gap * 1e-9 > self.max_gap:
                    self._notice(WARN, 'gap', f'gap of {gap * 1e-9:.3f} s in the wrench '
                                 f'stream: prediction restarted from rest')
                    for integ in self._integrators.values():
                        integ.reset()
                else:
                    first_interval = gap * 1e-9 + dt
        # Change points of the state inside the batch (after the last processed sample).
        cuts = self._changes(self._processed, end, stamps_of)
        if self._state_stamp is None:   # a segment starts: its state is all known before it
            while cuts and cuts[0][0] == 0:
                _, stamp, reason, applied = cuts.pop(0)
                self._change(applied, stamp, reason, None)
            self._emit_state(batch.stamp, 'initial', out)
        points = self._machining_points(stamps_of, n, end)   # (3,) or (N, 3)
        # force [N] (and torque [N m]) as the one compiled predictor call per piece takes it
        wrench = values if batch.has_torque or values.shape[1] == 3 else values[:, :3]
        sensor = self._sensor
        q: Any
        v: Any
        a: Any
        acc: Any
        if not cuts:                    # one state for the whole run: one piece
            q, v, a, acc, _ = self._integrator(dt, self.model).predict(
                wrench, points, self.model.mass_state.center_of_mass, first_interval,
                sensor=sensor)
            states = [self._current_state] * len(run)
        else:
            q, v, a, acc, states = self._pieces(run, cuts, wrench, points, first_interval,
                                                out)
        self._processed = end
        self._next = run[-1].next
        if single:
            out.append(MotionOutput(batch.stamp, dt, q, v, a, acc, states[0]))
        else:
            j0 = 0
            for b, state in zip(run, states, strict=True):
                j1 = j0 + len(b)
                out.append(MotionOutput(b.stamp, dt, q[j0:j1], v[j0:j1], a[j0:j1],
                                        None if acc is None else acc[j0:j1], state))
                j0 = j1
        self._forget(end - 2 * 10 ** 9)

    def _pieces(self, run: list[Samples], cuts: list, wrench: np.ndarray, points: np.ndarray,
                first_interval: float | None, out: list) -> tuple:
        """A run with state changes inside it: integrated piece by piece, each with the
        state in force (the changes are applied and output on the way); (q, q', q'',
        accelerometer, the state stamp at each batch's last sample)."""
        dt = run[0].period
        n = len(wrench)
        pieces: list[dynamics.Prediction] = []

        def integrate(i0: int, i1: int) -> None:
            model = self.model
            pieces.append(self._integrator(dt, model).predict(
                wrench[i0:i1], points if points.ndim == 1 else points[i0:i1],
                model.mass_state.center_of_mass, first_interval if i0 == 0 else None,
                sensor=self._sensor))

        # Each batch's output follows the state changes before its last sample.
        bounds = list(itertools.accumulate((len(b) for b in run), initial=0))
        state_at_end: list[int] = []
        i, k = 0, 0
        for index, stamp, reason, applied in cuts:
            while k < len(run) and bounds[k + 1] <= index:
                state_at_end.append(self._current_state)
                k += 1
            if index > i:
                integrate(i, index)
                i = index
            self._change(applied, stamp, reason, out)
        if i < n:
            integrate(i, n)
        state_at_end += [self._current_state] * (len(run) - k)
        q, v, a, acc = (_joined([p[j] for p in pieces]) for j in range(4))
        return q, v, a, acc, state_at_end

    @property
    def _current_state(self) -> int:
        """Stamp of the state in force (one is always output before the first sample)."""
        assert self._state_stamp is not None
        return self._state_stamp

    def _integrator(self, dt: float, model: FixtureModel) -> dynamics.StreamingIntegrator:
        integ = self._integrators.get(dt)
        if integ is None:
            integ = self._integrators[dt] = dynamics.StreamingIntegrator(dt)
        if self._integrated.get(dt) is not model:    # new matrices from here on
            integ.set_system(model.mass_matrix, model.velocity_matrix, model.stiffness_matrix)
            self._integrated[dt] = model
        return integ

    # --- state changes -----------------------------------------------------------------

    def _changes(self, after: int, until: int, stamps_of: Callable[[], np.ndarray]) -> list:
        """(sample index, stamp, reason, new state) of every change of the applied state in
        (after, until], in order (``stamps_of()`` the samples' stamps [ns]); the applied
        state is not changed here."""
        clamped, massed = self.clamps.stamps, self.mass.stamps
        if not (clamped and clamped[-1] > after) and not (massed and massed[-1] > after):
            return []                   # nothing after the processed samples (most batches)
        events: list[tuple[int, int, Any]] = [
            (s, 0, f) for s, f in self.clamps.between(after, until)]
        events += [(s, 1, m) for s, m in self.mass.between(after, until)]
        if not events:
            return []
        events.sort(key=lambda e: (e[0], e[1]))
        stamps = stamps_of()
        forces, mass = self._applied.forces, self._applied.mass
        cuts = []
        for stamp, kind, value in events:
            if kind == 0:
                if np.max(np.abs(value - forces)) <= self.clamp_resolution:
                    continue
                forces, reason = value, 'clamp forces'
            else:
                if value.same_state(mass):
                    mass = value      # same part; the engagement may be new (no re-solve)
                    continue
                mass, reason = value, 'mass properties'
            index = int(np.searchsorted(stamps, stamp, side='left'))
            cuts.append((index, stamp, reason, _Applied(forces, mass)))
        return cuts

    def _change(self, applied: _Applied, stamp: int, reason: str, out: list | None) -> None:
        """Apply a new state from ``stamp`` on (``out`` None: silently, at a segment
        start, where the state output follows)."""
        self._applied = applied
        try:
            self.model = self._solve(applied)
        except (StaticModelError, ValueError) as exc:
            self._notice(ERROR, 'static_model', f'static model failed at '
                         f'{stamp * 1e-9:.6f} s ({reason}), keeping the previous solution: '
                         f'{exc}')
            return
        if out is not None:
            self._emit_state(stamp, reason, out)

    def _emit_state(self, stamp: int, reason: str, out: list) -> None:
        self._state_stamp = stamp
        out.append(StateOutput(stamp, self.model, reason))
        ratio = self.model.mean_pressure_ratio
        worst = int(np.nanargmax(ratio)) if np.any(np.isfinite(ratio)) else 0
        level = (0 if not np.isfinite(ratio[worst]) else 2 if ratio[worst] > 3.0
                 else 1 if ratio[worst] > 1.1 else 0)
        if level and level != self._pressure_level:
            name = self.model.names[worst]
            self._notice(WARN, 'pressure', (
                f'contact {name}: mean Hertz pressure {ratio[worst]:.2f} x S_y: '
                + ('fully plastic indentation, outside the Hertz contact model (eq. 3.10)'
                   if level == 2 else 'above first yield (about 1.1 S_y)')
                + f' at {stamp * 1e-9:.6f} s'))
        self._pressure_level = level

    def _solve(self, applied: _Applied) -> FixtureModel:
        state = self.initial_mass if applied.mass is None else applied.mass.state
        key = (applied.forces.tobytes(), state.mass, state.center_of_mass.tobytes(),
               state.inertia.tobytes(), state.mass_rate, state.inertia_rate.tobytes(),
               self._compliance_version)
        model = self._models.get(key)
        if model is None:
            previous = getattr(self, 'model', None)
            model = FixtureModel(self.config, clamp_forces=applied.forces, mass_state=state,
                                 damping_ratio=self.damping_ratio,
                                 warm_start=None if previous is None else previous.static,
                                 mre_level=self.mre_level, initial_state=self.initial_mass,
                                 workpiece_stiffness=self.workpiece_stiffness(state))
            if len(self._models) >= 32:
                self._models.pop(next(iter(self._models)))
            self._models[key] = model
        return model

    # --- the machining point -------------------------------------------------------------

    def _machining_points(self, stamps_of: Callable[[], np.ndarray], n: int,
                          end: int) -> np.ndarray:
        """M [m] at every sample (eq. 3.9's torque arm): (N, 3), or (3,) when it is the
        same for all N (the last at ``end`` [ns]); ``stamps_of()`` the samples' stamps."""
        if self.positions.seen:
            stamps = stamps_of()
            tip, direction = self._tip(stamps)
            offset = self._engagement(stamps)
            known = np.all(np.isfinite(offset), axis=1) & np.all(np.isfinite(direction),
                                                                axis=1)
            point = tip.copy()
            if known.any():
                a = self.tool_axis
                f = direction[known]
                c = dynamics._cross(np.broadcast_to(a, f.shape), f)     # a x f, row-wise
                e = offset[known]
                point[known] += f * e[:, :1] + c * e[:, 1:2] + a * e[:, 2:3]
            self._source('tool' if known.all() else 'tip', 'the machining point is the '
                         'tool tip until the geometry model reports the engagement (no '
                         'material removed yet, or no MassProperties.engagement_offset)')
            return point
        m = self.mass.at(end)
        if m is not None and np.all(np.isfinite(m.machining_point)):
            self._source('increment', 'no /cell/tool/position: the machining point is the '
                         'centroid of the last geometry increment (steps of one increment)')
            return m.machining_point
        op = self.config.operation
        if op is not None and op.machining_point is not None:
            self._source('config', 'no /cell/tool/position and no engagement from the '
                         "geometry model: the machining point is the config's "
                         'operation.machining_point')
            return op.machining_point
        self._source('cg', 'no /cell/tool/position and no mass properties with a '
                     'machining point: the torque arm of the wrench is taken about the CG '
                     '(publish the tool position for the correct moment, eq. 3.9)')
        return self.model.mass_state.center_of_mass

    def _source(self, name: str, warning: str) -> None:
        if name != self._m_source:
            self._m_source = name
            self._notice(OK if name == 'tool' else WARN, 'machining_point',
                         'machining point: tool tip + engagement from the removal (Fig. 3.5)'
                         if name == 'tool' else warning)

    def _tip(self, stamps: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Tool tip [m] and unit direction of travel (across the tool axis; NaN before the
        tool has moved) at ``stamps`` [ns]: linear between the reported positions."""
        line = self.positions
        ts = line.stamps
        lo = max(bisect.bisect_right(ts, int(stamps[0])) - 1, 0)
        hi = min(bisect.bisect_left(ts, int(stamps[-1])) + 1, len(ts))
        hi = max(hi, lo + 1)
        origin = ts[lo]
        t = (np.asarray(ts[lo:hi], dtype=np.int64) - origin) * 1e-9
        p = np.asarray(line.values[lo:hi])
        s = (stamps - origin) * 1e-9
        n = len(stamps)
        a = self.tool_axis
        if len(t) == 1:
            tip = np.broadcast_to(p[0], (n, 3)).copy()
            direction = np.broadcast_to(self._direction if self._direction is not None
                                        else np.full(3, np.nan), (n, 3)).copy()
            return tip, direction
        tip = np.column_stack([np.interp(s, t, p[:, j]) for j in range(3)])
        # Direction of each interval between reports; a standstill keeps the previous one.
        dirs = np.empty((len(t) - 1, 3))
        last = self._direction if self._direction is not None else np.full(3, np.nan)
        for k in range(len(t) - 1):
            move = p[k + 1] - p[k]
            move = move - np.dot(move, a) * a
            norm = float(np.linalg.norm(move))
            if norm > 1e-9:
                last = move / norm
            dirs[k] = last
        interval = np.clip(np.searchsorted(t, s, side='right') - 1, 0, len(t) - 2)
        direction = dirs[interval]
        late = s > t[-1]
        if late.any():
            velocity = (p[-1] - p[-2]) / (t[-1] - t[-2])
            ahead = np.minimum(s[late] - t[-1], MAX_EXTRAPOLATION)
            tip[late] = p[-1] + ahead[:, None] * velocity
        if np.all(np.isfinite(direction[-1])):
            self._direction = direction[-1]
        return tip, direction

    def _engagement(self, stamps: np.ndarray) -> np.ndarray:
        """(N, 3) engagement offset [m] (feed frame) in force at every sample; NaN: none."""
        n = len(stamps)
        out = np.full((n, 3), np.nan)
        current = self.mass.at(int(stamps[0]))
        if current is not None:
            out[:] = current.engagement
        for stamp, value in self.mass.between(int(stamps[0]), int(stamps[-1])):
            out[int(np.searchsorted(stamps, stamp, side='left')):] = value.engagement
        return out

    # --- bookkeeping -------------------------------------------------------------------

    def _check_late(self, name: str, stamp: int) -> int:
        """The stamp a state value is kept at: its own, or, when it arrives after the
        samples it applies to were processed, the next sample's (with a WARN saying by
        how much it was late)."""
        if self._processed == NEVER or stamp > self._processed:
            return stamp
        lateness = (self._processed - stamp) * 1e-9
        if lateness * 1e9 > self.resync:
            return stamp                # another time base: the wrench stream resyncs
        count, worst = self.late.get(name, (0, 0.0))
        self.late[name] = (count + 1, max(worst, lateness))
        self._notice(WARN, f'late_{name}', f'{name} stamped {stamp * 1e-9:.6f} s arrived '
                     f'{lateness:.3f} s after the samples it applies to were processed '
                     f'(reorder window {self.reorder * 1e-9:g} s); it applies from the '
                     f'next sample on ({count + 1} late so far)')
        return self._next if self._next is not None else self._processed + 1

    def _restart(self, stamp: int, reason: str) -> None:
        """A clock jump: finish the old segment, then start from rest in the new one."""
        self._notice(WARN, 'clock_jump', reason)
        while self._pending:            # what was received before the jump goes out first
            self._process([heapq.heappop(self._pending)[2]], self._carry)
        for line in (self.positions, self.clamps, self.mass):
            line.restart()
        for line, t, value in self._since_wrench:      # the new time base's states
            line.add(t, value)
        self._since_wrench = []
        for integ in self._integrators.values():
            integ.reset()
        self._processed = NEVER
        self._next = None
        self._data_now = NEVER
        self._state_stamp = None        # the state is output again at the new stamps
        self._direction = None

    def _forget(self, before: int) -> None:
        for _, line in self._lines:
            if len(line.stamps) > 64:
                line.forget(before)

    def _notice(self, level: int, key: str, text: str) -> None:
        self.notices.append(Notice(level, key, text))

    def take_notices(self) -> list[Notice]:
        notices, self.notices = self.notices, []
        return notices
