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
