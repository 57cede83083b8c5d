"""A replay's outputs summarised (worst margins, instability events, RMS acceleration) and
checked against a scenario's ground truth."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from fixture_nodes.model.mechanics.stability import LIFTOFF, SLIP

KIND_NAMES = {LIFTOFF: 'liftoff', SLIP: 'slip'}


@dataclasses.dataclass
class Event:
    contact: str
    kind: str                 # 'liftoff' or 'slip'
    time: float               # [s] since the first sample of the bag
    value: float              # [m] or [N], the worst value of the first unstable window


@dataclasses.dataclass
class ReplayResult:
    bag: object                   # pathlib.Path of the bag
    config_name: str
    contacts: list[str]
    worst_liftoff: np.ndarray     # [m] per contact over the run
    worst_slip: np.ndarray        # [N]
    events: list[Event]
    samples_in: int               # wrench samples in the bag
    samples_out: int              # motion samples the dynamics node published
    windows: int
    rms_measured: np.ndarray | None     # [m/s^2] per axis over the run
    rms_predicted: np.ndarray | None
    series: dict                  # time series for the plots
    output_bag: object            # pathlib.Path of the recorded outputs, or None
    wall_time: float              # [s]
    bag_duration: float           # [s]
    rejected: list = dataclasses.field(default_factory=list)   # what the nodes refused
    first_stamp: int = 0          # [ns] the bag's first wrench sample: time 0 of the series


@dataclasses.dataclass
class ReplayOutputs:
    """What the suite computed from a bag, in data time, as arrays: from a ROS replay's
    recorded outputs or from the offline stream cores (the two must be equal)."""

    motion_stamp: np.ndarray        # (B,) int64 [ns] first sample of each motion batch
    motion_period: np.ndarray       # (B,) [s]
    motion: list[np.ndarray]        # B x (N, 6) q [m, rad]
    predicted: list[np.ndarray]     # B x (N, 3) [m/s^2] at the accelerometer (or empty)
    window_start: np.ndarray        # (W,) int64 [ns]
    window_end: np.ndarray          # (W,) int64 [ns]
    liftoff: np.ndarray             # (W, n) [m]
    slip: np.ndarray                # (W, n) [N]
    status: np.ndarray              # (W, n) uint8
    state_stamp: np.ndarray         # (K,) int64 [ns] from which each fixture state applies
    state_frequencies: list[np.ndarray]   # K x natural frequencies [Hz]
    notices: list[str] = dataclasses.field(default_factory=list)

    @property
    def samples(self) -> int:
        return int(sum(len(q) for q in self.motion))

    @property
    def windows(self) -> int:
        return len(self.window_end)

    def sample_stamps(self) -> np.ndarray:
        """(N,) int64 [ns] of every motion sample, in order (the batches' own grids)."""
        parts = [stamp + np.round(np.arange(len(q)) * period * 1e9).astype(np.int64)
                 for stamp, period, q in zip(self.motion_stamp, self.motion_period,
                                             self.motion, strict=True)]
        return np.concatenate(parts) if parts else np.zeros(0, dtype=np.int64)

    def differences(self, other: ReplayOutputs, tolerance: float = 1e-9) -> list[str]:
        """What differs from ``other`` beyond ``tolerance`` (relative to each array's
        scale): empty when the two replays computed the same. Motion and predicted
        acceleration are compared sample by sample (stamps exactly), whatever batches
        carried them (a coalescing player merges batches)."""
        out = []
        for name in ('window_start', 'window_end', 'state_stamp'):
            a, b = getattr(self, name), getattr(other, name)
            if len(a) != len(b) or not np.array_equal(a, b):
                out.append(f'{name}: {len(a)} vs {len(b)} entries, or different stamps')
        a, b = self.sample_stamps(), other.sample_stamps()
        if len(a) != len(b) or not np.array_equal(a, b):
            out.append(f'motion sample stamps: {len(a)} vs {len(b)} samples, or different '
                       f'stamps')
        for name, width in (('motion', 6), ('predicted', 3)):
            x, y = (np.concatenate(getattr(r, name)) if getattr(r, name)
                    else np.zeros((0, width)) for r in (self, other))
            if x.shape != y.shape or not _close(x, y, tolerance):
                out.append(f'{name} differs (shapes {x.shape} / {y.shape}, max |diff| '
                           f'{_maxdiff(x, y):.3g})')
        a, b = self.state_frequencies, other.state_frequencies
        if len(a) != len(b):
            out.append(f'state_frequencies: {len(a)} vs {len(b)} states')
        else:
            for k, (x, y) in enumerate(zip(a, b, strict=True)):
                if x.shape != y.shape or not _close(x, y, tolerance):
                    out.append(f'state_frequencies[{k}] differs (max |diff| '
                               f'{_maxdiff(x, y):.3g})')
                    break
        for name in ('liftoff', 'slip', 'status'):
            a, b = getattr(self, name), getattr(other, name)
            if a.shape != b.shape or not _close(a, b, tolerance):
                out.append(f'{name} differs (max |diff| {_maxdiff(a, b):.3g})')
        return out


def outputs_from(motion, predicted, windows, states) -> ReplayOutputs:
    """ReplayOutputs of (stamp, period, q) motion, {stamp: a} predictions, (start, end,
    liftoff, slip, status) windows and (stamp, frequencies) states, sorted by stamp."""
    motion = sorted(motion, key=lambda m: m[0])
    windows = sorted(windows, key=lambda w: w[1])
    states = sorted(states, key=lambda s: s[0])
    n = len(windows[0][2]) if windows else 0
    return ReplayOutputs(
        motion_stamp=np.array([m[0] for m in motion], dtype=np.int64),
        motion_period=np.array([m[1] for m in motion]),
        motion=[m[2] for m in motion],
        predicted=[predicted[m[0]] for m in motion if m[0] in predicted],
        window_start=np.array([w[0] for w in windows], dtype=np.int64),
        window_end=np.array([w[1] for w in windows], dtype=np.int64),
        liftoff=np.array([w[2] for w in windows]).reshape(-1, n),
        slip=np.array([w[3] for w in windows]).reshape(-1, n),
        status=np.array([w[4] for w in windows], dtype=np.uint8).reshape(-1, n),
        state_stamp=np.array([s[0] for s in states], dtype=np.int64),
        state_frequencies=[s[1] for s in states])


def _close(a: np.ndarray, b: np.ndarray, tolerance: float) -> bool:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    scale = max(float(np.max(np.abs(a))) if a.size else 0.0, 1e-30)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= tolerance * scale))


def _maxdiff(a: np.ndarray, b: np.ndarray) -> float:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return float(np.max(np.abs(a - b))) if a.shape == b.shape and a.size else float('nan')


def summarise(bag, cfg, outputs: ReplayOutputs, measured: dict[int, np.ndarray],
              samples_in: int, duration: float, t_first: int | None, wall: float,
              output_bag, rejected_samples: int = 0) -> ReplayResult:
    """The ReplayResult of ``outputs``; ``measured`` maps each accelerometer sample's stamp
    [us] to its (3,) value, ``t_first`` [ns] is the bag's first wrench sample."""
    names = [e.name for e in cfg.elements]
    n = len(names)
    t0 = (t_first or 0) * 1e-9
    if outputs.windows:
        lift, slip, status = outputs.liftoff, outputs.slip, outputs.status
        t_end = outputs.window_end * 1e-9 - t0
        worst_l, worst_s = lift.max(axis=0), slip.max(axis=0)
    else:
        lift = slip = status = np.zeros((0, n))
        t_end = np.zeros(0)
        worst_l = worst_s = np.full(n, np.nan)
    events = []
    for i, name in enumerate(names):
        for kind in (LIFTOFF, SLIP):
            hits: np.ndarray | list[int] = (np.flatnonzero(status[:, i] == kind)
                                            if len(status) else [])
            if len(hits):
                k = int(hits[0])
                value = lift[k, i] if kind == LIFTOFF else slip[k, i]
                events.append(Event(name, KIND_NAMES[kind], float(t_end[k]), float(value)))
    events.sort(key=lambda e: e.time)
    rms_m = rms_p = None
    series = {'time': t_end, 'liftoff': lift, 'slip': slip}
    pred = {}
    for stamp, period, a in zip(outputs.motion_stamp, outputs.motion_period,
                                outputs.predicted, strict=False):
        for j, row in enumerate(a):
            pred[int(round((int(stamp) + j * period * 1e9) * 1e-3))] = row
    common = sorted(set(pred) & set(measured))
    if common:
        p = np.array([pred[k] for k in common])
        m = np.array([measured[k] for k in common])
        rms_p = np.sqrt(np.mean(p * p, axis=0))
        rms_m = np.sqrt(np.mean(m * m, axis=0))
        series['accel_time'] = np.array(common) * 1e-6 - t0
        series['accel_measured'] = m
        series['accel_predicted'] = p
    return ReplayResult(bag, cfg.name, names, worst_l, worst_s, events,
                        samples_in - rejected_samples, outputs.samples, outputs.windows,
                        rms_m, rms_p, series, output_bag, wall, duration,
                        rejected=list(outputs.notices), first_stamp=int(t_first or 0))


def check(result: ReplayResult, truth: dict, window_tolerance: float = 0.02,
          accel_tolerance: float = 0.10) -> list[str]:
    """Differences from the sidecar's ground truth (empty: pass).

    - every wrench sample in gives a motion sample out;
    - stable scenario: no window is flagged, and the predicted RMS acceleration is within
      ``accel_tolerance`` of the measured one on every axis;
    - the truth's first instability, the earlier of its first lift-off and first macro-slip,
      is flagged at that contact and of that kind: a lift-off in a window that ends within
      one window plus ``window_tolerance`` [s] of the truth's time; a slip in a window that
      ends no later than that (it may come earlier: the force criterion of eq. 3.1 flags
      sliding before the truth's contact has moved the 20 um of a slip event).
    Later events of the truth are secondary (the predictor is linear and does not follow
    the part once a contact has opened or slipped) and are not required.
    """
    problems = []
    if result.windows == 0:
        problems.append('no margin window was evaluated: nothing to check')
    if result.samples_out != result.samples_in:
        problems.append(f'samples in {result.samples_in} != samples out {result.samples_out}')
    events = truth.get('events') or []
    if truth.get('stable', not events):
        if result.events:
            e = result.events[0]
            problems.append(f'stable scenario flagged: {e.kind} at {e.contact} at '
                            f't = {e.time:.4f} s')
        if result.rms_measured is not None:
            rel = np.abs(result.rms_predicted - result.rms_measured) / result.rms_measured
            if np.any(rel > accel_tolerance):
                problems.append(f'predicted RMS acceleration differs by '
                                f'{rel.max() * 100:.1f} % (> {accel_tolerance * 100:g} %)')
        return problems
    window = result.bag_duration / max(result.windows, 1)
    firsts: list[Any] = [truth.get(f'first_{kind}') or next(
        (e for e in events if e['kind'] == kind), None) for kind in ('liftoff', 'slip')]
    firsts = [dict(e, kind=kind) for e, kind in zip(firsts, ('liftoff', 'slip'), strict=True)
              if e]
    if not firsts:
        return problems
    first = min(firsts, key=lambda e: float(e['time_s']))
    kind, contact, t = first['kind'], first['contact'], float(first['time_s'])
    name = 'lift-off' if kind == 'liftoff' else 'macro-slip'
    hits = [e for e in result.events if e.kind == kind and e.contact == contact]
    low = -window_tolerance if kind == 'liftoff' else -np.inf
    if not hits:
        problems.append(f'{name} at {contact} (truth t = {t:.4f} s, its first instability) '
                        f'not flagged')
    elif not low <= hits[0].time - t <= window + window_tolerance:
        problems.append(f'{name} at {contact} flagged in the window ending at '
                        f'{hits[0].time:.4f} s, truth {t:.4f} s (window {window:.3f} s)')
    return problems
