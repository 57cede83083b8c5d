"""clamp_planner_node end to end over rclpy: setpoints for the next pass published while
the tool is still on the current one, cutting coefficients fitted to the forces measured
on the pass cut and used for the next pass, and a pass planned on recorded forces."""

import dataclasses
import threading
import time

from geometry_msgs.msg import PointStamped
import numpy as np
import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.serialization import serialize_message
from rosbags.rosbag2 import StoragePlugin, Writer

from fixture_msgs.msg import ClampSetpoints, CuttingCoefficients, WrenchBatch
from fixture_msgs.srv import RecommendClamps
from fixture_nodes.bag.io import fixture_typestore
from fixture_nodes.bag.io import read_recorded_force as read_recorded
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining.milling import CuttingCoefficients as Coefficients
from fixture_nodes.model.machining.milling import milling_forces, MillingCondition, PRESETS
from fixture_nodes.model.machining.toolpath import step_milling
from fixture_nodes.nodes.clamp_planner_node import ClampPlannerNode
from fixture_nodes.ros import LATCHED, seconds_to_stamp, STREAM, toolpath_to_msg

from conftest import CONFIG_DIR

RATE, BATCH = 10_000.0, 100
# A softer cut than the preset (the light Ch. 3 cut at the preset is near the clamps' limit).
TRUTH = Coefficients(*(PRESETS['al7075_t6_carbide'].as_array()
                       * np.array([0.8, 0.9, 0.8, 1.2, 0.8, 1.5])))


@pytest.fixture
def light_config(tmp_path):
    # The Chapter 3 fixture with a 0.1 mm/tooth cut, which clamps within range can hold.
    text = (CONFIG_DIR / 'deng2006_ch3.yaml').read_text()
    text = text.replace('feed_per_tooth: 6.0e-4', 'feed_per_tooth: 1.0e-4')
    path = tmp_path / 'light.yaml'
    path.write_text(text)
    return path


def _start(ros_context, parameters):
    node = ClampPlannerNode(context=ros_context, parameter_overrides=parameters)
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
    deadline = time.monotonic() + timeout
    while not predicate():
        assert time.monotonic() < deadline, f'timed out waiting for {what}'
        time.sleep(0.02)


def _plan(config, condition, pass_index, schedule=None, record=None):
    lo = np.array([e.force_range[0] for e in config.clamps])
    hi = np.array([e.force_range[1] for e in config.clamps])
    load = pass_load(config, condition, pass_index, schedule if pass_index > 1 else None,
                     record=record)
    return optimize_clamps(ClampProblem(config, load, lo, hi, damping_ratio=0.04), 'ray')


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
        _wait(lambda: any(s.pass_index == 2 for s in setpoints), what='pass 2 setpoints')
        assert set(on_pass) == {1}          # no position of pass 2 was ever sent
        schedule = geo.build_schedule(config, path, increment=1.0)
        early = [s for s in setpoints if s.pass_index == 2][-1]
        preset_plan = _plan(config, condition, 2, schedule)
        np.testing.assert_allclose(early.force, preset_plan.forces, rtol=1e-9)
        assert early.feasible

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
        _wait(lambda: len([s for s in setpoints if s.pass_index == 2]) >= 2,
              what='pass 2 re-planned with the fitted coefficients')
        late = [s for s in setpoints if s.pass_index == 2][-1]
        fitted_condition = dataclasses.replace(condition, coefficients=Coefficients(*fitted))
        fitted_plan = _plan(config, fitted_condition, 2, schedule)
        np.testing.assert_allclose(late.force, fitted_plan.forces, rtol=1e-9)
        # The measured cut is about 20 % softer than the preset: the clamps may hold less.
        assert np.linalg.norm(late.force) < 0.9 * np.linalg.norm(early.force)
    finally:
        _stop(node, peer, executor, thread)


def _write_wrench_bag(bag, config, condition, seconds=0.3):
    store = fixture_typestore()
    n = int(seconds * RATE)
    t = np.arange(n) / RATE
    force, torque = milling_forces(dataclasses.replace(condition, coefficients=TRUTH), t)
    with Writer(bag, version=9, storage_plugin=StoragePlugin.MCAP) as writer:
        conn = writer.add_connection('/cell/dynamometer/wrench_batch',
                                     'fixture_msgs/msg/WrenchBatch', typestore=store)
        for k in range(0, n, BATCH):
            f, g = force[k:k + BATCH], torque[k:k + BATCH]
            msg = WrenchBatch(sample_period=1.0 / RATE, force_x=f[:, 0].tolist(),
                              force_y=f[:, 1].tolist(), force_z=f[:, 2].tolist(),
                              torque_x=g[:, 0].tolist(), torque_y=g[:, 1].tolist(),
                              torque_z=g[:, 2].tolist())
            msg.header.frame_id = config.sensors['dynamometer'].frame_id
            msg.header.stamp = seconds_to_stamp(100.0 + t[k])
            writer.write(conn, int((100.0 + t[k]) * 1e9), serialize_message(msg))


def test_pass_planned_on_recorded_forces(ros_context, light_config, tmp_path):
    config = load_config(light_config)
    condition = MillingCondition.from_operation(config.operation)
    bag = tmp_path / 'recorded'
    _write_wrench_bag(bag, config, condition)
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
        recorded = _plan(config, condition, 1, record=read_recorded(bag, config))
        np.testing.assert_allclose(response.setpoints[0].force, recorded.forces, rtol=1e-9)
        model = _plan(config, condition, 1)
        assert np.linalg.norm(recorded.forces) < 0.9 * np.linalg.norm(model.forces)
    finally:
        _stop(node, peer, executor, thread)


def test_cli_plans_a_pass_on_recorded_forces(light_config, tmp_path, capsys):
    import json

    from fixture_nodes.cli import main
    config = load_config(light_config)
    condition = MillingCondition.from_operation(config.operation)
    bag = tmp_path / 'recorded'
    _write_wrench_bag(bag, config, condition)
    assert main(['clamps', str(light_config), '--passes', 'first', '--method', 'ray',
                 '--damping-ratio', '0.04', '--recorded-bag', str(bag), '--json']) == 0
    (row,) = json.loads(capsys.readouterr().out)['plans']
    assert row['part'].startswith('recorded forces of')
    recorded = _plan(config, condition, 1, record=read_recorded(bag, config))
    np.testing.assert_allclose(list(row['forces_N'].values()), recorded.forces, rtol=1e-9)
