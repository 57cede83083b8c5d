"""Bags: reading and writing with rosbags (io), the synthetic scenarios and their sidecars.
The player, the recorder and the synthetic-bag writer (player, recorder, synth) use rclpy
and are imported from their modules."""

from fixture_nodes.bag.io import (
    fixture_msgs_share,
    fixture_typestore,
    interface_definitions,
    PACKAGE,
    read_recorded_force,
    read_wrench,
)
from fixture_nodes.bag.scenarios import (
    ClampRamp,
    Scenario,
)
from fixture_nodes.bag.sidecar import (
    bag_config,
    find_sidecar,
    load_sidecar,
    resolve_config,
)

__all__ = [
    'bag_config',
    'ClampRamp', 'find_sidecar', 'fixture_msgs_share', 'fixture_typestore',
    'interface_definitions', 'load_sidecar', 'PACKAGE', 'read_recorded_force', 'read_wrench',
    'resolve_config', 'Scenario',
]
