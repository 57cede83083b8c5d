from glob import glob

from setuptools import find_packages, setup

package_name = 'fixture_nodes'

setup(
    name=package_name,
    version='0.1.0',
    packages=find_packages(exclude=['test']),
    data_files=[
        ('share/ament_index/resource_index/packages', ['resource/' + package_name]),
        ('share/' + package_name, ['package.xml']),
        ('share/' + package_name + '/config', glob('config/*.yaml')),
        ('share/' + package_name + '/config/studies', glob('config/studies/*.yaml')),
        ('share/' + package_name + '/config/programs', glob('config/programs/*')),
        ('share/' + package_name + '/launch', glob('launch/*.launch.py')),
        ('share/' + package_name + '/layouts', glob('layouts/*')),
        # The synthetic scenario bags of the repository (bags/ beside this package), so
        # that an install runs `fixture-cell demo` and `validate` as a checkout does.
        *[('share/' + package_name + '/bags/' + d, glob(f'../bags/{d}/*'))
          for d in sorted({p.split('/')[2] for p in glob('../bags/*/*')} - {'generated'})],
        ('share/' + package_name + '/bags', glob('../bags/*.yaml') + glob('../bags/*.md')),
    ],
    # The node parameter schemas live beside the node modules (ros/params.py reads them).
    package_data={package_name: ['py.typed', 'nodes/*_parameters.yaml']},
    install_requires=['setuptools'],
    zip_safe=True,
    maintainer='fixture-cell developers',
    maintainer_email='fixture-cell@example.org',
    description='Fixture-workpiece dynamics (Deng 2006) as live ROS 2 nodes, and the CLI.',
    license='Apache-2.0',
    entry_points={
        'console_scripts': [
            'fixture-cell = fixture_nodes.cli:main',
            'bag_player = fixture_nodes.cli.bag_player:main',
            'geometry_node = fixture_nodes.nodes.geometry_node:main',
            'dynamics_node = fixture_nodes.nodes.dynamics_node:main',
            'stability_node = fixture_nodes.nodes.stability_node:main',
            'accel_monitor_node = fixture_nodes.nodes.accel_monitor_node:main',
            'clamp_planner_node = fixture_nodes.nodes.clamp_planner_node:main',
            'view_node = fixture_nodes.nodes.view_node:main',
            'toolpath_publisher = fixture_nodes.nodes.toolpath_publisher:main',
        ],
    },
)
