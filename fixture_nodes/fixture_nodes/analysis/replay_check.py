"""A replay's outputs summarised (worst margins, instability events, RMS acceleration) and
checked against a scenario's ground truth."""

from __future__ import annotations

import dataclasses
import pathlib
from typing import Any

import numpy as np

from fixture_nodes.model.mechanics.stability import LIFTOFF, SLIP

KIND_NAMES = {LIFTOFF: 'liftoff', SLIP: 'slip'}


def _seconds(stamp) -> float:
    """[s] of a builtin_interfaces/Time (any object with ``sec`` and ``nanosec``)."""
    return stamp.sec + stamp.nanosec * 1e-9


@dataclasses.dataclass
class Event:
    contact: str
    kind: str                 # 'liftoff' or 'slip'
    time: float               # [s] since the first sample of the bag
    value: float              # [m] or [N], the worst value of the first unstable window


@dataclasses.dataclass
class ReplayResult:
    bag: pathlib.Path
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
    output_bag: pathlib.Path | None
    wall_time: float              # [s]
    bag_duration: float           # [s]


def _summarise(bag, cfg, margins, samples_out, samples_in, predicted, measured, t_first,
               output_bag, wall, duration) -> ReplayResult:
    names = [e.name for e in cfg.elements]
    n = len(names)
    t_first = t_first or 0.0
    if margins:
        lift = np.array([m.liftoff for m in margins])
        slip = np.array([m.slip for m in margins])
        status = np.array([m.status for m in margins])
        t_end = np.array([_seconds(m.header.stamp) for m in margins]) - t_first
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
    if predicted and measured:
        pred = _by_time(predicted)
        meas = _by_time(measured)
        common = sorted(set(pred) & set(meas))
        if common:
            p = np.array([pred[k] for k in common])
            m = np.array([meas[k] for k in common])
            rms_p = np.sqrt(np.mean(p * p, axis=0))
            rms_m = np.sqrt(np.mean(m * m, axis=0))
            series['accel_time'] = np.array(common) * 1e-6 - t_first
            series['accel_measured'] = m
            series['accel_predicted'] = p
    return ReplayResult(bag, cfg.name, names, worst_l, worst_s, events, samples_in,
                        samples_out, len(margins), rms_m, rms_p, series, output_bag, wall,
                        duration)


def _by_time(batches) -> dict[int, np.ndarray]:
    """Samples keyed by their time in microseconds (pairs the two streams exactly)."""
    out = {}
    for b in batches:
        t0 = _seconds(b.header.stamp)
        for j, (x, y, z) in enumerate(zip(b.accel_x, b.accel_y, b.accel_z, strict=True)):
            out[int(round((t0 + j * b.sample_period) * 1e6))] = np.array([x, y, z])
    return out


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
