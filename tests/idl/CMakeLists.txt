# The ROS 2 message definitions (idl/ros2/anguilla_msgs) have the IDL's wire layout.
add_test(NAME idl_ros2_msgs_match
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs_match.py ${PROJECT_SOURCE_DIR})
