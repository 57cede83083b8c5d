"""stability_node in the live suite: margins over windows of batches; an instability is an
ERROR naming contact and time."""

import time

from diagnostic_msgs.msg import DiagnosticStatus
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


def test_stability_window_of_several_batches(ros_context):
    """window_batches = 3: one ContactMargins per three motion batches, the worst values over
    their 300 samples; a window of 0 batches is refused by the on-set validation."""
    from rclpy.parameter import Parameter
    config = load_config(CH3)
    cell = Cell(str(CH3), ('dynamics', 'stability'), context=ros_context,
                overrides={'stability': {'window_batches': 3}})
    probe = Probe(ros_context)
    cell.executor.add_node(probe.node)
    cell.start()
    try:
        stab = cell.node('stability_node')
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and stab.pub.get_subscription_count() >= 1 and stab.criteria is not None)
        batches, force = wrench_batches(config, 7)
        for msg in batches:
            probe.wrench.publish(msg)
        assert wait(lambda: len(probe.motion) == 7 and len(probe.margins) == 2)
        time.sleep(0.2)
        assert len(probe.margins) == 2                 # batch 6 waits for two more
        model = FixtureModel(config)
        q = model.integrator(DT).step(
            model.generalized_force(force, None, config.operation.machining_point))[0]
        for k, m in enumerate(probe.margins):
            lib = model.criteria().evaluate(q[300 * k:300 * (k + 1)])
            assert_allclose(m.liftoff, lib.liftoff, rtol=1e-9)
            assert_allclose(m.slip, lib.slip, rtol=1e-9)
            assert m.window_start == batches[3 * k].header.stamp
            assert m.header.stamp == seconds_to_stamp(T0 + (300 * k + 299) * DT)
        result = stab.set_parameters([Parameter('window_batches', value=0)])[0]
        assert not result.successful and stab.window_batches == 3
    finally:
        cell.stop()
        probe.node.destroy_node()
