"""stability_node: contact margins per window of data time (thesis eq. 3.1, 3.2).

A thin adapter around :class:`fixture_nodes.model.stream.StabilityStream`. Subscribes
``/cell/workpiece/motion_batch`` and ``/cell/fixture/state``; publishes
``/cell/contacts/margins`` (fixture_msgs/ContactMargins) for every ``window`` [s] of data
time (stamp: the window's last sample), each sample checked with the fixture state in force
at its stamp, and an ERROR on ``/diagnostics`` naming the contact, the kind of instability
and the time whenever a window is unstable (a changed set of unstable contacts at most
every 0.1 s of wall time; the latest values are in the key-values). ``criterion``: thesis
(eq. 3.1 as written) or force (actual contact forces); empty: the config's.
"""

from __future__ import annotations

import time

import numpy as np

from fixture_msgs.msg import ContactMargins, FixtureState, WorkpieceMotionBatch
from fixture_nodes.model.mechanics.stability import CRITERIA, LIFTOFF, SLIP
from fixture_nodes.model.stream import inputs, MarginWindow, StabilityStream
from fixture_nodes.model.stream.stability import criteria_builder, FixtureStateData
from fixture_nodes.ros import (
    CellNode,
    declare,
    ERROR,
    FIXTURE_FRAME,
    LOSSLESS,
    ns_to_stamp,
    OK,
    STATE,
    static_from_fixture_state,
    STREAM,
    WARN,
)

KIND = {LIFTOFF: 'lift-off', SLIP: 'macro-slip'}
ERROR_INTERVAL = 0.1    # [s] shortest wall time between two different UNSTABLE messages


class StabilityNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('stability_node', 'contact stability', **kwargs)
        self.criterion = declare(self, 'criterion', '',
                                 'thesis (eq. 3.1 as written) or force (actual contact '
                                 'forces); empty: the config value')
        self.window = declare(self, 'window', 0.01, 'length [s] of data time of an evaluated '
                              'window (on a fixed grid: the same windows whatever the '
                              'batches)', low=1e-4, high=60.0, read_only=True)
        self.exact = declare(self, 'exact', False, 'replay: a motion batch waits for its '
                             'fixture state however long; live: at most reorder_window',
                             read_only=True)
        self.reorder_window = declare(self, 'reorder_window', 0.05, 'live: longest wait [s] '
                                      'of data time for the fixture state of a batch',
                                      low=0.0, high=10.0, read_only=True)
        self.input_patience = declare(self, 'input_patience', 0.25, 'wall time [s] without '
                                      'input after which the last window goes out',
                                      low=0.01, high=60.0, read_only=True)
        # Validate first, apply after (rclpy calls on-set callbacks newest first).
        self.add_on_set_parameters_callback(self._validate)
        self.add_post_set_parameters_callback(self._apply)
        self.core: StabilityStream | None = None
        self.unstable_windows = 0
        self.published_windows = 0
        self._last_unstable = ()
        self._since = 0.0
        self._last_error = -1e9         # monotonic time of the last UNSTABLE message
        self._last_input = time.monotonic()
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        self.names = [e.name for e in self.config.elements]
        self.core = StabilityStream(len(self.names), self._builder(), window=self.window,
                                    exact=self.exact, reorder_window=self.reorder_window)
        self.pub = self.create_publisher(ContactMargins, '/cell/contacts/margins', STREAM)
        self.create_subscription(FixtureState, '/cell/fixture/state', self.on_state, STATE)
        self.create_subscription(WorkpieceMotionBatch, '/cell/workpiece/motion_batch',
                                 self.on_motion, LOSSLESS)
        self.create_timer(max(0.01, self.input_patience / 2), self.on_tick)
        self.diagnostics.set(OK, 'waiting for /cell/fixture/state')

    # --- parameters --------------------------------------------------------------------

    def _builder(self):
        return criteria_builder(self.config, self.criterion or self.config.model.criterion)

    def _validate(self, params):
        from rcl_interfaces.msg import SetParametersResult
        for p in params:
            if p.name == 'criterion' and p.value not in ('', *CRITERIA):
                return SetParametersResult(successful=False, reason=(
                    f'criterion: must be one of {", ".join(CRITERIA)} or empty, got '
                    f'{p.value!r}'))
        return SetParametersResult(successful=True)

    def _apply(self, params) -> None:
        for p in params:
            if p.name == 'criterion':
                self.criterion = p.value
                if self.core is not None:
                    self.core.set_criteria(self._builder())

    # --- inputs ------------------------------------------------------------------------

    def on_state(self, msg: FixtureState) -> None:
        if list(msg.contact_name) != self.names:
            self.diagnostics.set(ERROR, f'/cell/fixture/state for contacts '
                                 f'{list(msg.contact_name)} does not match the config '
                                 f'{self.names}: ignored')
            return
        try:
            static, stiffness, cg, mu = static_from_fixture_state(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'/cell/fixture/state rejected: {exc}')
            return
        if not (np.all(np.isfinite(stiffness)) and np.all(np.isfinite(cg))
                and np.isfinite(mu)):
            self.diagnostics.set(WARN, '/cell/fixture/state rejected: NaN/inf stiffness, CG '
                                 'or friction')
            return
        self.core.add_state(inputs.stamp_ns(msg.header.stamp),
                            FixtureStateData(static, stiffness, cg, mu))
        if self.diagnostics.level == OK:
            self.diagnostics.set(OK, f'criteria ready ({self.criterion or "config"} form)',
                                 log=False)
        self._publish(self.core.poll())

    def on_motion(self, msg: WorkpieceMotionBatch) -> None:
        try:
            samples = inputs.motion_batch(msg)
        except inputs.InputError as exc:
            self.diagnostics.set(WARN, f'/cell/workpiece/motion_batch rejected: {exc}')
            return
        state = getattr(msg, 'fixture_state_stamp', None)
        stamp = inputs.stamp_ns(state) if state is not None else None
        self._last_input = time.monotonic()
        self.core.add_motion(samples, stamp or None)
        self._publish(self.core.poll())

    def on_tick(self) -> None:
        if self.core is not None and time.monotonic() - self._last_input > self.input_patience:
            self._publish(self.core.poll(flush=True))

    # --- outputs -----------------------------------------------------------------------

    def _publish(self, windows: list[MarginWindow]) -> None:
        for notice in self.core.take_notices():
            self.diagnostics.set(WARN, notice.text)
        for w in windows:
            out = ContactMargins(contact_name=self.names, liftoff=w.liftoff.tolist(),
                                 slip=w.slip.tolist(), status=w.status.tolist(),
                                 stable=w.stable)
            out.header.stamp = ns_to_stamp(w.end)
            out.header.frame_id = FIXTURE_FRAME
            out.window_start = ns_to_stamp(w.start)
            out.liftoff_time = [ns_to_stamp(t) for t in w.liftoff_time]
            out.slip_time = [ns_to_stamp(t) for t in w.slip_time]
            self.pub.publish(out)
            self.published_windows += 1
            self._report(w)

    def _report(self, w: MarginWindow) -> None:
        if w.stable:
            if self.diagnostics.level == ERROR and self.unstable_windows:
                self.diagnostics.set(OK, 'stable again', log=False)
            self._last_unstable = ()
            return
        self.unstable_windows += 1
        # The message names the unstable contacts, the kind and when this set of contacts
        # became unstable, so it changes (and is published and logged) only when the set
        # does; the values of that window are in the key-values (published at 1 Hz).
        unstable = tuple((int(i), int(w.status[i])) for i in np.flatnonzero(w.status))
        now = time.monotonic()
        if self.diagnostics.level == ERROR and (unstable == self._last_unstable
                                                or now - self._last_error < ERROR_INTERVAL):
            if unstable != self._last_unstable:
                self._last_unstable = ()
            return
        self._last_error = now
        values = {}
        for i, kind in unstable:
            t = (w.liftoff_time if kind == LIFTOFF else w.slip_time)[i] * 1e-9
            values[self.names[i]] = (
                f'{KIND[kind]} {w.liftoff[i] * 1e6:.2f} um' if kind == LIFTOFF
                else f'{KIND[kind]} {w.slip[i]:.1f} N') + f' at t = {t:.4f} s'
        if unstable != self._last_unstable:
            self._last_unstable = unstable
            self._since = min((w.liftoff_time if k == LIFTOFF else w.slip_time)[i]
                              for i, k in unstable) * 1e-9
        events = '; '.join(f'{KIND[k]} at {self.names[i]}' for i, k in unstable)
        self.diagnostics.set(ERROR, f'UNSTABLE: {events} (since t = {self._since:.4f} s)',
                             unstable_windows=self.unstable_windows, **values)


main = StabilityNode.main


if __name__ == '__main__':
    main()
