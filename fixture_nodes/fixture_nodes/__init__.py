"""Fixture-workpiece dynamics of H. Deng (2006) as live ROS 2 nodes.

The physics lives in :mod:`fixture_nodes.model` (pure Python, no rclpy); the node
modules translate messages to model calls and back; :mod:`fixture_nodes.cli` is the
``fixture-cell`` command.
"""

__version__ = '0.1.0'
