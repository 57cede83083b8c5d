<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>fixture_nodes</name>
  <version>0.1.0</version>
  <description>
    Fixture-workpiece dynamics (H. Deng 2006) as live ROS 2 nodes: predicted workpiece motion,
    contact margins, material removal and clamp setpoints, plus the fixture-cell CLI.
  </description>
  <maintainer email="fixture-cell@example.org">fixture-cell developers</maintainer>
  <license>Apache-2.0</license>

  <!-- What the code imports (tests/test_package_xml.py checks both ways). -->
  <exec_depend>rclpy</exec_depend>
  <exec_depend>rcl_interfaces</exec_depend>
  <exec_depend>rosidl_runtime_py</exec_depend>
  <exec_depend>ament_index_python</exec_depend>
  <exec_depend>builtin_interfaces</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>diagnostic_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>fixture_msgs</exec_depend>
  <exec_depend>launch</exec_depend>
  <exec_depend>launch_ros</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-rtree</exec_depend>
  <exec_depend>python3-trimesh-pip</exec_depend>
  <exec_depend>python3-rosbags-pip</exec_depend>
  <exec_depend>mcap-ros2-support</exec_depend>
  <!-- No rosdep key exists for these (rosdistro rosdep/*.yaml, checked 2026-12):
       manifold3d, gmsh, scikit-fem, dask[distributed], threadpoolctl; install them with
       pip from requirements/python.txt (scripts/setup.sh does). numba (the predictor's
       compiled loops) and clarabel (the static model's conic solver) come from pip the
       same way (numba's version must match numpy's). -->

  <test_depend>python3-pytest</test_depend>

  <export>
    <build_type>ament_python</build_type>
  </export>
</package>
