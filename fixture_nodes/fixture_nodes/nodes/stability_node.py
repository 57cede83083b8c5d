"""stability_node: contact margins per window (thesis eq. 3.1, 3.2).

Subscribes ``/cell/workpiece/motion_batch`` and ``/cell/fixture/state`` (latched); publishes
``/cell/contacts/margins`` (fixture_msgs/ContactMargins) for every window of
``window_batches`` motion batches, and an ERROR on ``/diagnostics`` naming the contact, the
kind of instability and the time whenever a window is unstable (a changed set of unstable
contacts at most every 0.1 s; the latest values are in the key-values). The criteria are
:class:`fixture_nodes.model.mechanics.stability.StabilityCriteria` (``criterion``: thesis or
force).
"""

from __future__ import annotations

import time

import numpy as np

from fixture_msgs.msg import ContactMargins, FixtureState, WorkpieceMotionBatch
from fixture_nodes.model.mechanics.stability import CRITERIA, LIFTOFF, SLIP, StabilityCriteria
from fixture_nodes.ros import (
    CellNode,
    declare,
    ERROR,
    LATCHED,
    LOSSLESS,
    OK,
    on_set,
    seconds_to_stamp,
    stamp_to_seconds,
    static_from_fixture_state,
    STREAM,
    WARN,
)

KIND = {LIFTOFF: 'lift-off', SLIP: 'macro-slip'}
ERROR_INTERVAL = 0.1    # [s] shortest time between two different UNSTABLE messages


class StabilityNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('stability_node', 'contact stability', **kwargs)
        self.criterion = declare(self, 'criterion', '',
                                 'thesis (eq. 3.1 as written) or force (actual contact '
                                 'forces); empty: the config value')
        self.window_batches = declare(self, 'window_batches', 1,
                                      'motion batches per evaluated window', low=1, high=10000)
        on_set(self, {
            'criterion': lambda v: None if v in ('', *CRITERIA) else
            f'must be one of {", ".join(CRITERIA)} or empty',
            'window_batches': lambda v: None if isinstance(v, int) and v >= 1 else 'must be >= 1'})
        self.add_on_set_parameters_callback(self._apply)
        self.criteria = None
        self._state_msg = None
        self._window = []
        self.unstable_windows = 0
        self._last_unstable = ()
        self._since = 0.0
        self._last_error = -1e9         # monotonic time of the last UNSTABLE message
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        self.names = [e.name for e in self.config.elements]
        self.pub = self.create_publisher(ContactMargins, '/cell/contacts/margins', STREAM)
        self.create_subscription(FixtureState, '/cell/fixture/state', self.on_state, LATCHED)
        self.create_subscription(WorkpieceMotionBatch, '/cell/workpiece/motion_batch',
                                 self.on_motion, LOSSLESS)
        self.diagnostics.set(OK, 'waiting for /cell/fixture/state')

    def _apply(self, params):
        from rcl_interfaces.msg import SetParametersResult
        for p in params:
            if p.name == 'criterion':
                self.criterion = p.value
                if self._state_msg is not None:
                    self.on_state(self._state_msg)
            elif p.name == 'window_batches':
                self.window_batches = p.value
        return SetParametersResult(successful=True)

    def on_state(self, msg: FixtureState) -> None:
        if list(msg.contact_name) != self.names:
            self.diagnostics.set(ERROR, f'fixture state for contacts {list(msg.contact_name)} '
                                 f'does not match the config {self.names}')
            return
        try:
            static, stiffness, cg, mu = static_from_fixture_state(msg)
        except ValueError as exc:
            self.diagnostics.set(ERROR, f'fixture state refused: {exc}')
            return
        self._state_msg = msg
        criterion = self.criterion or self.config.model.criterion
        self.criteria = StabilityCriteria(self.config.configuration_matrix(cg), static,
                                          stiffness, mu, criterion)
        if self.diagnostics.level != ERROR:
            self.diagnostics.set(OK, f'criteria ready ({criterion} form)', log=False)

    def on_motion(self, msg: WorkpieceMotionBatch) -> None:
        if self.criteria is None:
            self.diagnostics.set(WARN, 'motion batch dropped: no /cell/fixture/state yet')
            return
        q = np.column_stack((msg.dx, msg.dy, msg.dz, msg.rx, msg.ry, msg.rz))
        if q.size == 0 or not np.all(np.isfinite(q)) or not msg.sample_period > 0:
            self.diagnostics.set(WARN, 'motion batch with no samples, NaN or a bad sample '
                                 'period ignored')
            return
        self._window.append((stamp_to_seconds(msg.header.stamp), msg.sample_period, q))
        if len(self._window) < self.window_batches:
            return
        window, self._window = self._window, []
        t0 = window[0][0]
        motion = np.vstack([w[2] for w in window])
        times = np.concatenate([w[0] + w[1] * np.arange(len(w[2])) for w in window])
        margins = self.criteria.evaluate(motion)
        out = ContactMargins(contact_name=self.names, liftoff=margins.liftoff.tolist(),
                             slip=margins.slip.tolist(), status=margins.status.tolist(),
                             stable=margins.stable)
        out.header.stamp = seconds_to_stamp(float(times[-1]))
        out.header.frame_id = 'fixture'
        out.window_start = seconds_to_stamp(t0)
        self.pub.publish(out)
        if margins.stable:
            if self.diagnostics.level == ERROR and self.unstable_windows:
                self.diagnostics.set(OK, 'stable again', log=False)
            self._last_unstable = ()
            return
        self.unstable_windows += 1
        # The message names the unstable contacts, the kind and when this set of contacts
        # became unstable, so it changes (and is published and logged) only when the set
        # does; the values of that window are in the key-values (published at 1 Hz).
        unstable = tuple((int(i), int(margins.status[i])) for i in np.flatnonzero(margins.status))
        now = time.monotonic()
        if self.diagnostics.level == ERROR and (unstable == self._last_unstable
                                                or now - self._last_error < ERROR_INTERVAL):
            # The same set, or one that flickers window by window: the next message (at most
            # every ERROR_INTERVAL) and the 1 Hz status carry it.
            if unstable != self._last_unstable:
                self._last_unstable = ()
            return
        self._last_error = now
        values = {}
        for i, kind in unstable:
            index = margins.liftoff_index[i] if kind == LIFTOFF else margins.slip_index[i]
            values[f'{self.names[i]}'] = (
                f'{KIND[kind]} {margins.liftoff[i] * 1e6:.2f} um' if kind == LIFTOFF
                else f'{KIND[kind]} {margins.slip[i]:.1f} N') + f' at t = {times[index]:.4f} s'
        if unstable != self._last_unstable:
            self._last_unstable = unstable
            self._since = times[min(margins.liftoff_index[i] if k == LIFTOFF
                                    else margins.slip_index[i] for i, k in unstable)]
        events = '; '.join(f'{KIND[k]} at {self.names[i]}' for i, k in unstable)
        self.diagnostics.set(ERROR, f'UNSTABLE: {events} (since t = {self._since:.4f} s)',
                             unstable_windows=self.unstable_windows, **values)

main = StabilityNode.main


if __name__ == '__main__':
    main()
