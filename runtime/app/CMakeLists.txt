anguilla_add_library(app
  SOURCES cli_common.cpp gait_command.cpp gait_study_command.cpp sim_command.cpp
          bus_cli.cpp echo_command.cpp topics_command.cpp publish_command.cpp
          run_command.cpp run_session.cpp run_log.cpp step_syntax.cpp python_script.cpp
          mission_commands.cpp
  DEPS anguilla_gait anguilla_sim anguilla_bus anguilla_config anguilla_control anguilla_estimate anguilla_mission
       CLI11::CLI11 spdlog::spdlog yaml-cpp)
# Last-resort location of scripts/ (plot_gait.py) when the binary is not in <repo>/<build>/bin.
target_compile_definitions(anguilla_app PRIVATE ANGUILLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(anguilla main.cpp)
target_link_libraries(anguilla PRIVATE anguilla_app anguilla_warnings)
