cmake_minimum_required(VERSION 3.8)
project(tf2_msgs)

# tf2_msgs/msg/TFMessage as in ros2/geometry2 (Jazzy), for installs without the package
# (the PyPI wheels of ROS 2 Jazzy). See ../README.md.
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/TFMessage.msg"
  DEPENDENCIES geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
