# The ROS 2 message definitions (idl/ros2/anguilla_msgs) have the IDL's wire layout.
add_test(NAME idl_ros2_msgs_match
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs_match.py ${PROJECT_SOURCE_DIR})

# The generated types' CDR bytes, compared with hand-computed ones.
anguilla_add_test(idl_cdr_layout_test SOURCES cdr_layout_test.cpp DEPS anguilla_idl fastrtps fastcdr)
