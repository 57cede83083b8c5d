"""The model library: pure Python (numpy, scipy, trimesh), never imports rclpy."""

from fixture_nodes.model.config import ConfigError, FixtureConfig, load_config
from fixture_nodes.model.kinematics import configuration_matrix, contact_frame

__all__ = ['ConfigError', 'FixtureConfig', 'configuration_matrix', 'contact_frame',
           'load_config']
