#include <CLI/CLI.hpp>

#include "runtime/app/commands.h"

namespace anguilla::app {

void add_gait_command(CLI::App& app) {
  CLI::App* gait = app.add_subcommand("gait", "Travelling waves and optimal gaits (Basis Algorithm)");
  gait->require_subcommand(1);
}

}  // namespace anguilla::app
