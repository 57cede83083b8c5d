"""clamp_planner_node: the RecommendClamps service over rclpy."""

import threading
import time

import numpy as np
import pytest
import rclpy
from rclpy.executors import MultiThreadedExecutor
from rclpy.parameter import Parameter

from fixture_msgs.srv import RecommendClamps
from fixture_nodes.model.clamping import ClampProblem, optimize_clamps, pass_load
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining.milling import MillingCondition
from fixture_nodes.nodes.clamp_planner_node import ClampPlannerNode

from conftest import CONFIG_DIR


@pytest.fixture
def light_config(tmp_path):
    # The Chapter 3 fixture with a 0.1 mm/tooth cut, which clamps within range can hold.
    text = (CONFIG_DIR / 'deng2006_ch3.yaml').read_text()
    text = text.replace('feed_per_tooth: 6.0e-4', 'feed_per_tooth: 1.0e-4')
    path = tmp_path / 'light.yaml'
    path.write_text(text)
    assert load_config(path).operation.feed_per_tooth == 1e-4
    return path


@pytest.fixture
def service(ros_context, light_config):
    node = ClampPlannerNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(light_config))])
    client_node = rclpy.create_node('client', context=ros_context)
    client = client_node.create_client(RecommendClamps, '/cell/clamps/recommend')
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
                                        np.full(2, 10000.0), damping_ratio=0.04), 'ray')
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
    node = ClampPlannerNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(light_config)), Parameter('method', value='pso')])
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
        response = call(client, pass_index=[1], lower_bound=[1000.0, 1000.0],
                        upper_bound=[10000.0, 10000.0])
        t1 = time.monotonic()
        assert response.success, response.message
        # The PSO search takes seconds; the planner's 1 Hz diagnostics went on meanwhile.
        during = [t for t, names in seen if t0 < t < t1 and any('clamp planning' in n
                                                                 for n in names)]
        assert t1 - t0 > 2.0 and len(during) >= int(t1 - t0) - 1
    finally:
        executor.shutdown()
        thread.join(timeout=5)
        node.destroy_node()
        peer.destroy_node()
