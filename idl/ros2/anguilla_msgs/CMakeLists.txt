# A ROS 2 package (build it with colcon inside a ROS 2 workspace, not with Anguilla's
# CMake): rosidl turns these .msg files into the same DDS types as idl/anguilla_msgs.idl,
# so ROS 2 nodes subscribe to the eel's rt/eel/* topics with no Anguilla code.
cmake_minimum_required(VERSION 3.8)
project(anguilla_msgs)
find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)
find_package(std_msgs REQUIRED)
rosidl_generate_interfaces(${PROJECT_NAME}
  msg/BodyState.msg
  msg/MissionStatus.msg
  msg/MissionCommand.msg
  msg/SafetyStatus.msg
  DEPENDENCIES std_msgs)
ament_package()
