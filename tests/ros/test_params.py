"""Parameters come from one schema per node: the generated files agree with the schemas,
every node declares exactly its schema, a refused set changes nothing, a read-only
parameter cannot be set, an accepted one takes effect."""

import importlib

import pytest
from rclpy.parameter import Parameter

from fixture_nodes.ros import params as schema_module
from fixture_nodes.ros.params import ParameterSchema, ParameterSpec

from conftest import ROOT

NODES = [('geometry_node', 'GeometryNode'), ('dynamics_node', 'DynamicsNode'),
         ('stability_node', 'StabilityNode'), ('accel_monitor_node', 'AccelMonitorNode'),
         ('clamp_planner_node', 'ClampPlannerNode'), ('view_node', 'ViewNode'),
         ('toolpath_publisher', 'ToolPathPublisher')]
COMMON = {'fixture_config', 'use_sim_time', 'start_type_description_service'}


def test_generated_files_agree_with_the_schemas():
    params = ROOT / 'fixture_nodes' / 'config' / 'cell_params.yaml'
    assert params.read_text() == schema_module.cell_params_text(), \
        'cell_params.yaml differs from the schemas: run `make params`'
    docs = (ROOT / 'docs' / 'nodes.md').read_text()
    assert schema_module.docs_tables(docs) == docs, \
        'the parameter tables of docs/nodes.md differ from the schemas: run `make params`'


def test_cell_params_file_reads_as_the_schemas_defaults():
    import yaml
    data = yaml.safe_load((ROOT / 'fixture_nodes' / 'config' / 'cell_params.yaml').read_text())
    for schema in schema_module.schemas():
        section = data[f'/**/{schema.node_name}']['ros__parameters']
        for name, spec in schema.specs.items():
            if spec.default == []:
                assert name not in section
                continue
            assert section[name] == spec.default and type(section[name]) is type(spec.default)


@pytest.mark.parametrize('module, cls', NODES)
def test_node_declares_exactly_its_schema(ros_context, module, cls):
    node_cls = getattr(importlib.import_module(f'fixture_nodes.nodes.{module}'), cls)
    node = node_cls(context=ros_context)
    try:
        schema = ParameterSchema.of_module(importlib.import_module(
            f'fixture_nodes.nodes.{module}').__file__)
        declared = set(node.list_parameters([], 0).names)
        assert declared - COMMON == set(schema.specs)
        for name, spec in schema.specs.items():
            descriptor = node.describe_parameter(name)
            assert descriptor.read_only == spec.read_only
            assert descriptor.description == spec.description
            if spec.default == []:      # rclpy cannot type an empty list: "not set"
                assert getattr(node, name) == []
                continue
            value = node.get_parameter(name).value
            assert (list(value) if spec.type.endswith('_array') else value) == spec.default
    finally:
        node.destroy_node()


def test_refused_and_read_only_sets_change_nothing(ros_context):
    from fixture_nodes.nodes.geometry_node import GeometryNode
    node = GeometryNode(context=ros_context)
    try:
        result = node.set_parameters([Parameter('max_distance', value=-1.0)])[0]
        assert not result.successful and 'max_distance' in result.reason
        assert node.max_distance == 0.005 and node.get_parameter('max_distance').value == 0.005
        result = node.set_parameters([Parameter('facet_tolerance', value=1e-4)])[0]
        assert not result.successful and 'read-only' in result.reason
        assert node.facet_tolerance == 5e-5
        # A set of two where one is refused applies neither.
        result = node.set_parameters_atomically([Parameter('max_distance', value=0.01),
                                                 Parameter('mesh_period', value=-2.0)])
        assert not result.successful and node.max_distance == 0.005
        assert node.set_parameters([Parameter('max_distance', value=0.01)])[0].successful
        assert node.max_distance == 0.01
        assert node.set_parameters([Parameter('mesh_period', value=0.0)])[0].successful
        assert node.mesh_period == 0.0 and node._mesh_timer is None
    finally:
        node.destroy_node()


def test_dynamics_parameters_that_cannot_change_are_read_only(ros_context):
    from fixture_nodes.nodes.dynamics_node import DynamicsNode
    node = DynamicsNode(context=ros_context)
    try:
        for name, value in (('damping_ratio', 0.1), ('max_gap', 0.2),
                            ('single_sample_period', 1e-3), ('wrench_qos', 'best_effort')):
            result = node.set_parameters([Parameter(name, value=value)])[0]
            assert not result.successful and 'read-only' in result.reason, name
    finally:
        node.destroy_node()


@pytest.mark.parametrize('validation, good, bad, reason', [
    ({'bounds<>': [0.0, 1.0]}, 0.5, 1.5, 'in [0.0, 1.0]'),
    ({'gt<>': [0.0]}, 0.1, 0.0, '> 0.0'),
    ({'gt_eq<>': [0.0]}, 0.0, -0.1, '>= 0.0'),
    ({'lt<>': [2.0]}, 1.0, 2.0, '< 2.0'),
    ({'lt_eq<>': [2.0]}, 2.0, 2.5, '<= 2.0'),
])
def test_numeric_validations(validation, good, bad, reason):
    spec = ParameterSpec('x', {'type': 'double', 'default_value': good,
                               'validation': validation}, 'test')
    assert spec.check(good) is None
    assert reason in spec.check(bad)
    assert spec.check(float('nan')) == 'must be finite'


def test_string_validations_and_bad_schemas():
    spec = ParameterSpec('m', {'type': 'string', 'default_value': 'ray',
                               'validation': {'one_of<>': [['ray', 'pso']]}}, 'test')
    assert spec.check('pso') is None and 'one of' in spec.check('bogus')
    spec = ParameterSpec('n', {'type': 'string', 'default_value': 'a',
                               'validation': {'not_empty<>': []}}, 'test')
    assert spec.check('') == 'must not be empty'
    with pytest.raises(ValueError, match='type'):
        ParameterSpec('x', {'type': 'float', 'default_value': 1.0}, 'test')
    with pytest.raises(ValueError, match='the default'):
        ParameterSpec('x', {'type': 'double', 'default_value': 2.0,
                            'validation': {'bounds<>': [0.0, 1.0]}}, 'test')
    with pytest.raises(ValueError, match='1.0e'):
        ParameterSpec('x', {'type': 'double', 'default_value': 1.0,
                            'validation': {'bounds<>': [0.0, '1.0e5']}}, 'test')
    with pytest.raises(ValueError, match='unknown validation'):
        ParameterSpec('x', {'type': 'double', 'default_value': 1.0,
                            'validation': {'size_lt<>': [3]}}, 'test')
