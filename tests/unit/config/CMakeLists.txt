# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
anguilla_add_test(config_robot_config_test SOURCES robot_config_test.cpp
  DEPS anguilla_config yaml-cpp fmt::fmt LABELS unit)
