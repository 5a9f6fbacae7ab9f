// `anguilla run`: swims a sequence of steps (--do) on the simulated eel or the robot.
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "runtime/app/bus_cli.h"
#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"
#include "runtime/app/mission_commands.h"
#include "runtime/app/run_log.h"
#include "runtime/app/run_session.h"
#include "runtime/app/step_syntax.h"

namespace anguilla::app {

namespace {

struct RunArgs {
  RunSessionOptions session;
  std::vector<std::string> steps;
  std::string mission;
  std::vector<std::string> params;
  std::string transcript;
};

int run(const RunArgs& args) {
  if (!args.mission.empty() && !args.steps.empty())
    throw std::invalid_argument("give a mission file or --do steps, not both");
  if (args.mission.empty() && (!args.params.empty() || !args.transcript.empty()))
    throw std::invalid_argument("-p and --transcript need a mission file");
  if (!args.mission.empty())
    return run_mission_file(args.mission, args.params, args.transcript, args.session);
  std::vector<control::StepRequest> steps;
  for (const std::string& s : args.steps) steps.push_back(parse_step(s));
  if (steps.empty())
    throw std::invalid_argument("nothing to do: give a mission file or one or more --do STEP");
  RunSession session(args.session);
  return session.run_steps(steps);
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto args = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand(
      "run",
      "Swim a Lua mission or steps on the simulated eel (default) or the robot: anguilla run "
      "mission.lua, anguilla run --do forward:3.0");
  cmd->footer(
      "Steps (--do, in order):\n"
      "  forward:D[:N]   D metres towards the head (negative: tail first), over N periods\n"
      "  turn:A[:N]      A radians counter-clockwise, or degrees: turn:90deg (|A| <= 180deg)\n"
      "  parallel:D[:N]  D metres to +y of the middle link's frame (the eel's right)\n"
      "  hold:S          joints held S seconds (hold:2s)\n"
      "  stop            straighten and hold\n"
      "Without N the runtime chooses the periods. Exit code 0 only if every step succeeded.\n"
      "Ctrl-C aborts with a controlled stop; a second Ctrl-C within a second quick-stops.");
  add_session_options(cmd, args->session);
  cmd->add_option("mission", args->mission, "A Lua mission file (scripts/missions/*.lua)");
  cmd->add_option("--do", args->steps, "A step (repeat for several)");
  cmd->add_option("-p,--param", args->params, "A mission parameter name=value (repeat)");
  cmd->add_option("--transcript", args->transcript,
                  "Write the mission transcript (JSON lines: every API call, log line, error)")
      ->check(not_empty());
  cmd->callback([args] {
    const int code = run(*args);
    if (code != 0) throw CLI::RuntimeError(code);
  });
}

}  // namespace anguilla::app
