"""stability_node in the live suite: margins over windows of data time; an instability is an
ERROR naming contact and time."""

import time

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose

from fixture_nodes.cell.suite import Cell
from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.ros import seconds_to_stamp

from .probe import CH3, DT, Probe, T0, wait, wrench_batches


def test_instability_is_an_error_naming_contact_and_time(suite):
    cell, probe = suite
    config = load_config(CH3)
    batches, _ = wrench_batches(config, 6, scale=8.0)
    for msg in batches:
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.margins) == 6)
    assert not all(m.stable for m in probe.margins)
    errors = probe.messages(DiagnosticStatus.ERROR)
    assert wait(lambda: any(m.startswith('UNSTABLE: ') for m in
                            probe.messages(DiagnosticStatus.ERROR)))
    text = next(m for m in probe.messages(DiagnosticStatus.ERROR) if m.startswith('UNSTABLE'))
    assert (' at L' in text or ' at C' in text) and '(since t = 1000.' in text
    assert ('lift-off' in text) or ('macro-slip' in text)
    del errors


def test_the_alarm_clears_after_its_hold_of_stable_data(ros_context, tmp_path):
    """The Ch. 3 cut for 60 ms, then no force, with 5 % modal damping (the vibration dies
    out within a few windows): one alarm episode on /diagnostics (an ERROR when it is
    raised and when a contact joins it, never raised twice), cleared by the first window
    alarm_hold (0.5 s) of data time after the last unstable one."""
    damped = tmp_path / 'ch3_damped.yaml'
    damped.write_text(CH3.read_text().replace('damping_ratio: 0.0 ', 'damping_ratio: 0.05 '))
    assert load_config(damped).model.damping_ratio == 0.05
    cell = Cell(str(damped), ('dynamics', 'stability'), context=ros_context)
    probe = Probe(ros_context)
    cell.executor.add_node(probe.node)
    cell.start()
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and cell.node('stability_node').pub.get_subscription_count() >= 1)
        batches, _ = wrench_batches(load_config(damped), 80)
        for msg in batches[6:]:
            msg.force_x = msg.force_y = msg.force_z = [0.0] * len(msg.force_x)
        for msg in batches:
            probe.wrench.publish(msg)
        assert wait(lambda: len(probe.margins) >= 79)
        assert wait(lambda: any(m.startswith('stable again: ') for m in probe.messages()))
    finally:
        cell.stop()
        probe.node.destroy_node()
    ends = [m.header.stamp.sec + m.header.stamp.nanosec * 1e-9 for m in probe.margins]
    unstable = [t for t, m in zip(ends, probe.margins, strict=True) if not m.stable]
    assert unstable and ends[-1] >= unstable[-1] + 0.5
    stab = [s for s in probe.diag if s.name.startswith('stability_node')]
    errors = [s.message for s in stab if s.level == DiagnosticStatus.ERROR]
    clear = next(s for s in stab if s.message.startswith('stable again: '))
    assert errors and all(e.startswith('UNSTABLE: ') for e in errors)
    assert len({e.split(' (since')[1] for e in errors}) == 1      # one episode
    assert clear.message == (f'stable again: {len(unstable)} unstable windows from '
                             f't = {errors[0].split("since t = ")[1][:-1]} to '
                             f'{unstable[-1]:.4f} s')
    assert clear.level == DiagnosticStatus.OK
    assert stab.index(clear) > max(i for i, s in enumerate(stab)
                                   if s.level == DiagnosticStatus.ERROR)


def test_a_warning_never_hides_the_alarm(ros_context):
    """A WARN that replaces the episode's ERROR (a late fixture state, say) gives way to
    it again with the next unstable window; a stable window in the hold leaves the WARN."""
    from rclpy.parameter import Parameter

    from fixture_nodes.model.mechanics.stability import SLIP, STICK
    from fixture_nodes.model.stream import MarginWindow
    from fixture_nodes.nodes.stability_node import StabilityNode

    node = StabilityNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3))])
    n = len(node.names)

    def window(k, kind):
        status = np.full(n, STICK, dtype=np.uint8)
        status[1] = kind
        end = k * 10_000_000
        when = np.full(n, end - 1_000_000, dtype=np.int64)
        return MarginWindow(end - 9_000_000, end, np.zeros(n), np.zeros(n), status, when,
                            when, 100)

    try:
        for k, kind, warn in ((1, SLIP, False), (2, STICK, True), (3, SLIP, False),
                              (4, STICK, True), (5, STICK, False)):
            if warn:
                node.diagnostics.set(DiagnosticStatus.WARN, 'something else')
            w = window(k, kind)
            node._report(w, w.stable)
            level = node.diagnostics.level
            assert level == (DiagnosticStatus.ERROR if kind else DiagnosticStatus.WARN), k
        assert node.diagnostics.message == 'something else'
        node.diagnostics.set(DiagnosticStatus.WARN, 'something else again')
        node._report(window(6, SLIP), False)
        assert node.diagnostics.message == (f'UNSTABLE: macro-slip at {node.names[1]} '
                                            '(since t = 0.0090 s)')
    finally:
        node.destroy_node()


def test_stability_windows_of_data_time_and_the_criterion_parameter(ros_context):
    """window = 30 ms: windows on a grid of 30 ms of data time, whatever the batches, the
    worst values over their samples; an unknown criterion is refused and not applied (the
    node validates first, applies after), a known one applies to the next windows."""
    from rclpy.parameter import Parameter
    config = load_config(CH3)
    cell = Cell(str(CH3), ('dynamics', 'stability'), context=ros_context,
                overrides={'stability': {'window': 0.03}})
    probe = Probe(ros_context)
    cell.executor.add_node(probe.node)
    cell.start()
    try:
        stab = cell.node('stability_node')
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and stab.pub.get_subscription_count() >= 1)
        batches, force = wrench_batches(config, 7)
        for msg in batches:
            probe.wrench.publish(msg)
        model = FixtureModel(config)
        q = model.integrator(DT).step(
            model.generalized_force(force, None, config.operation.machining_point))[0]
        t_ns = np.round((T0 + np.arange(len(q)) * DT) * 1e9).astype(np.int64)
        cell_of = (t_ns + 50_000) // 30_000_000
        complete = [c for c in np.unique(cell_of)
                    if (t_ns[-1] + 150_000) // 30_000_000 > c]   # the last one is open
        assert wait(lambda: len(probe.margins) == len(complete))
        time.sleep(0.1)
        for m, c in zip(probe.margins, complete, strict=True):
            rows = cell_of == c
            lib = model.criteria().evaluate(q[rows])
            assert_allclose(m.liftoff, lib.liftoff, rtol=1e-9)
            assert_allclose(m.slip, lib.slip, rtol=1e-9)
            assert m.window_start == seconds_to_stamp(t_ns[rows][0] * 1e-9)
        result = stab.set_parameters([Parameter('criterion', value='bogus')])[0]
        assert not result.successful and 'bogus' in result.reason
        assert stab.criterion == '' and stab.context.ok()
        assert stab.set_parameters([Parameter('criterion', value='force')])[0].successful
        assert stab.criterion == 'force'
        assert not stab.set_parameters([Parameter('window', value=0.0)])[0].successful
    finally:
        cell.stop()
        probe.node.destroy_node()
