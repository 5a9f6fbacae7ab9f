#pragma once
/// \file
/// The `anguilla` command's subcommands. Each lives in its own <name>_command.cpp and adds
/// itself to the top-level CLI11 app; main.cpp calls every add_*_command in order.
/// A subcommand reports bad input by throwing (std::invalid_argument, std::runtime_error):
/// main prints "anguilla <sub>: error: <what>" and exits with 1; usage errors exit with 2.

#include <CLI/CLI.hpp>

namespace anguilla::app {

void add_gait_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_check_command(CLI::App& app);
void add_test_command(CLI::App& app);
void add_sim_command(CLI::App& app);
void add_echo_command(CLI::App& app);
void add_topics_command(CLI::App& app);
void add_publish_command(CLI::App& app);
void add_recover_command(CLI::App& app);
void add_teleop_command(CLI::App& app);

}  // namespace anguilla::app
