anguilla_add_library(app
  SOURCES cli_common.cpp gait_command.cpp gait_study_command.cpp sim_command.cpp
          bus_cli.cpp echo_command.cpp topics_command.cpp publish_command.cpp
          recover_command.cpp
          run_command.cpp run_session.cpp safety_state_file.cpp run_log.cpp step_syntax.cpp python_script.cpp
          mission_commands.cpp test_command.cpp teleop_command.cpp
  # What the sources include, each named (not reached through another target).
  DEPS anguilla_gait anguilla_model anguilla_sim anguilla_can anguilla_clock anguilla_bus
       anguilla_config anguilla_control anguilla_estimate anguilla_mission anguilla_teleop
       CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json Eigen3::Eigen)
# Last-resort location of scripts/ (plot_gait.py) when the binary is not in <repo>/<build>/bin.
target_compile_definitions(anguilla_app PRIVATE ANGUILLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(anguilla main.cpp)
target_compile_definitions(anguilla PRIVATE ANGUILLA_VERSION="${PROJECT_VERSION}")
target_link_libraries(anguilla PRIVATE anguilla_app CLI11::CLI11 spdlog::spdlog fmt::fmt glog::glog
                                       anguilla_warnings)
