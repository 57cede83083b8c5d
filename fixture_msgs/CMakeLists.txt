cmake_minimum_required(VERSION 3.8)
project(fixture_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/AccelBatch.msg"
  "msg/AccelComparison.msg"
  "msg/ClampSetpoints.msg"
  "msg/ClampState.msg"
  "msg/ContactMargins.msg"
  "msg/CuttingCoefficients.msg"
  "msg/FixtureState.msg"
  "msg/MassProperties.msg"
  "msg/Tool.msg"
  "msg/ToolPath.msg"
  "msg/WorkpieceMotionBatch.msg"
  "msg/WrenchBatch.msg"
  "srv/RecommendClamps.srv"
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs
)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
