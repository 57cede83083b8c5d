"""dynamics_node in the live suite: motion and margins equal to the library, bad input
rejected with its reason, clamp changes, tool positions, gaps and restarts."""

import time

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose
import pytest
import rclpy

from fixture_msgs.msg import (
    ClampState,
    FixtureState,
)
from fixture_nodes.cell.suite import Cell
from fixture_nodes.model.config import load_config
from fixture_nodes.model.mechanics.system import FixtureModel
from fixture_nodes.ros import LATCHED, seconds_to_stamp

from .probe import BATCH, CH3, DEEP, DEEP_LATCHED, DT, Probe, T0, wait, wrench_batches


def test_motion_and_margins_equal_the_library(suite):
    cell, probe = suite
    config = load_config(CH3)
    batches, force = wrench_batches(config, 12)
    for msg in batches:
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.motion) == 12 and len(probe.margins) == 12)
    q_node = np.vstack([np.column_stack((m.dx, m.dy, m.dz, m.rx, m.ry, m.rz))
                        for m in probe.motion])
    model = FixtureModel(config)
    load = model.generalized_force(force, None, config.operation.machining_point)
    q_lib, _, _ = model.integrator(DT).step(load)
    assert_allclose(q_node, q_lib, rtol=0, atol=1e-12 * np.abs(q_lib).max())
    # Margins of the third window (one batch each) from the library's criteria.
    m = probe.margins[2]
    lib = model.criteria().evaluate(q_lib[2 * BATCH:3 * BATCH])
    assert list(m.contact_name) == [e.name for e in config.elements]
    assert_allclose(m.liftoff, lib.liftoff, rtol=1e-9)
    assert_allclose(m.slip, lib.slip, rtol=1e-9)
    assert list(m.status) == lib.status.tolist()
    assert m.header.stamp.sec == 1000 and m.window_start.nanosec == int(round(0.02 * 1e9))
    # The fixture state is stamped with the data time from which it applies (the first
    # sample), and every motion batch names it.
    assert probe.states[0].header.stamp == batches[0].header.stamp
    assert all(m.fixture_state_stamp == batches[0].header.stamp for m in probe.motion)
    # Stamps and frames of the outputs follow the inputs.
    assert probe.motion[5].header.stamp == batches[5].header.stamp
    assert probe.accel[5].header.frame_id == 'accelerometer'
    assert len(probe.accel[5].accel_x) == BATCH


def _bad_batch(config, case):
    """Batch 1 of the stream, spoilt as ``case`` says."""
    batches, _ = wrench_batches(config, 3, frame='bogus' if case == 'frame' else 'dynamometer')
    bad = batches[1]
    if case == 'nan':
        bad.force_x = [float('nan')] * BATCH
    elif case == 'inf':
        bad.force_z = [float('inf')] + [0.0] * (BATCH - 1)
    elif case == 'backwards':
        bad.header.stamp = seconds_to_stamp(T0 - 0.5)
    elif case == 'repeat':
        bad.header.stamp = seconds_to_stamp(T0)          # batch 0's stamp again
    elif case == 'unequal':
        bad.force_y = bad.force_y[:50]
    elif case == 'torque':
        bad.torque_x, bad.torque_y, bad.torque_z = [0.0] * BATCH, [0.0] * BATCH, [0.0] * 7
    elif case == 'period':
        bad.sample_period = 0.0
    return bad


@pytest.mark.parametrize('case, reason', [
    ('nan', 'force_x: NaN/inf at sample 0'), ('inf', 'force_z: NaN/inf at sample 0'),
    ('backwards', 'were processed: rejected'), ('repeat', 'were processed: rejected'),
    ('unequal', 'force_y: 50 samples, force_x has 100'),
    ('torque', 'torque_z: 7 samples, torque_x has 100'),
    ('period', 'sample_period: 0.0 s is outside the plausible range'),
    ('frame', "undeclared frame 'bogus'")])
def test_bad_batch_is_rejected_with_its_reason_and_the_stream_goes_on(suite, case, reason):
    cell, probe = suite
    config = load_config(CH3)
    batches, force = wrench_batches(config, 3)
    for msg in (batches[0], _bad_batch(config, case), batches[1], batches[2]):
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.motion) == 3)
    time.sleep(0.2)
    assert [m.header.stamp for m in probe.motion] == [b.header.stamp for b in batches]
    warns = ' | '.join(probe.messages(DiagnosticStatus.WARN))
    assert reason in warns and 'rejected' in warns, warns
    assert cell.node('dynamics_node').rejected_samples == BATCH
    # The rejected batch left no trace: the motion is the library's for the good ones.
    model = FixtureModel(config)
    q_lib = model.integrator(DT).step(
        model.generalized_force(force, None, config.operation.machining_point))[0]
    q_node = np.vstack([np.column_stack((m.dx, m.dy, m.dz, m.rx, m.ry, m.rz))
                        for m in probe.motion])
    assert_allclose(q_node, q_lib, rtol=0, atol=1e-12 * np.abs(q_lib).max())
    assert cell.node('dynamics_node').context.ok()


def test_a_clamp_change_applies_from_its_stamp(suite):
    """A clamp state stamped at the first sample, sent before the wrench: the whole stream
    is predicted with the new forces, and the fixture state says so from that stamp."""
    cell, probe = suite
    config = load_config(CH3)
    clamp = ClampState(name=['C1', 'C2'], force=[9000.0, 8000.0])
    clamp.header.stamp = seconds_to_stamp(T0)
    probe.clamps.publish(clamp)
    batches, force = wrench_batches(config, 5)
    for msg in batches:
        probe.wrench.publish(msg)
    assert wait(lambda: len(probe.motion) == 5)
    assert [s.header.stamp for s in probe.states] == [batches[0].header.stamp]
    assert_allclose(probe.states[0].clamp_force, [9000.0, 8000.0])
    first = FixtureModel(config)
    model = FixtureModel(config, clamp_forces=[9000.0, 8000.0], warm_start=first.static)
    assert np.all(np.array(probe.states[0].natural_frequencies) > first.natural_frequencies)
    q_lib = model.integrator(DT).step(
        model.generalized_force(force, None, config.operation.machining_point))[0]
    q_node = np.vstack([np.column_stack((m.dx, m.dy, m.dz, m.rx, m.ry, m.rz))
                        for m in probe.motion])
    assert_allclose(q_node, q_lib, rtol=0, atol=1e-12 * np.abs(q_lib).max())
    probe.clamps.publish(ClampState(name=['C1', 'C9'], force=[1.0, 2.0]))
    assert wait(lambda: any("unknown ['C9']" in m for m in probe.messages()))


def test_machining_point_follows_the_tool_and_the_engagement(ros_context):
    """The wrench's torque arm is about M(t) = tool tip + the engagement offset of the
    increment being cut (eq. 3.9, Fig. 3.5), from the tool positions and the mass
    properties: no operation section needed. Until an engagement is known, M is the tool
    tip, with a WARN saying so."""
    from geometry_msgs.msg import PointStamped, Vector3

    from fixture_msgs.msg import MassProperties
    from fixture_nodes.model.mechanics.system import MassState
    config = load_config(CH3)
    cell = Cell(str(CH3), ('dynamics',), context=ros_context)
    probe = Probe(ros_context)
    positions = probe.node.create_publisher(PointStamped, '/cell/tool/position', DEEP)
    mass_pub = probe.node.create_publisher(MassProperties, '/cell/workpiece/mass_properties',
                                           DEEP_LATCHED)
    cell.executor.add_node(probe.node)
    cell.start()
    try:
        dyn = cell.node('dynamics_node')
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and positions.get_subscription_count() >= 1
                    and mass_pub.get_subscription_count() >= 1
                    and dyn.motion_pub.get_subscription_count() >= 1)
        feed, speed = np.array([1.0, 0.0, 0.0]), 0.2        # along +X
        tip0 = np.array([-0.05, 0.1, 0.14])
        engagement = np.array([0.009, -0.009, 0.0025])     # feed frame

        def tip(t):
            return tip0 + np.outer(speed * (np.asarray(t) - T0), feed)

        for k in range(0, 51):                               # 250 Hz over 0.2 s
            msg = PointStamped()
            t = T0 + 0.004 * k
            msg.header.stamp, msg.header.frame_id = seconds_to_stamp(t), 'fixture'
            msg.point.x, msg.point.y, msg.point.z = (float(v) for v in tip([t])[0])
            positions.publish(msg)
        batches, force = wrench_batches(config, 20)
        for msg in batches[:5]:
            probe.wrench.publish(msg)
        assert wait(lambda: len(probe.motion) == 5)
        assert any('tool tip until the geometry model reports the engagement' in m
                   for m in probe.messages(DiagnosticStatus.WARN))
        state = MassState.initial(config)
        mp = MassProperties(mass=state.mass, inertia=state.inertia.ravel().tolist())
        mp.header.frame_id = 'fixture'
        mp.header.stamp = seconds_to_stamp(T0 + 0.05)
        c = state.center_of_mass
        mp.center_of_mass.x, mp.center_of_mass.y, mp.center_of_mass.z = (float(v) for v in c)
        mp.engagement_offset = Vector3(x=engagement[0], y=engagement[1], z=engagement[2])
        mass_pub.publish(mp)
        mp.header.stamp = seconds_to_stamp(T0 + 0.25)       # the heartbeat beyond the data
        mass_pub.publish(mp)
        for msg in batches[5:]:
            probe.wrench.publish(msg)
        assert wait(lambda: len(probe.motion) == 20)
        assert [m.header.stamp for m in probe.motion] == [b.header.stamp for b in batches]
        t = T0 + np.arange(len(force)) * DT
        a = np.array([0.0, 0.0, 1.0])
        offset = feed * engagement[0] + np.cross(a, feed) * engagement[1] + a * engagement[2]
        m = tip(t)
        m[500:] += offset                                    # from the stamp of the message
        model = FixtureModel(config)
        q_lib = model.integrator(DT).step(model.generalized_force(force, None, m))[0]
        q_node = np.vstack([np.column_stack((m.dx, m.dy, m.dz, m.rx, m.ry, m.rz))
                            for m in probe.motion])
        assert_allclose(q_node, q_lib, rtol=0, atol=1e-9 * np.abs(q_lib).max())
        q_fixed = model.integrator(DT).step(
            model.generalized_force(force, None, config.operation.machining_point))[0]
        assert np.abs(q_fixed - q_lib).max() > 1e-3 * np.abs(q_lib).max()
    finally:
        cell.stop()
        probe.node.destroy_node()




def test_latched_state_reaches_late_joiners(ros_context):
    cell = Cell(str(CH3), ('dynamics',), context=ros_context).start()
    probe = Probe(ros_context)
    cell.executor.add_node(probe.node)
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1)
        probe.wrench.publish(wrench_batches(load_config(CH3), 1)[0][0])
        assert wait(lambda: probe.states)
        late = rclpy.create_node('late', context=ros_context)
        got = []
        late.create_subscription(FixtureState, '/cell/fixture/state', got.append, LATCHED)
        from rclpy.executors import SingleThreadedExecutor
        ex = SingleThreadedExecutor(context=ros_context)
        ex.add_node(late)
        deadline = time.monotonic() + 20
        while not got and time.monotonic() < deadline:
            ex.spin_once(timeout_sec=0.05)
        assert got and len(got[0].natural_frequencies) == 6
        assert got[0].equilibrium_residual < 1e-6
        ex.shutdown()
        late.destroy_node()
    finally:
        cell.stop()
        probe.node.destroy_node()


def test_gaps_are_bridged_or_restart_the_prediction(suite):
    cell, probe = suite
    config = load_config(CH3)
    batches, force = wrench_batches(config, 40)
    dyn = cell.node('dynamics_node')
    # Batches 0-4, then 5-8 are dropped (a 40 ms gap < max_gap = 50 ms: bridged), 9-10,
    # then a 0.21 s gap (> max_gap: the prediction restarts from rest) and 32-33.
    for k in (0, 1, 2, 3, 4, 9, 10, 32, 33):
        probe.wrench.publish(batches[k])
    assert wait(lambda: len(probe.motion) == 9)
    warns = ' | '.join(probe.messages(DiagnosticStatus.WARN))
    assert 'gap of 0.210 s' in warns and 'restarted from rest' in warns
    assert 'gap of 0.040 s' not in warns
    q = [np.column_stack((m.dx, m.dy, m.dz, m.rx, m.ry, m.rz)) for m in probe.motion]
    # After the restart the motion is the response from rest to batches 32-33 alone.
    model = FixtureModel(config)
    load = model.generalized_force(force[3200:3400], None, config.operation.machining_point)
    integ = model.integrator(DT)
    integ.set_system(model.mass_matrix, model.velocity_matrix, model.stiffness_matrix)
    expect = integ.step(load)[0]
    assert_allclose(np.vstack(q[7:9]), expect, atol=1e-12 * np.abs(expect).max())
    assert dyn.core._next == round((T0 + 3400 * DT) * 1e9)


@pytest.mark.parametrize('mass, frame', [(float('nan'), 'fixture'), (-3.0, 'fixture'),
                                         (60.0, 'table')])
def test_bad_mass_properties_are_ignored(suite, mass, frame):
    from fixture_msgs.msg import MassProperties
    cell, probe = suite
    pub = probe.node.create_publisher(MassProperties, '/cell/workpiece/mass_properties',
                                      LATCHED)
    msg = MassProperties(mass=mass)
    msg.header.frame_id = frame
    pub.publish(msg)
    assert wait(lambda: any('mass_properties message 1 rejected' in m
                            for m in probe.messages()))
    assert cell.node('dynamics_node').core.model.mass_state.mass == pytest.approx(72.9)


def test_restarted_dynamics_node_resumes_with_the_next_batch(ros_context):
    config = load_config(CH3)
    batches, force = wrench_batches(config, 6)
    probe = Probe(ros_context)
    cells = []
    try:
        for part in (batches[:3], batches[3:]):
            cell = Cell(str(CH3), ('dynamics',), context=ros_context)
            cells.append(cell)
            cell.executor.add_node(probe.node)
            cell.start()
            dyn = cell.node('dynamics_node')
            assert wait(lambda dyn=dyn: probe.wrench.get_subscription_count() >= 1
                        and dyn.motion_pub.get_subscription_count() >= 1)
            before = len(probe.motion)
            for msg in part:
                probe.wrench.publish(msg)
            assert wait(lambda before=before: len(probe.motion) == before + 3)
            cell.executor.remove_node(probe.node)
            cell.stop()
        assert [m.header.stamp for m in probe.motion] == [b.header.stamp for b in batches]
    finally:
        probe.node.destroy_node()
