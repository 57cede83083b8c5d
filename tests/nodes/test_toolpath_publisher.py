"""toolpath_publisher: the latched ToolPath of an NC program, for a live cell; refused
programs publish nothing."""

import threading
import time

from diagnostic_msgs.msg import DiagnosticStatus
import numpy as np
from numpy.testing import assert_allclose
import pytest
import rclpy
from rclpy.executors import SingleThreadedExecutor
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from fixture_msgs.msg import ToolPath as ToolPathMsg
from fixture_nodes.model.config import load_config
from fixture_nodes.model.machining import geometry as geo
from fixture_nodes.model.machining import toolpath as tp
from fixture_nodes.nodes.geometry_node import GeometryNode
from fixture_nodes.nodes.toolpath_publisher import main, ToolPathPublisher
from fixture_nodes.ros import CellNode, toolpath_from_msg

import conftest
from conftest import CONFIG_DIR

CH6 = CONFIG_DIR / 'deng2006_ch6_layout1.yaml'
CH3 = CONFIG_DIR / 'deng2006_ch3.yaml'
PROGRAMS = CONFIG_DIR / 'programs'
TOOLS = PROGRAMS / 'tools.yaml'
LATE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                  durability=DurabilityPolicy.TRANSIENT_LOCAL)
SHORT = """G21 G90 G94
T1 M6
S2500 M3
G0 X150 Y167.7 Z5
Z-5
G1 Y-167.7 F6000
G0 Z5
G0 X137.3 Y167.7
Z-5
G1 Y-167.7
G0 Z5
M30
"""


def wait(predicate, timeout=30.0):
    return conftest.wait(predicate, timeout, period=0.02)


class Spin:
    """Nodes on one executor thread, and a late-joining listener of /cell/tool/path."""

    def __init__(self, context, *nodes):
        self.listener = rclpy.create_node('listener', context=context)
        self.paths = []
        self.listener.create_subscription(ToolPathMsg, '/cell/tool/path', self.paths.append,
                                          LATE)
        self.executor = SingleThreadedExecutor(context=context)
        self.nodes = nodes
        for n in (*nodes, self.listener):
            self.executor.add_node(n)
        self.thread = threading.Thread(target=self.executor.spin, daemon=True)
        self.thread.start()

    def close(self):
        self.executor.shutdown()
        self.thread.join(timeout=5)
        for n in (*self.nodes, self.listener):
            n.destroy_node()


def publisher(context, program, config=CH6, **extra):
    params = [Parameter('fixture_config', value=str(config)),
              Parameter('program', value=str(program)), Parameter('tools', value=str(TOOLS))]
    params += [Parameter(k, value=v) for k, v in extra.items()]
    return ToolPathPublisher(context=context, parameter_overrides=params)


def test_publishes_the_latched_path_of_the_ch6_slot_program(ros_context):
    assert issubclass(ToolPathPublisher, CellNode) and main == ToolPathPublisher.main
    node = publisher(ros_context, PROGRAMS / 'deng2006_ch6_slot.nc')
    assert node.diagnostics.level == DiagnosticStatus.OK, node.diagnostics.message
    assert node.diagnostics.message.startswith('published deng2006_ch6_slot: 480 waypoints, '
                                               '120 passes')
    spin = Spin(ros_context, node)          # the listener joins after the publication
    try:
        assert wait(lambda: spin.paths)
        msg = spin.paths[-1]
        assert msg.header.frame_id == 'fixture'
        path = toolpath_from_msg(msg)
        cfg = load_config(CH6)
        reference = tp.slot_milling(cfg, 0.0, 0.040, 0.005, width=0.19935, stepover=0.0127)
        assert_allclose(path.points, reference.points, atol=1e-12)
        assert np.array_equal(path.cutting, reference.cutting)
        assert np.array_equal(path.pass_index, reference.pass_index)
        assert path.tool == cfg.operation.tool
        assert node.diagnostics.values['work_offset'] == ('[0, 0, 0.04] m (config '
                                                          'operation.work_offset)')
    finally:
        spin.close()


def test_geometry_node_cuts_the_published_program(ros_context, tmp_path):
    prog = tmp_path / 'two.nc'
    prog.write_text(SHORT)
    node = publisher(ros_context, prog, config=CH3)
    geometry = GeometryNode(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3)),
        Parameter('cache_dir', value=str(tmp_path / 'cache')),
        Parameter('mesh_period', value=0.0)])
    spin = Spin(ros_context, node, geometry)
    try:
        assert wait(lambda: geometry.schedule is not None, 60.0)
        ch3 = load_config(CH3)
        expected = geo.build_schedule(ch3, tp.step_milling(ch3, 0.0254, 0.005, 0.0127, 0.005))
        assert geometry.schedule.mass[-1] == pytest.approx(expected.mass[-1], rel=1e-9)
        assert int(geometry.schedule.pass_index.max()) == 2
    finally:
        spin.close()


def test_a_refused_program_publishes_nothing_and_says_why(ros_context, tmp_path):
    bad = tmp_path / 'bad.nc'
    bad.write_text(SHORT.replace('G1 Y-167.7 F6000', 'G1 Y-167.7'))
    node = publisher(ros_context, bad, config=CH3)
    assert node.diagnostics.level == DiagnosticStatus.ERROR
    assert node.diagnostics.message == (
        'program refused, nothing published: bad.nc, line 6 "G1 Y-167.7": feed move without '
        'a feed rate: give F (units per minute, G94) on this line or before')
    spin = Spin(ros_context, node)
    try:
        assert wait(lambda: spin.listener.count_publishers('/cell/tool/path') == 1)
        time.sleep(0.5)
        assert spin.paths == [] and node.published is None
    finally:
        spin.close()


def test_setting_the_program_reads_it_first(ros_context, tmp_path):
    good = tmp_path / 'two.nc'
    good.write_text(SHORT)
    node = publisher(ros_context, PROGRAMS / 'deng2006_ch3_step.nc', config=CH3)
    spin = Spin(ros_context, node)
    try:
        assert wait(lambda: spin.paths)
        assert spin.paths[-1].operation_id == 'deng2006_ch3_step'
        bad = tmp_path / 'bad.nc'
        bad.write_text(SHORT.replace('T1 M6', 'T9 M6'))
        result = node.set_parameters([Parameter('program', value=str(bad))])[0]
        assert not result.successful
        assert 'bad.nc, line 2 "T9 M6": unknown tool T9' in result.reason
        assert node.get_parameter('program').value == str(PROGRAMS / 'deng2006_ch3_step.nc')
        assert node.diagnostics.level == DiagnosticStatus.WARN
        assert node.diagnostics.message.endswith('still publishing deng2006_ch3_step')
        assert node.set_parameters_atomically([
            Parameter('program', value=str(good)),
            Parameter('work_offset', value=[0.0, 0.0, 0.149])]).successful
        assert wait(lambda: spin.paths[-1].operation_id == 'two')
        assert len(spin.paths) == 2                       # read once, with both values
        path = toolpath_from_msg(spin.paths[-1])
        assert path.z[0] == pytest.approx(0.154)          # the given offset, not the config's
        assert node.diagnostics.level == DiagnosticStatus.OK
        assert node.published.passes == 2
    finally:
        spin.close()


def test_without_config_or_program_it_stays_up_and_says_why(ros_context):
    node = ToolPathPublisher(context=ros_context)
    assert node.diagnostics.level == DiagnosticStatus.ERROR
    assert 'fixture_config' in node.diagnostics.message
    node.destroy_node()
    node = ToolPathPublisher(context=ros_context, parameter_overrides=[
        Parameter('fixture_config', value=str(CH3))])
    assert node.diagnostics.level == DiagnosticStatus.WARN
    assert 'no program' in node.diagnostics.message
    node.destroy_node()
