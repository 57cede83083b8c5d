"""clamp_planner_node over rclpy: the RecommendClamps service; setpoints for the next pass
published while the tool is still on the current one, cutting coefficients fitted to the
forces measured on the pass cut and used for the next pass, and a pass planned on
recorded forces."""

import copy
import dataclasses
import threading
import time

from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import HistoryPolicy, qos_profile_services_default

from fixture_msgs.msg import ClampSetpoints, CuttingCoefficients, WrenchBatch
from fixture_msgs.srv import RecommendClamps
from fixture_nodes.bag.io import read_recorded_force as read_recorded
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.milling import CuttingCoefficients as Coefficients
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition
from fixture_nodes.model.machining.toolpath import step_milling
from fixture_nodes.nodes.clamp_planner_node import ClampPlannerNode
from fixture_nodes.ros import LATCHED, seconds_to_stamp, STREAM, toolpath_to_msg

from conftest import wait
from lightcut import BATCH, library_plan, RATE, TRUTH, write_wrench_bag

# The node's default margins (from the criterion study, docs/studies.md); the library's
# reference plans use the same.
MARGINS = {'liftoff_margin': 6.0e-6, 'slip_margin': 12.0}
# The light Ch. 3 config neglects damping (as the thesis); the plans here are with 4 %
# (as library_plan), which the light cut needs to be stable within the clamps' ranges.
DAMPING = Parameter('damping_ratio', value=0.04)


@pytest.fixture
def service(ros_context, light_config):
    node = ClampPlannerNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(light_config)), DAMPING])
    client_node = rclpy.create_node('client', context=ros_context)
    # A client with many calls in flight keeps all replies (docs/reliability.md): with the
    # default depth of 10 the client's own history can drop replies it has not taken yet
    # (45 of 50 arrived once, at load 8; not reproduced at load 3).
    client = client_node.create_client(RecommendClamps, '/cell/clamps/recommend',
                                       qos_profile=KEEP_ALL_SERVICE)
    executor = MultiThreadedExecutor(num_threads=2, context=ros_context)
    executor.add_node(node)
    executor.add_node(client_node)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    assert client.wait_for_service(timeout_sec=20)
    yield client, light_config
    executor.shutdown()
    thread.join(timeout=5)
    node.destroy_node()
    client_node.destroy_node()


KEEP_ALL_SERVICE = copy.copy(qos_profile_services_default)
KEEP_ALL_SERVICE.history = HistoryPolicy.KEEP_ALL


def call(client, **fields):
    future = client.call_async(RecommendClamps.Request(**fields))
    deadline = time.monotonic() + 120
    while not future.done() and time.monotonic() < deadline:
        time.sleep(0.01)
    assert future.done(), 'no response'
    return future.result()


def test_service_returns_the_library_forces(service):
    client, path = service
    response = call(client, pass_index=[1], lower_bound=[1000.0, 1000.0],
                    upper_bound=[10000.0, 10000.0])
    assert response.success, response.message
    (sp,) = response.setpoints
    config = load_config(path)
    load = pass_load(config, MillingCondition.from_operation(config.operation), 1)
    plan = optimize_clamps(ClampProblem(config, load, np.full(2, 1000.0),
                                        np.full(2, 10000.0), damping_ratio=0.04, **MARGINS),
                           'ray')
    assert list(sp.clamp_name) == ['C1', 'C2']
    np.testing.assert_allclose(sp.force, plan.forces, rtol=1e-9)
    assert sp.feasible and sp.liftoff_margin <= 0 and sp.slip_margin <= 0
    assert sp.pass_index == 1


def test_requests_the_planner_cannot_honour(service):
    client, _ = service
    beyond = call(client, pass_index=[1], upper_bound=[20000.0, 10000.0])
    assert not beyond.success and 'above its rated force' in beyond.message
    unknown = call(client, pass_index=[7])
    assert not unknown.success and 'pass 7' in unknown.message
    wrong = call(client, pass_index=[1], lower_bound=[1000.0])
    assert not wrong.success and 'lower_bound has 1 values for 2 clamps' in wrong.message
    impossible = call(client, pass_index=[1], upper_bound=[1500.0, 1500.0])
    assert not impossible.success and 'no stable forces' in impossible.message
    assert not impossible.setpoints


def test_a_long_search_does_not_block_a_single_threaded_executor(ros_context, light_config):
    from diagnostic_msgs.msg import DiagnosticArray
    from rclpy.executors import SingleThreadedExecutor
    # Zero margins: with the default ones the light cut's stable corner is small enough
    # that the swarm (30 particles) can miss it; this test is about the executor.
    node = ClampPlannerNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(light_config)), Parameter('method', value='pso'),
        Parameter('liftoff_margin', value=0.0), Parameter('slip_margin', value=0.0), DAMPING])
    peer = rclpy.create_node('peer', context=ros_context)
    seen = []
    peer.create_subscription(DiagnosticArray, '/diagnostics', lambda m: seen.append(
        (time.monotonic(), [s.name for s in m.status])), 10)
    client = peer.create_client(RecommendClamps, '/cell/clamps/recommend')
    executor = SingleThreadedExecutor(context=ros_context)   # as in the Cell
    executor.add_node(node)
    executor.add_node(peer)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        assert client.wait_for_service(timeout_sec=20)
        t0 = time.monotonic()
        # Pass 1 sixteen times (sixteen searches), so that the request takes seconds
        # however fast the machine is (three took 1.9 s once an evaluation cost 0.8 ms, six
        # 1.3 s at 0.3 ms).
        response = call(client, pass_index=[1] * 16, lower_bound=[1000.0, 1000.0],
                        upper_bound=[10000.0, 10000.0])
        t1 = time.monotonic()
        assert response.success, response.message
        assert len(response.setpoints) == 16
        # The PSO searches take seconds; the planner's 1 Hz diagnostics went on meanwhile.
        during = [t for t, names in seen if t0 < t < t1 and any('clamp planning' in n
                                                                 for n in names)]
        assert t1 - t0 > 2.0 and len(during) >= int(t1 - t0) - 1
    finally:
        executor.shutdown()
        thread.join(timeout=5)
        node.destroy_node()
        peer.destroy_node()


def _start(ros_context, parameters):
    node = ClampPlannerNode(context=ros_context, parameter_overrides=[*parameters, DAMPING])
    peer = rclpy.create_node('cell_peer', context=ros_context)
    executor = MultiThreadedExecutor(num_threads=2, context=ros_context)
    executor.add_node(node)
    executor.add_node(peer)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    return node, peer, executor, thread


def _stop(node, peer, executor, thread):
    executor.shutdown()
    thread.join(timeout=5)
    node.destroy_node()
    peer.destroy_node()


def _wait(predicate, timeout=180.0, what=''):
    assert wait(predicate, timeout, period=0.02), f'timed out waiting for {what}'


def final(setpoints, pass_index):
    """The final (not provisional) setpoints of a pass, in order."""
    return [s for s in setpoints if s.pass_index == pass_index and not s.provisional]


def test_setpoints_ahead_and_fitted_coefficients(ros_context, light_config):
    config = load_config(light_config)
    condition = MillingCondition.from_operation(config.operation)
    path = step_milling(config, 3 * 0.0127, 0.005, 0.0127, 0.005)      # passes 1-3
    node, peer, executor, thread = _start(ros_context, [
        Parameter('fixture_config', value=str(light_config))])
    try:
        setpoints, coefficients = [], []
        peer.create_subscription(ClampSetpoints, '/cell/clamps/setpoints', setpoints.append,
                                 LATCHED)
        peer.create_subscription(CuttingCoefficients, '/cell/clamps/cutting_coefficients',
                                 coefficients.append, LATCHED)
        path_pub = peer.create_publisher(type(toolpath_to_msg(path)), '/cell/tool/path',
                                         LATCHED)
        pos_pub = peer.create_publisher(PointStamped, '/cell/tool/position', STREAM)
        wrench_pub = peer.create_publisher(WrenchBatch, '/cell/dynamometer/wrench_batch',
                                           STREAM)
        path_pub.publish(toolpath_to_msg(path))
        _wait(lambda: node.tracker is not None, what='the schedule')
        _wait(lambda: coefficients, what='the preset coefficients')
        assert coefficients[-1].source == condition.coefficients.source
        assert not coefficients[-1].passes
        on_pass = []

        def position(p):
            msg = PointStamped()
            msg.header.frame_id = 'fixture'
            msg.point.x, msg.point.y, msg.point.z = (float(v) for v in p)
            pos_pub.publish(msg)
            time.sleep(0.005)

        # The tool moves over pass 1 and plunges (segment 1): pass 2 is planned now.
        for f in np.linspace(0.0, 1.0, 6):
            position(path.points[0] + f * (path.points[1] - path.points[0]))
            on_pass.append(1)
        _wait(lambda: final(setpoints, 2), what='pass 2 setpoints')
        assert set(on_pass) == {1}          # no position of pass 2 was ever sent
        schedule = geo.build_schedule(config, path, increment=1.0)
        early = final(setpoints, 2)[-1]
        firsts = []
        preset_plan = library_plan(config, condition, 2, schedule, **MARGINS,
                                   first_plan=firsts.append)
        np.testing.assert_allclose(early.force, preset_plan.forces, rtol=1e-9)
        assert early.feasible
        # The boundary search's plan went out first, same pass and stamp, and stable; the
        # final plan is never of a larger norm.
        first = [s for s in setpoints if s.pass_index == 2 and s.provisional]
        assert len(first) == 1 and setpoints.index(first[0]) < setpoints.index(early)
        assert first[0].header.stamp == early.header.stamp and first[0].feasible
        np.testing.assert_allclose(first[0].force, firsts[0].forces, rtol=1e-9)
        assert np.linalg.norm(early.force) <= np.linalg.norm(first[0].force) * (1 + 1e-12)
        assert 'first_plan_s' in node.diagnostics.values

        # The cut of pass 1 with forces from other coefficients than the preset, stamped
        # by a clock unrelated to the tooth phase.
        a, b = path.points[1], path.points[2]
        direction = (b - a) / np.linalg.norm(b - a)
        truth = dataclasses.replace(condition, coefficients=TRUTH, feed_direction=direction)
        rng = np.random.default_rng(3)
        t0, n_batches = 1234.5678, 150
        for k in range(n_batches):
            if k % 5 == 0:
                position(a + (0.1 + 0.8 * k / n_batches) * (b - a))
            t = t0 + (k * BATCH + np.arange(BATCH)) / RATE
            force, _ = milling_forces(truth, t - 0.01234)
            force += rng.normal(0.0, 5.0, force.shape)
            msg = WrenchBatch(sample_period=1.0 / RATE, force_x=force[:, 0].tolist(),
                              force_y=force[:, 1].tolist(), force_z=force[:, 2].tolist())
            msg.header.frame_id = config.sensors['dynamometer'].frame_id
            msg.header.stamp = seconds_to_stamp(t[0])
            wrench_pub.publish(msg)
            time.sleep(0.003)
        time.sleep(0.5)
        # The tool retracts (segment 3, still pass 1): fit, publish, re-plan pass 2.
        position(path.points[2] + 0.5 * (path.points[3] - path.points[2]))
        _wait(lambda: any(list(c.passes) == [1] for c in coefficients), what='the fit')
        fit = [c for c in coefficients if list(c.passes) == [1]][-1]
        fitted = np.array([fit.ktc, fit.krc, fit.kac, fit.kte, fit.kre, fit.kae])
        np.testing.assert_allclose(fitted[:3], TRUTH.as_array()[:3], rtol=0.03)
        assert fit.relative_residual < 0.1 and fit.samples > 1000
        _wait(lambda: len(final(setpoints, 2)) >= 2,
              what='pass 2 re-planned with the fitted coefficients')
        late = final(setpoints, 2)[-1]
        fitted_condition = dataclasses.replace(condition, coefficients=Coefficients(*fitted))
        fitted_plan = library_plan(config, fitted_condition, 2, schedule, **MARGINS)
        np.testing.assert_allclose(late.force, fitted_plan.forces, rtol=1e-9)
        # The measured cut is about 20 % softer than the preset: the clamps may hold less.
        assert np.linalg.norm(late.force) < 0.9 * np.linalg.norm(early.force)
    finally:
        _stop(node, peer, executor, thread)


def test_pass_planned_on_recorded_forces(ros_context, light_config, tmp_path):
    config = load_config(light_config)
    condition = MillingCondition.from_operation(config.operation)
    bag = tmp_path / 'recorded'
    write_wrench_bag(bag, config, condition)
    node, peer, executor, thread = _start(ros_context, [
        Parameter('fixture_config', value=str(light_config)),
        Parameter('recorded_bag', value=str(bag)), Parameter('recorded_pass', value=1)])
    try:
        client = peer.create_client(RecommendClamps, '/cell/clamps/recommend')
        assert client.wait_for_service(timeout_sec=20)
        future = client.call_async(RecommendClamps.Request(pass_index=[1]))
        _wait(future.done, what='the service')
        response = future.result()
        assert response.success, response.message
        recorded = library_plan(config, condition, 1, record=read_recorded(bag, config),
                                **MARGINS)
        np.testing.assert_allclose(response.setpoints[0].force, recorded.forces, rtol=1e-9)
        model = library_plan(config, condition, 1, **MARGINS)
        assert np.linalg.norm(recorded.forces) < 0.9 * np.linalg.norm(model.forces)
    finally:
        _stop(node, peer, executor, thread)


def _wait_all(futures, seconds=120.0):
    deadline = time.monotonic() + seconds
    while not all(f.done() for f in futures) and time.monotonic() < deadline:
        time.sleep(0.01)
    return [f.result() for f in futures if f.done()]


def test_fifty_concurrent_requests_get_fifty_replies(service):
    # Pass 7 before any tool path: each request goes through the queue and the worker,
    # which refuses it at once (no search), so 50 take little time. The service used to
    # lose the requests beyond the middleware's default depth of 10.
    client, _ = service
    futures = [client.call_async(RecommendClamps.Request(pass_index=[7])) for _ in range(50)]
    replies = _wait_all(futures)
    assert len(replies) == 50, f'{len(replies)} of 50 answered'
    assert all(not r.success and 'pass 7 needs the tool path' in r.message for r in replies)


def test_a_full_queue_is_an_immediate_busy_reply(ros_context, light_config):
    node = ClampPlannerNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(light_config)),
        Parameter('queue_depth', value=2), DAMPING])
    entered, release = threading.Event(), threading.Event()
    plan = node.plan

    def held(pass_index, lower, upper, stamp=None):
        entered.set()
        assert release.wait(60)
        return plan(pass_index, lower, upper, stamp)
    node.plan = held
    peer = rclpy.create_node('peer', context=ros_context)
    client = peer.create_client(RecommendClamps, '/cell/clamps/recommend')
    executor = MultiThreadedExecutor(num_threads=2, context=ros_context)
    executor.add_node(node)
    executor.add_node(peer)
    thread = threading.Thread(target=executor.spin, daemon=True)
    thread.start()
    try:
        assert client.wait_for_service(timeout_sec=20)
        first = client.call_async(RecommendClamps.Request(pass_index=[7]))
        assert entered.wait(20)                   # the worker holds the first request
        rest = [client.call_async(RecommendClamps.Request(pass_index=[7])) for _ in range(9)]
        # Two wait in the queue; the seven others are answered while the worker is held.
        busy = _wait_all(rest[2:], 60)
        assert len(busy) == 7
        assert all(not r.success and r.message == 'busy: 2 requests queued' for r in busy)
        assert not first.done() and not rest[0].done() and not rest[1].done()
        release.set()
        served = _wait_all([first, *rest[:2]])
        assert len(served) == 3
        assert all('pass 7 needs the tool path' in r.message for r in served)
    finally:
        release.set()
        executor.shutdown()
        thread.join(timeout=5)
        node.destroy_node()
        peer.destroy_node()
