#pragma once
// The `anguilla gait` subcommands, split over two files (gait_command.cpp: wave, solve,
// simulate; gait_study_command.cpp: paper, plot, bench).

#include <CLI/CLI.hpp>

namespace anguilla::app {
void add_gait_study_commands(CLI::App* gait);
}  // namespace anguilla::app
