"""stability_node: contact margins per window of data time (thesis eq. 3.1, 3.2).

A thin adapter around :class:`fixture_nodes.model.stream.StabilityStream`. Subscribes
``/cell/workpiece/motion_batch`` and ``/cell/fixture/state``; publishes
``/cell/contacts/margins`` (fixture_msgs/ContactMargins) for every ``window`` [s] of data
time (stamp: the window's last sample), each sample checked with the fixture state in force
at its stamp, and an alarm on ``/diagnostics``
(:class:`~fixture_nodes.model.stream.alarm.StabilityAlarm`, in data time): an ERROR naming
the contacts, the kinds of instability and the time, raised by the first unstable window,
published and logged again when a contact or kind joins the episode, and cleared ("stable
again") after ``alarm_hold`` [s] of stable windows; the latest unstable window's values are
in the key-values. ``criterion``: thesis (eq. 3.1 as written) or force (actual contact
forces); empty: the config's.
"""

from __future__ import annotations

import time

from builtin_interfaces.msg import Time
import numpy as np

from fixture_msgs.msg import ContactMargins, FixtureState, WorkpieceMotionBatch
from fixture_nodes.model.mechanics.stability import LIFTOFF, SLIP
from fixture_nodes.model.stream import inputs, MarginWindow, StabilityStream
from fixture_nodes.model.stream.alarm import StabilityAlarm
from fixture_nodes.model.stream.stability import criteria_builder, FixtureStateData
from fixture_nodes.ros import (
    CellNode,
    ERROR,
    FIXTURE_FRAME,
    float_array,
    LOSSLESS,
    OK,
    ParameterSchema,
    STATE,
    static_from_fixture_state,
    STREAM,
    WARN,
)
from fixture_nodes.ros.convert import MessageTemplate

KIND = {LIFTOFF: 'lift-off', SLIP: 'macro-slip'}
# The fields of a ContactMargins written per window (the names and frame are constant).
MARGIN_FIELDS = {'header.stamp': 'time', 'window_start': 'time', 'liftoff': 'float64',
                 'slip': 'float64', 'status': 'uint8', 'stable': 'bool',
                 'liftoff_time': 'time', 'slip_time': 'time'}


class StabilityNode(CellNode):

    def __init__(self, **kwargs):
        super().__init__('stability_node', 'contact stability', **kwargs)
        ParameterSchema.of_module(__file__).install(self)
        self.core: StabilityStream | None = None
        self.unstable_windows = 0
        self.published_windows = 0
        self.received_motion = 0        # motion batches taken (a replay waits for all)
        self.alarm = StabilityAlarm(self.alarm_hold)
        self._alarm_text = ''           # the ERROR of the current alarm episode
        self._last_input = time.monotonic()
        self.config = self.load_fixture_config()
        if self.config is None:
            return
        self.names = [e.name for e in self.config.elements]
        self.state_topic = self.resolve_topic_name('cell/fixture/state')
        self.motion_topic = self.resolve_topic_name('cell/workpiece/motion_batch')
        self.core = StabilityStream(len(self.names), self._builder(), window=self.window,
                                    exact=self.exact, reorder_window=self.reorder_window)
        self.pub = self.create_publisher(ContactMargins, 'cell/contacts/margins', STREAM)
        # One message serialised once; each window's values are written into its bytes
        # (rclpy's serialisation of its 16 nested Times cost more than the window).
        margins = ContactMargins(contact_name=self.names)
        margins.header.frame_id = FIXTURE_FRAME
        margins.liftoff = margins.slip = float_array(np.zeros(len(self.names)))
        margins.status = bytes(len(self.names))
        margins.liftoff_time = [Time() for _ in self.names]
        margins.slip_time = [Time() for _ in self.names]
        self._margins = MessageTemplate(margins, MARGIN_FIELDS)
        self.create_subscription(FixtureState, 'cell/fixture/state', self.on_state, STATE)
        self.create_subscription(WorkpieceMotionBatch, 'cell/workpiece/motion_batch',
                                 self.on_motion, LOSSLESS, view=True)
        # Closes the last open window once the motion stops: runs from the last motion batch
        # on (each resets it) until nothing is open, then it is cancelled.
        self._tick = self.create_timer(max(0.01, self.input_patience / 2), self.on_tick)
        self.diagnostics.refresh = self._values
        self.diagnostics.set(OK, 'waiting for /cell/fixture/state')

    # --- parameters --------------------------------------------------------------------

    def _builder(self):
        return criteria_builder(self.config, self.criterion or self.config.model.criterion)

    def on_parameters_changed(self, names: set[str]) -> None:
        """Post-set (validated by the schema): a new criterion applies from the next
        sample evaluated."""
        if 'criterion' in names and self.core is not None:
            self.core.set_criteria(self._builder())
        if 'alarm_hold' in names:
            self.alarm.hold_ns = round(self.alarm_hold * 1e9)

    # --- inputs ------------------------------------------------------------------------

    def on_state(self, msg: FixtureState) -> None:
        if list(msg.contact_name) != self.names:
            self.diagnostics.set(ERROR, f'{self.state_topic} for contacts '
                                 f'{list(msg.contact_name)} does not match the config '
                                 f'{self.names}: ignored')
            return
        try:
            static, stiffness, cg, mu = static_from_fixture_state(msg)
        except ValueError as exc:
            self.diagnostics.set(WARN, f'{self.state_topic} rejected: {exc}')
            return
        if not (np.all(np.isfinite(stiffness)) and np.all(np.isfinite(cg))
                and np.isfinite(mu)):
            self.diagnostics.set(WARN, f'{self.state_topic} rejected: NaN/inf stiffness, CG '
                                 'or friction')
            return
        self.core.add_state(inputs.stamp_ns(msg.header.stamp),
                            FixtureStateData(static, stiffness, cg, mu))
        if self.diagnostics.level == OK:
            self.diagnostics.set(OK, f'criteria ready ({self.criterion or "config"} form)',
                                 log=False)
        self._publish(self.core.poll())

    def on_motion(self, msg: WorkpieceMotionBatch) -> None:
        self.received_motion += 1
        try:
            samples = inputs.motion_batch(msg)
        except inputs.InputError as exc:
            self.diagnostics.set(WARN, f'{self.motion_topic} rejected: {exc}')
            return
        state = getattr(msg, 'fixture_state_stamp', None)
        stamp = inputs.stamp_ns(state) if state is not None else None
        self._last_input = time.monotonic()
        self.core.add_motion(samples, stamp or None)
        self._publish(self.core.poll())
        if not self.core.idle:          # only an open window or a waiting batch needs it
            self._tick.reset()

    def on_tick(self) -> None:
        if self.core is None or self.core.idle:
            self._tick.cancel()         # until the next motion batch
            return
        if time.monotonic() - self._last_input > self.input_patience:
            self._publish(self.core.poll(flush=True))

    def inputs_ended(self) -> None:
        """No more motion will come (a replay's dynamics node has published all of it and
        this node has taken it): the window still open goes now, as after
        ``input_patience`` without input (run it in the node's executor thread)."""
        if self.core is not None and not self.core.idle:
            self._publish(self.core.poll(flush=True))

    # --- outputs -----------------------------------------------------------------------

    def _publish(self, windows: list[MarginWindow]) -> None:
        for notice in self.core.take_notices():
            self.diagnostics.set(WARN, notice.text)
        fill = self._margins.fill
        for w in windows:
            stable = w.stable
            self.pub.publish(fill(header__stamp=w.end, window_start=w.start,
                                  liftoff=w.liftoff, slip=w.slip, status=w.status,
                                  stable=stable, liftoff_time=w.liftoff_time,
                                  slip_time=w.slip_time))
            self.published_windows += 1
            self._report(w, stable)

    def _report(self, w: MarginWindow, stable: bool) -> None:
        if not stable:
            self.unstable_windows += 1
        change = self.alarm.update(w)
        if change is None:
            # An episode's ERROR that another status (a WARN) replaced comes back with its
            # next unstable window: a warning never hides an instability.
            if not stable and self.diagnostics.level != ERROR:
                self.diagnostics.set(ERROR, self._alarm_text)
            return
        since = change.since * 1e-9
        if change.kind == 'cleared':
            for name in self.names:             # the last episode's values
                self.diagnostics.values.pop(name, None)
            self.diagnostics.set(OK, f'stable again: {change.windows} unstable windows from '
                                 f't = {since:.4f} s to {change.last * 1e-9:.4f} s')
            return
        events = '; '.join(f'{KIND[k]} at {self.names[i]}' for i, k in change.unstable)
        self._alarm_text = f'UNSTABLE: {events} (since t = {since:.4f} s)'
        self.diagnostics.set(ERROR, self._alarm_text)

    def _values(self) -> dict[str, str]:
        """The key-values, formatted when they are published: the unstable windows so far
        and, while an episode lasts, the values of its latest unstable window."""
        values = {'unstable_windows': str(self.unstable_windows)}
        w = self.alarm.latest
        if not self.alarm.active or w is None:
            return values
        for i, kind in enumerate(w.status.tolist()):
            if kind == LIFTOFF:
                values[self.names[i]] = (f'{KIND[kind]} {w.liftoff[i] * 1e6:.2f} um at '
                                         f't = {w.liftoff_time[i] * 1e-9:.4f} s')
            elif kind:
                values[self.names[i]] = (f'{KIND[kind]} {w.slip[i]:.1f} N at '
                                         f't = {w.slip_time[i] * 1e-9:.4f} s')
        return values


main = StabilityNode.main


if __name__ == '__main__':
    main()
