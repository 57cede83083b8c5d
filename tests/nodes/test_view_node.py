"""view_node in the live suite: the frames of the config on /tf_static, the magnified
predicted pose on /tf at the motion's stamps, and marker arrays at the margins' stamps with
every contact coloured by its margin (red exactly where the window is unstable)."""

import copy

import numpy as np
from numpy.testing import assert_allclose
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from tf2_msgs.msg import TFMessage
from visualization_msgs.msg import MarkerArray

from fixture_nodes.analysis.scene import UNSTABLE_COLOUR
from fixture_nodes.cell.suite import Cell
from fixture_nodes.model.config import load_config
from fixture_nodes.model.frames import workpiece_pose
from fixture_nodes.model.stream.inputs import stamp_ns

from .probe import CH3, Probe, wait, wrench_batches


def test_view_frames_pose_and_markers(ros_context):
    config = load_config(CH3)
    cell = Cell(str(CH3), ('dynamics', 'stability', 'view'), context=ros_context)
    probe = Probe(ros_context)
    tf, tf_static, markers = [], [], []
    n = probe.node
    n.create_subscription(TFMessage, '/tf', tf.append, QoSProfile(depth=1000))
    n.create_subscription(TFMessage, '/tf_static', tf_static.append, QoSProfile(
        depth=1, reliability=ReliabilityPolicy.RELIABLE,
        durability=DurabilityPolicy.TRANSIENT_LOCAL))
    n.create_subscription(MarkerArray, '/cell/markers', markers.append, QoSProfile(depth=1000))
    cell.executor.add_node(n)
    cell.start()
    view = cell.node('view_node')
    try:
        assert wait(lambda: probe.wrench.get_subscription_count() >= 1
                    and view.markers_pub.get_subscription_count() >= 1)
        batches, _ = wrench_batches(config, 12, scale=8.0)      # unstable: 8 x the cut
        for msg in batches[:5]:                                  # no cut first
            for axis in ('force_x', 'force_y', 'force_z'):
                setattr(msg, axis, [0.0] * len(getattr(msg, axis)))
        for msg in batches:
            probe.wrench.publish(msg)
        assert wait(lambda: len(probe.margins) == 12 and len(probe.motion) == 12)
        # Every /tf received too: the counter leaves out the pose at rest sent with /tf_static.
        assert wait(lambda: not view.waiting and not view.held
                    and len(markers) == view.published['markers']
                    and len(markers) >= 3 and len(tf) > view.published['tf'])
        # /tf_static: the sensors and one frame per contact, stamped with data time.
        (static,) = tf_static
        names = {t.child_frame_id for t in static.transforms}
        assert names == {'dynamometer', 'accelerometer',
                         *(f'contact_{e.name}' for e in config.elements)}
        # /tf: the pose of the last sample of each batch, magnified 1000 x.
        cg = np.array([probe.states[0].center_of_mass.x, probe.states[0].center_of_mass.y,
                       probe.states[0].center_of_mass.z])
        poses = {stamp_ns(t.transforms[0].header.stamp): t.transforms[0] for t in tf}
        for motion in probe.motion:
            q = np.column_stack([getattr(motion, f) for f in
                                 ('dx', 'dy', 'dz', 'rx', 'ry', 'rz')])
            end = stamp_ns(motion.header.stamp) + int(round((len(q) - 1)
                                                            * motion.sample_period * 1e9))
            pose = poses[end].transform
            expect = workpiece_pose(q[-1], cg, 1000.0)
            assert_allclose([pose.translation.x, pose.translation.y, pose.translation.z],
                            expect.translation, atol=1e-12)
        # Markers at the stamps of margins windows, peak-hold: an array is drawn with the
        # first window of each marker_period (and the last window once the inputs stop),
        # and a contact is red exactly where it was unstable in some window since the last
        # array; every window is in one array.
        windows = {stamp_ns(m.header.stamp): m for m in probe.margins}
        assert any(not m.stable for m in windows.values())
        assert any(m.stable for m in windows.values())
        arrays = {stamp_ns(a.markers[0].header.stamp): a for a in markers}
        assert len(arrays) == len(markers)              # no window drawn twice
        grid, cells, held, onsets = view.marker_period * 1e9, set(), [], 0
        ordered = sorted(windows.items())
        for k, (t, w) in enumerate(ordered):
            held.append(w)
            first_of_cell = t // grid not in cells
            cells.add(t // grid)
            if not first_of_cell and k < len(ordered) - 1:
                assert t not in arrays, f'window {t} drawn inside its cell'
                continue
            assert t in arrays, f'window {t} (first of its cell or the last) not drawn'
            spheres = [m for m in arrays[t].markers if m.ns == 'contacts']
            worst = np.max([list(h.status) for h in held], axis=0)
            onsets += int(any(s != 0 for h in held[:-1] for s in h.status))
            for sphere, status in zip(spheres, worst, strict=True):
                rgba = (sphere.color.r, sphere.color.g, sphere.color.b, sphere.color.a)
                if status != 0:
                    assert_allclose(rgba, UNSTABLE_COLOUR)
                else:
                    assert not np.allclose(rgba, UNSTABLE_COLOUR)
            held = []
        assert onsets >= 1 and len(arrays) < len(windows)   # windows were held, unstable
    finally:
        cell.stop()
        probe.node.destroy_node()


def test_a_provisional_plan_never_replaces_the_final_one(ros_context):
    from rclpy.parameter import Parameter

    from fixture_msgs.msg import ClampSetpoints
    from fixture_nodes.nodes.view_node import ViewNode
    from fixture_nodes.ros import seconds_to_stamp

    view = ViewNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3))])
    try:
        def plan(pass_index, provisional, t=5.0):
            sp = ClampSetpoints(pass_index=pass_index, provisional=provisional,
                                clamp_name=['C1'], force=[1000.0 + provisional])
            sp.header.stamp = seconds_to_stamp(t)
            return sp

        final, first = plan(2, False), plan(2, True)
        view.on_setpoints(first)
        assert view.setpoints is first
        view.on_setpoints(final)
        assert view.setpoints is final
        view.on_setpoints(plan(2, True))           # late: the same pass and stamp
        assert view.setpoints is final
        later = plan(3, True, 6.0)                 # the next pass's first plan
        view.on_setpoints(later)
        assert view.setpoints is later
    finally:
        view.destroy_node()


def test_windows_that_come_seconds_after_their_motion_are_drawn_with_it(ros_context):
    """A fast replay: the motion of seconds of data is in before the stability node's first
    margins; each array still shows the motion at its window's end, never the part at rest
    (the motion was once kept for 4 s after the newest batch and the rest drawn at rest)."""
    from rclpy.parameter import Parameter

    from fixture_msgs.msg import ContactMargins, WorkpieceMotionBatch
    from fixture_nodes.model.mechanics import FixtureModel
    from fixture_nodes.nodes.view_node import ViewNode
    from fixture_nodes.ros import fixture_state_msg, float_array, ns_to_stamp

    config = load_config(CH3)
    view = ViewNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3))])
    drawn = []
    # As rclpy's publish, which serialises the message: the view draws into one array.
    view.markers_pub = type('Pub', (), {
        'publish': staticmethod(lambda m: drawn.append(copy.deepcopy(m)))})()
    try:
        t0, period, n, batches = 10**11, 1e-4, 100, 800     # 8 s of data, 10 ms batches
        view.on_state(fixture_state_msg(FixtureModel(config), ns_to_stamp(t0)))
        for k in range(batches):
            msg = WorkpieceMotionBatch(sample_period=period)
            msg.header.stamp = ns_to_stamp(t0 + k * n * 100_000)
            ramp = (k * n + np.arange(n)) * 1e-9        # dx grows by 1 nm per sample
            msg.dx = float_array(ramp)
            msg.dy = msg.dz = msg.rx = msg.ry = msg.rz = float_array(np.zeros(n))
            view.on_motion(msg)
        names = [e.name for e in config.elements]
        for k in range(batches):                        # then the margins, in order
            m = ContactMargins(contact_name=names, liftoff=[-1e-6] * len(names),
                               slip=[-1.0] * len(names), status=[0] * len(names),
                               stable=True)
            m.header.stamp = ns_to_stamp(t0 + (k * n + n - 1) * 100_000)
            view.on_margins(m)
        assert not view.waiting and len(drawn) == int(batches * n * period / 0.05)
        # Kept: only the motion of the windows held for the next array.
        assert len(view.motion) <= round(view.marker_period / (n * period)) + 1
        # Each array's tool/contacts are drawn at the stamp's motion: the contact force
        # arrows differ from the part at rest (dx grows along the stream).
        arrows = [[np.array([p.x, p.y, p.z]) for p in m.points]
                  for a in drawn for m in a.markers if m.ns == 'contact_forces' and m.id == 0]
        lengths = [np.linalg.norm(a[1] - a[0]) for a in arrows]
        assert len(set(np.round(lengths, 12))) == len(lengths)
    finally:
        view.destroy_node()
