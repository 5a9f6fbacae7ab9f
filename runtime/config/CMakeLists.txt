# runtime/config: the robot's YAML file (REEL II's ships as the default), checked on load; fills
# the CAN master's and the simulated driver's configurations. Depends on model, can and sim.

# REEL II's file is embedded in the library: the defaults need no file at run time, and the
# file is their single source (default_robot_config() parses this text).
set(reel2_yaml ${CMAKE_CURRENT_SOURCE_DIR}/robots/reel2.yaml)
file(READ ${reel2_yaml} ANGUILLA_REEL2_YAML)
if(ANGUILLA_REEL2_YAML MATCHES "\\)ANGUILLA_YAML\"")
  message(FATAL_ERROR "${reel2_yaml} contains the raw string delimiter )ANGUILLA_YAML\"")
endif()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${reel2_yaml})
configure_file(embedded_reel2.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_reel2.cpp @ONLY)

anguilla_add_library(config
  SOURCES
    yaml_reader.cpp
    robot_config_schema.cpp
    robot_config.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/embedded_reel2.cpp
  DEPS anguilla_model anguilla_can anguilla_sim yaml-cpp fmt::fmt)
