# The ROS 2 message definitions (idl/ros2/anguilla_msgs) have the IDL's wire layout.
anguilla_add_test(idl_ros2_msgs_match
  SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs_match.py ARGS ${PROJECT_SOURCE_DIR})

# The generated types' CDR bytes, compared with hand-computed ones.
anguilla_add_test(idl_cdr_layout_test SOURCES cdr_layout_test.cpp DEPS anguilla_idl fastrtps fastcdr)
