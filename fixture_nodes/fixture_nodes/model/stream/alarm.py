"""The stability alarm: margins windows (thesis eq. 3.1) as alarm episodes in data time.

A cut near the limit flips between stable and unstable windows at the tooth frequency; an
alarm that followed each window would rise and clear many times a second. An episode is
raised by the first unstable window, collects every (contact, kind) that is unstable in
any of its windows, and clears once the windows have been stable for ``hold`` [s] of data
time (an off-delay, as alarm practice has it: ANSI/ISA-18.2). Everything is a function of
the windows' stamps, so a replay at any speed or offline raises and clears the same
episodes at the same stamps.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from fixture_nodes.model.mechanics.stability import LIFTOFF
from fixture_nodes.model.stream.stability import MarginWindow


@dataclasses.dataclass(frozen=True)
class AlarmChange:
    """What one window changed: ``raised`` (a new episode), ``grown`` (a contact or kind
    joined the episode) or ``cleared`` (stable for the hold)."""

    kind: str
    unstable: tuple[tuple[int, int], ...]   # (contact index, LIFTOFF or SLIP), sorted
    since: int          # [ns] the worst sample of the episode's first unstable window
    last: int           # [ns] end of the episode's last unstable window
    windows: int        # unstable windows in the episode


class StabilityAlarm:
    """Alarm episodes over margins windows, in data time (module docstring).

    ``update(window)`` takes each :class:`~fixture_nodes.model.stream.MarginWindow` in
    stamp order and returns an :class:`AlarmChange` or None. ``hold`` [s] >= 0: stable data
    after the last unstable window before the episode clears (0: the first stable window
    clears it)."""

    def __init__(self, hold: float):
        if not hold >= 0.0:
            raise ValueError(f'alarm hold must be >= 0 s, got {hold!r}')
        self.hold_ns = round(hold * 1e9)
        self.active = False
        self.latest: MarginWindow | None = None     # the episode's latest unstable window
        self._last = 0              # [ns] its end
        self._unstable: set[tuple[int, int]] = set()
        self._since = 0
        self._windows = 0

    def update(self, window: MarginWindow) -> AlarmChange | None:
        status = window.status
        if not status.any():
            if self.active and window.end - self._last >= self.hold_ns:
                self.active = False
                return self._change('cleared')
            return None
        contacts = np.flatnonzero(status)
        kinds = status[contacts]
        onset = np.where(kinds == LIFTOFF, window.liftoff_time[contacts],
                         window.slip_time[contacts])
        pairs = set(zip(contacts.tolist(), kinds.tolist(), strict=True))
        self.latest, self._last = window, window.end
        if not self.active:
            self.active, self._unstable, self._windows = True, pairs, 1
            self._since = int(onset.min())
            return self._change('raised')
        self._windows += 1
        if pairs <= self._unstable:
            return None
        self._unstable |= pairs
        return self._change('grown')

    def _change(self, kind: str) -> AlarmChange:
        return AlarmChange(kind, tuple(sorted(self._unstable)), self._since, self._last,
                           self._windows)
