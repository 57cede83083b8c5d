"""The stability stream core: predicted workpiece motion and fixture states in, contact
margins (eq. 3.1) per window of data time out.

Windows are ``window`` [s] of data time on a grid fixed in absolute time, with their
boundaries half a sample before each multiple of ``window``, so a window holds the same
samples whatever the batches were (a replay that joins batches gives the same margins).
A window is evaluated as soon as its last sample is in. Each sample is checked with the
static solution in force at its stamp (the latest fixture state stamped at or before it):
a state change inside a window splits it, and the window reports the worst values of both
parts. A motion batch names the fixture state it was computed with
(``fixture_state_stamp``); it waits until that state is known.
"""

from __future__ import annotations

from collections.abc import Callable
import dataclasses
import heapq

import numpy as np

from fixture_nodes.model.config import FixtureConfig
from fixture_nodes.model.mechanics.stability import (
    CRITERIA,
    LIFTOFF,
    SLIP,
    StabilityCriteria,
    STICK,
)
from fixture_nodes.model.mechanics.statics import StaticSolution
from fixture_nodes.model.stream.dynamics import Notice, WARN
from fixture_nodes.model.stream.inputs import Samples
from fixture_nodes.model.stream.timeline import NEVER, Timeline


@dataclasses.dataclass(frozen=True)
class FixtureStateData:
    """What the criteria (3.1) need of a fixture state: the static solution, the composite
    stiffness (n, 3) [N/m], the CG [m] about which the motion is taken, and mu_s."""

    static: StaticSolution
    stiffness: np.ndarray
    center_of_mass: np.ndarray
    friction: float

    @classmethod
    def of_model(cls, model) -> FixtureStateData:
        """From a :class:`~fixture_nodes.model.mechanics.system.FixtureModel`."""
        return cls(model.static, model.local_stiffness, model.mass_state.center_of_mass,
                   float(model.friction))


def criteria_builder(config: FixtureConfig, criterion: str
                     ) -> Callable[[FixtureStateData], StabilityCriteria]:
    """The function that makes the criteria of ``criterion`` form for a fixture state."""
    if criterion not in CRITERIA:
        raise ValueError(f'criterion must be one of {", ".join(CRITERIA)}, got {criterion!r}')

    def build(state: FixtureStateData) -> StabilityCriteria:
        return StabilityCriteria(config.configuration_matrix(state.center_of_mass),
                                 state.static, state.stiffness, state.friction, criterion)
    return build


@dataclasses.dataclass(frozen=True)
class MarginWindow:
    """Worst lift-off and macro-slip values of one window, per contact (config order)."""

    start: int                  # [ns] first sample
    end: int                    # [ns] last sample
    liftoff: np.ndarray         # (n,) [m] > 0: lift-off
    slip: np.ndarray            # (n,) [N] > 0: macro-slip
    status: np.ndarray          # (n,) uint8 STICK, SLIP or LIFTOFF
    liftoff_time: np.ndarray    # (n,) int64 [ns] of the worst lift-off sample
    slip_time: np.ndarray       # (n,) int64 [ns] of the worst slip sample
    samples: int

    @property
    def stable(self) -> bool:
        return not self.status.any()        # STICK is 0


class _Window:
    def __init__(self, index: int, n: int):
        self.index = index
        self.n = n
        self.start = NEVER
        self.end = NEVER
        self.samples = 0
        # The worst (lift-off, slip) values so far (2, n) and the stamps [ns] of their
        # samples, from the first merge on (before it: -inf at stamp 0).
        self.worst = _EMPTY
        self.when = _NO_STAMPS

    def merge(self, start: int, end: int, count: int, worst: np.ndarray,
              when: np.ndarray) -> None:
        """Add the worst (lift-off, slip) values (2, n) of ``count`` more samples
        (``start`` .. ``end`` [ns]) and their samples' stamps (2, n) [ns]."""
        self.end = end
        if self.samples == 0:
            self.start = start
            self.samples = count
            # What merging into -inf at stamp 0 gives: the values, a -inf one at stamp 0.
            self.worst = worst
            self.when = np.where(worst == -np.inf, 0, when)
            return
        self.samples += count
        # as np.argmax: larger, or a NaN (a diverged prediction) where there was none
        better = ~(worst <= self.worst) & (self.worst == self.worst)
        self.worst = np.where(better, worst, self.worst)
        self.when = np.where(better, when, self.when)

    def result(self) -> MarginWindow:
        if self.samples == 0:
            self.merge(self.start, self.end, 0, np.full((2, self.n), -np.inf),
                       np.zeros((2, self.n), dtype=np.int64))
        # LIFTOFF where the lift-off value is not <= 0, else SLIP where the slip value is
        # not (a NaN is never a stick), else STICK: the larger code of the two.
        status = (~(self.worst <= 0) * _CODES).max(axis=0)
        return MarginWindow(self.start, self.end, self.worst[0], self.worst[1], status,
                            self.when[0], self.when[1], self.samples)


_EMPTY = np.full((2, 0), -np.inf)
_NO_STAMPS = np.zeros((2, 0), dtype=np.int64)
_CODES = np.array([[LIFTOFF], [SLIP]], dtype=np.uint8)
assert STICK == 0 and SLIP < LIFTOFF


def window_runs(stamps: np.ndarray, half: int, window: int, n: int,
                liftoff: np.ndarray | None = None, slip: np.ndarray | None = None
                ) -> tuple[np.ndarray, ...]:
    """:meth:`StabilityCriteria.window_margins` in numpy, from the (N, n) lift-off and slip
    values of every sample (None: samples without values, -inf, that still count in their
    windows): the worst value and its first row per run of samples in one window."""
    index = (stamps + half) // window
    n_samples = len(stamps)
    starts = np.flatnonzero(np.r_[True, index[1:] != index[:-1]])
    last = np.r_[starts[1:] - 1, n_samples - 1]
    runs = len(starts)
    if liftoff is None or slip is None:
        return (index[starts], starts, last, np.full((runs, 2, n), -np.inf),
                np.broadcast_to(starts[:, None, None], (runs, 2, n)))
    counts = last - starts + 1
    rows = np.arange(n_samples)[:, None]
    worst = np.empty((runs, 2, n))
    at = np.empty((runs, 2, n), dtype=np.int64)
    for j, values in enumerate((liftoff, slip)):
        worst[:, j] = np.maximum.reduceat(values, starts, axis=0)
        first = np.minimum.reduceat(np.where(values == np.repeat(worst[:, j], counts, axis=0),
                                             rows, n_samples), starts, axis=0)
        at[:, j] = np.minimum(first, n_samples - 1)
    return index[starts], starts, last, worst, at


class StabilityStream:
    """See the module docstring. ``criteria(state)`` builds the
    :class:`StabilityCriteria` of a state added with :meth:`add_state` (so that a new
    criterion form can rebuild them)."""

    def __init__(self, n_contacts: int, criteria: Callable[[object], StabilityCriteria],
                 window: float = 0.01, exact: bool = False, reorder_window: float = 0.05,
                 resync_jump: float = 1.0):
        from fixture_nodes.model.mechanics import kernels
        kernels.warm_up()       # the compiled criteria load now, not in the first window
        if not window > 0:
            raise ValueError(f'window must be > 0 s, got {window}')
        self.n = n_contacts
        self.build = criteria
        self.window = int(round(window * 1e9))
        self.exact = exact
        self.reorder = int(round(reorder_window * 1e9))
        self.resync = int(round(resync_jump * 1e9))
        self.states: Timeline = Timeline()
        self.notices: list[Notice] = []
        self._criteria: dict[int, tuple[object, StabilityCriteria]] = {}   # id(state) ->
        self._carry: list[MarginWindow] = []
        self._pending: list = []
        self._seq = 0
        self._data_now = NEVER
        self._next: int | None = None
        self._current: _Window | None = None
        self._since_motion: list[tuple[int, object]] = []

    @property
    def idle(self) -> bool:
        """Nothing waits and no window is open."""
        return not self._pending and self._current is None

    def set_criteria(self, criteria: Callable[[object], StabilityCriteria]) -> None:
        """Use another criterion form from the next sample on."""
        self.build = criteria
        self._criteria.clear()

    def add_state(self, stamp: int, state: object) -> None:
        self._since_motion.append((stamp, state))
        self.states.add(stamp, state)

    def add_motion(self, samples: Samples, state_stamp: int | None = None) -> None:
        """A motion batch; one that starts before the end of the previous one, or more
        than ``resync_jump`` after it, starts a new segment (the dynamics stream outputs
        contiguous batches within a segment)."""
        jump = samples.stamp - self._data_now
        if self._data_now != NEVER and (jump > self.resync or jump <= 0):
            self._notice(WARN, 'clock_jump', f'motion stream stamp jumped by '
                         f'{jump * 1e-9:+.3f} s: new segment')
            self._carry += self.poll(flush=True)
            self.states.restart()
            # The states received since the last batch are the new segment's (the dynamics
            # stream outputs a segment's state before its motion).
            for stamp, state in self._since_motion:
                self.states.add(stamp, state)
            self._next = None
            self._data_now = NEVER
        self._since_motion = []
        heapq.heappush(self._pending, (samples.stamp, self._seq, samples, state_stamp))
        self._seq += 1
        self._data_now = max(self._data_now, samples.end)

    def poll(self, flush: bool = False) -> list[MarginWindow]:
        out, self._carry = self._carry, []
        while self._pending:
            stamp, _, samples, state_stamp = self._pending[0]
            if not (flush or self._state_known(samples, state_stamp)):
                break
            heapq.heappop(self._pending)
            self._process(samples, out)
        if flush and not self._pending and self._current is not None:
            out.append(self._close())
        return out

    def _state_known(self, samples: Samples, state_stamp: int | None) -> bool:
        if state_stamp is not None:
            if state_stamp in self.states.stamps:
                return True
        elif self.states.seen and self.states.at(samples.stamp) is not None:
            return True
        if not self.exact and self._data_now >= samples.end + self.reorder:
            self._notice(WARN, 'no_state', f'motion batch stamped {samples.stamp * 1e-9:.6f} '
                         f's evaluated without its fixture state (stamped '
                         f'{(state_stamp or 0) * 1e-9:.6f} s), which has not arrived')
            return True
        return False

    def _process(self, samples: Samples, out: list) -> None:
        stamps = samples.sample_stamps()
        n_samples = len(stamps)
        if self._next is not None and samples.stamp - self._next > samples.period_ns * 0.25 \
                and self._current is not None:
            out.append(self._close())       # a gap ends the window
        half = int(round(samples.period_ns / 2))
        q = samples.values
        # The worst values of every run of samples in one window, each sample by the state
        # in force at its stamp (a state change splits a run), in one compiled pass each.
        bounds = [0, n_samples]
        known = self.states.stamps
        changes = (list(self.states.between(samples.stamp, samples.end))
                   if known and known[-1] > samples.stamp else None)
        if changes:
            cuts = {int(np.searchsorted(stamps, s, side='left')) for s, _ in changes}
            bounds = [0] + sorted(c for c in cuts if 0 < c < n_samples) + [n_samples]
        for i0, i1 in zip(bounds[:-1], bounds[1:], strict=True):
            t = stamps if i1 - i0 == n_samples else stamps[i0:i1]
            criteria = self._criteria_at(samples.stamp if i0 == 0 else int(t[0]))
            if criteria is None:
                self._notice(WARN, 'no_state', 'motion samples before any fixture state: '
                             'not evaluated')
                runs = window_runs(t, half, self.window, self.n)
            elif hasattr(criteria, 'window_margins'):
                runs = criteria.window_margins(q if t is stamps else q[i0:i1], t,
                                               self.window, half)
            else:       # criteria that only give the values of every sample (duck-typed)
                runs = window_runs(t, half, self.window, self.n,
                                   *criteria.values(q[i0:i1]))
            keys, firsts, lasts, worst, at = runs
            for r, key in enumerate(keys.tolist()):
                if self._current is not None and self._current.index != key:
                    out.append(self._close())
                if self._current is None:
                    self._current = _Window(key, self.n)
                first, last = int(firsts[r]), int(lasts[r])
                self._current.merge(int(t[first]), int(t[last]), last - first + 1,
                                    worst[r], t[at[r]])
        self._next = samples.next
        # The window is complete when the next sample would belong to the next one.
        if self._current is not None and (samples.next + half) // self.window != \
                self._current.index:
            out.append(self._close())

    def _criteria_at(self, stamp: int) -> StabilityCriteria | None:
        state = self.states.at(stamp)
        if state is None:
            return None
        cached = self._criteria.get(id(state))
        if cached is None or cached[0] is not state:
            cached = self._criteria[id(state)] = (state, self.build(state))
        return cached[1]

    def _close(self) -> MarginWindow:
        window, self._current = self._current, None
        assert window is not None
        if len(self.states) > 64:
            self.states.forget(window.start)
            live = {id(s) for s in self.states.values} | {id(self.states.initial)}
            self._criteria = {k: v for k, v in self._criteria.items() if k in live}
        return window.result()

    def _notice(self, level: int, key: str, text: str) -> None:
        self.notices.append(Notice(level, key, text))

    def take_notices(self) -> list[Notice]:
        notices, self.notices = self.notices, []
        return notices

