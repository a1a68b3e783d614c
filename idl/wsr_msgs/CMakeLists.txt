# The ROS 2 interface package of wsr: `colcon build` in a ROS 2 workspace that contains (or links) this
# directory gives the wsr_msgs types, wire-identical to the services' (the services generate their own
# Fast DDS types from these same files; docs/ros2.md).
cmake_minimum_required(VERSION 3.16)
project(wsr_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(builtin_interfaces REQUIRED)
find_package(std_msgs REQUIRED)
find_package(geometry_msgs REQUIRED)

# The one list of the package's messages (tests/ros2 checks it against msg/).
set(WSR_MSGS_FILES
  msg/AoaProfile.msg
  msg/Bearing.msg
  msg/BearingPeak.msg
  msg/BearingRequest.msg
  msg/Counter.msg
  msg/CsiFrame.msg
  msg/LinkWindow.msg
  msg/Localization.msg
  msg/RequesterToken.msg
  msg/ServiceStatus.msg)

rosidl_generate_interfaces(${PROJECT_NAME} ${WSR_MSGS_FILES}
  DEPENDENCIES builtin_interfaces std_msgs geometry_msgs)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
