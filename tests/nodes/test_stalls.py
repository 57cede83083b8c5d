"""When the inputs stop: what waits goes out after ``input_patience`` of wall time without
input, not before, after every pause (the stall timers run from the last input on and are
cancelled once nothing waits: no wake-ups while idle), on both executors."""

import time

import pytest

from fixture_msgs.msg import ContactMargins
from fixture_nodes.cell.suite import Cell
from fixture_nodes.model.config import load_config
from fixture_nodes.ros import LOSSLESS, seconds_to_stamp

from .probe import BATCH, CH3, DT, Probe, T0, wait, wrench_batches

PATIENCE = 0.25         # [s] input_patience of cell_params.yaml
EXECUTORS = pytest.mark.parametrize('executor', ['single', 'events'])


def start(context, nodes, overrides, executor):
    cell = Cell(str(CH3), nodes, context=context, overrides=overrides, executor=executor)
    assert cell.executor_kind == executor
    probe = Probe(context)
    cell.executor.add_node(probe.node)
    cell.start()
    return cell, probe


def burst(probe, batches):
    """Publish ``batches``; the monotonic time [s] after the last."""
    for msg in batches:
        probe.wrench.publish(msg)
    return time.monotonic()


def shifted(config, n, k0):
    """``n`` wrench batches from batch index ``k0`` on (continuing the stream)."""
    batches, _ = wrench_batches(config, k0 + n)
    return batches[k0:]


def taken(probe, dyn, config, n, k0=0):
    """Publish wrench batches ``k0`` .. ``k0 + n`` and wait until dynamics_node has taken
    them all; the monotonic time [s] after the last was published."""
    topic = dyn.topics['dynamometer/wrench_batch']
    sent = burst(probe, shifted(config, n, k0))
    assert wait(lambda: dyn.received.get(topic, 0) == k0 + n)
    return sent


@EXECUTORS
def test_the_last_open_window_goes_out_after_the_patience_after_every_pause(ros_context, executor):
    config = load_config(CH3)
    cell, probe = start(ros_context, ('dynamics', 'stability'),
                        {'stability': {'window': 0.03}}, executor)
    stab = cell.node('stability_node')
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and stab.pub.get_subscription_count() >= 1)
        # The 30 ms grid of absolute time passes T0 + 20, 50, 80, 110, 140 ms: the first 7
        # batches of 10 ms leave [50, 70) ms open, the next 8 [140, 150).
        for k0, n, expect in ((0, 7, 3), (7, 8, 7)):
            sent = burst(probe, shifted(config, n, k0))
            assert wait(lambda e=expect: len(probe.margins) >= e - 1)
            time.sleep(max(0.0, sent + 0.6 * PATIENCE - time.monotonic()))
            assert len(probe.margins) == expect - 1, 'the open window went out too early'
            assert wait(lambda e=expect: len(probe.margins) == e, timeout=5.0)
            assert time.monotonic() - sent >= PATIENCE
            end = probe.margins[-1].header.stamp
            t_end = T0 + (k0 + n) * BATCH * DT - DT
            assert abs(end.sec + end.nanosec * 1e-9 - t_end) < 1e-6
            # Nothing open: the timer is off until the next motion batch.
            assert wait(lambda: stab._tick.is_canceled(), timeout=2.0)
        # The second burst continued the first: its first window starts at its first sample
        # (the first's open window was closed at its last one).
        assert [m.window_start for m in probe.margins][3] == seconds_to_stamp(
            T0 + 7 * BATCH * DT)
    finally:
        cell.stop()
        probe.node.destroy_node()


@EXECUTORS
def test_exact_batches_waiting_for_a_silent_stream_go_out_after_the_patience(ros_context,
                                                                             executor):
    config = load_config(CH3)
    cell, probe = start(ros_context, ('dynamics',),
                        {'dynamics': {'exact': True, 'expected_inputs': ['clamp_state']}},
                        executor)
    dyn = cell.node('dynamics_node')
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and dyn.motion_pub.get_subscription_count() >= 1)
        for k0 in (0, 5):
            sent = taken(probe, dyn, config, 5, k0)
            time.sleep(max(0.0, sent + 0.6 * PATIENCE - time.monotonic()))
            assert len(probe.motion) == k0, 'batches went out before the patience'
            assert wait(lambda k=k0: len(probe.motion) == k + 5, timeout=5.0)
            assert time.monotonic() - sent >= PATIENCE
            assert wait(lambda: dyn._tick.is_canceled(), timeout=2.0)
    finally:
        cell.stop()
        probe.node.destroy_node()


def test_exact_batches_wait_while_a_replay_holds_their_inputs_back(ros_context):
    """A fast replay's player that holds the inputs back (the nodes behind it are busy)
    calls ``inputs_held``: batches waiting for a state stream do not go out however long
    the hold lasts (they went after ``input_patience``, so a replay's outputs depended on
    the machine's load), and go out a patience after the hold ends."""
    config = load_config(CH3)
    cell, probe = start(ros_context, ('dynamics',),
                        {'dynamics': {'exact': True, 'expected_inputs': ['clamp_state']}},
                        'events')
    dyn = cell.node('dynamics_node')
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and dyn.motion_pub.get_subscription_count() >= 1)
        taken(probe, dyn, config, 5)
        held = time.monotonic()
        while time.monotonic() - held < 3 * PATIENCE:      # the player holds
            dyn.inputs_held()
            time.sleep(0.005)
        assert probe.motion == [], 'batches went out while their inputs were held'
        released = time.monotonic()
        assert wait(lambda: len(probe.motion) == 5, timeout=5.0)
        assert time.monotonic() - released >= PATIENCE
    finally:
        cell.stop()
        probe.node.destroy_node()


@EXECUTORS
def test_exact_batches_go_at_once_when_a_replay_says_the_inputs_ended(ros_context,
                                                                      executor):
    """A replay that has played its bag and seen every message taken calls
    ``inputs_ended`` in the executor's thread: the batches waiting for a state stream go
    then, not after ``input_patience`` (a minute here), and the stability node's open
    window after them."""
    config = load_config(CH3)
    cell, probe = start(ros_context, ('dynamics', 'stability'),
                        {'dynamics': {'exact': True, 'expected_inputs': ['clamp_state'],
                                      'input_patience': 60.0},
                         'stability': {'window': 0.03, 'input_patience': 60.0}},
                        executor)
    dyn, stab = cell.node('dynamics_node'), cell.node('stability_node')
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and stab.pub.get_subscription_count() >= 1)
        taken(probe, dyn, config, 7)
        time.sleep(0.1)
        assert probe.motion == []
        cell.executor.create_task(dyn.inputs_ended)
        assert wait(lambda: len(probe.motion) == 7 and stab.received_motion == 7)
        cell.executor.create_task(stab.inputs_ended)
        # The 30 ms grid leaves [50, 70) ms open after 7 batches of 10 ms: three windows.
        assert wait(lambda: len(probe.margins) == 3)
    finally:
        cell.stop()
        probe.node.destroy_node()


@EXECUTORS
def test_margins_without_their_motion_are_let_go_after_the_patience(ros_context, executor):
    config = load_config(CH3)
    cell, probe = start(ros_context, ('view',), {}, executor)
    view = cell.node('view_node')
    pub = probe.node.create_publisher(ContactMargins, '/cell/contacts/margins', LOSSLESS)
    try:
        assert wait(lambda: pub.get_subscription_count() >= 1)
        names = [e.name for e in config.elements]
        for k in range(2):
            msg = ContactMargins(contact_name=names, liftoff=[-1e-6] * len(names),
                                 slip=[-1.0] * len(names), status=[0] * len(names),
                                 stable=True)
            msg.header.stamp = seconds_to_stamp(T0 + k)
            pub.publish(msg)
            sent = time.monotonic()
            assert wait(lambda: len(view.waiting) == 1)
            time.sleep(max(0.0, sent + 0.6 * PATIENCE - time.monotonic()))
            assert len(view.waiting) == 1
            assert wait(lambda: not view.waiting, timeout=5.0)
            assert time.monotonic() - sent >= PATIENCE
            assert wait(lambda: view._tick.is_canceled(), timeout=2.0)
    finally:
        cell.stop()
        probe.node.destroy_node()


@EXECUTORS
def test_live_batches_go_out_when_the_wrench_stops_while_positions_still_flow(ros_context,
                                                                              executor):
    """Live (not exact): the pause that counts is the wrench stream's. Batches waiting for a
    silent clamp-state stream go out one reorder window after the last wrench batch, also
    while tool positions keep coming (they must not hold the timer back)."""
    from geometry_msgs.msg import PointStamped

    from fixture_msgs.msg import ClampState
    config = load_config(CH3)
    cell, probe = start(ros_context, ('dynamics',), {}, executor)
    dyn = cell.node('dynamics_node')
    positions = probe.node.create_publisher(PointStamped, '/cell/tool/position', LOSSLESS)
    try:
        assert not dyn.exact
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and positions.get_subscription_count() >= 1
                    and probe.clamps.get_subscription_count() >= 1
                    and dyn.motion_pub.get_subscription_count() >= 1)
        clamp = ClampState(name=['C1', 'C2'], force=[9000.0, 8000.0])
        clamp.header.stamp = seconds_to_stamp(T0 - 0.1)       # seen, never past the batches
        probe.clamps.publish(clamp)
        topic = dyn.topics['clamps/state']
        assert wait(lambda: dyn.received.get(topic, 0) == 1)
        sent = burst(probe, shifted(config, 5, 0))
        point = config.operation.machining_point
        k, out = 0, None
        while time.monotonic() < sent + 1.0:            # positions at 100 Hz throughout
            msg = PointStamped()
            msg.header.frame_id = 'fixture'
            msg.header.stamp = seconds_to_stamp(T0 + 0.01 * k)
            msg.point.x, msg.point.y, msg.point.z = (float(v) for v in point)
            positions.publish(msg)
            k += 1
            if out is None and len(probe.motion) == 5:
                out = time.monotonic() - sent
            time.sleep(0.01)
        assert out is not None, f'{len(probe.motion)} of 5 batches out while positions flow'
        assert out < 0.6
    finally:
        cell.stop()
        probe.node.destroy_node()
