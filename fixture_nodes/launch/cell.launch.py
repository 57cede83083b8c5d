"""Launch the fixture cell node suite (for a ROS 2 Jazzy install: `ros2 launch`).

    ros2 launch fixture_nodes cell.launch.py fixture_config:=/path/to/fixture.yaml \
        use_sim_time:=true namespace:=/cellB

Here, without ros2launch, `fixture-cell run CONFIG` starts the same nodes.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

NODES = ['geometry_node', 'dynamics_node', 'stability_node', 'accel_monitor_node',
         'view_node', 'clamp_planner_node']


def generate_launch_description():
    share = get_package_share_directory('fixture_nodes')
    params = os.path.join(share, 'config', 'cell_params.yaml')
    config = LaunchConfiguration('fixture_config')
    sim_time = LaunchConfiguration('use_sim_time')
    namespace = LaunchConfiguration('namespace')
    return LaunchDescription([
        DeclareLaunchArgument('fixture_config',
                              default_value=os.path.join(share, 'config', 'deng2006_ch3.yaml'),
                              description='fixture configuration YAML'),
        DeclareLaunchArgument('use_sim_time', default_value='false',
                              description='follow /clock (bag replay)'),
        DeclareLaunchArgument('namespace', default_value='',
                              description='namespace of the cell (its topics are cell/... in '
                              'it): two cells on one graph'),
        *[Node(package='fixture_nodes', executable=name, name=name, output='screen',
               namespace=namespace,
               parameters=[params, {'fixture_config': config, 'use_sim_time': sim_time}])
          for name in NODES],
    ])
