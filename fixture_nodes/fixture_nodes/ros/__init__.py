"""What every node of the suite shares: QoS profiles, parameters, diagnostics, the base
node, and the translation between fixture_msgs and the model's plain data. Nothing physical
here."""

from fixture_nodes.ros.convert import (
    FIXTURE_FRAME,
    fixture_state_msg,
    float_array,
    float_arrays,
    mass_properties_msg,
    ns_to_stamp,
    seconds_to_stamp,
    set_stamp,
    stamp_to_seconds,
    static_from_fixture_state,
    toolpath_from_msg,
    toolpath_to_msg,
)
from fixture_nodes.ros.diagnostics import (
    Diagnostics,
    ERROR,
    OK,
    WARN,
)
from fixture_nodes.ros.node import (
    CellNode,
    LeanNode,
    run_node,
)
from fixture_nodes.ros.params import (
    declare,
    on_set,
    ParameterSchema,
)
from fixture_nodes.ros.qos import (
    input_qos,
    LATCHED,
    LOSSLESS,
    SENSOR,
    STATE,
    STREAM,
)

__all__ = [
    'CellNode', 'declare', 'Diagnostics', 'ERROR', 'FIXTURE_FRAME', 'fixture_state_msg',
    'float_array', 'float_arrays', 'input_qos', 'LATCHED', 'LeanNode', 'LOSSLESS',
    'mass_properties_msg', 'ns_to_stamp', 'OK', 'on_set', 'ParameterSchema', 'run_node',
    'seconds_to_stamp', 'SENSOR', 'set_stamp', 'stamp_to_seconds', 'STATE',
    'static_from_fixture_state', 'STREAM', 'toolpath_from_msg', 'toolpath_to_msg', 'WARN',
]
