anguilla_add_library(app
  SOURCES gait_command.cpp
          bus_cli.cpp
          echo_command.cpp
          topics_command.cpp
          publish_command.cpp
  DEPS anguilla_gait anguilla_bus CLI11::CLI11 spdlog::spdlog yaml-cpp)

add_executable(anguilla main.cpp)
target_link_libraries(anguilla PRIVATE anguilla_app anguilla_warnings)
