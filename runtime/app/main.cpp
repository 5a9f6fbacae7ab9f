#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>
#include <string_view>

#include <fmt/format.h>
#include <glog/logging.h>
#include <spdlog/cfg/env.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/app/commands.h"

namespace {

// Ceres logs through glog. Its lines ("Terminating: Residual and Jacobian evaluation failed")
// are not for operators: every one goes to our logger at debug level, shown only with
// SPDLOG_LEVEL=debug, and glog itself writes neither to the terminal nor to log files.
class GlogToSpdlog final : public google::LogSink {
 public:
  void send(google::LogSeverity, const char*, const char* base_filename, int line,
            const google::LogMessageTime&, const char* message, size_t length) override {
    spdlog::debug("ceres ({}:{}): {}", base_filename, line, std::string_view(message, length));
  }
};

void route_glog_to_spdlog() {
  static GlogToSpdlog sink;
  FLAGS_logtostderr = false;
  FLAGS_alsologtostderr = false;
  FLAGS_stderrthreshold = google::GLOG_FATAL;  // a fatal line still shows: glog aborts then
  FLAGS_minloglevel = google::GLOG_WARNING;
  google::InitGoogleLogging("anguilla");
  for (int severity = 0; severity < google::NUM_SEVERITIES; ++severity)
    google::SetLogDestination(severity, "");  // "": no log file for this severity
  google::AddLogSink(&sink);
}

// "anguilla gait solve": the command line's deepest subcommand that was parsed.
const CLI::App* deepest_command(const CLI::App& app, std::string* path) {
  const CLI::App* at = &app;
  *path = app.get_name();
  while (true) {
    const auto chosen = at->get_subcommands();
    if (chosen.empty()) return at;
    at = chosen.front();
    *path += " " + at->get_name();
  }
}

// CLI11's "A subcommand is required" also answers a misspelt one: name it and the choices.
std::string usage_error_text(const CLI::App& command, const CLI::Error& e) {
  if (dynamic_cast<const CLI::RequiredError*>(&e) != nullptr) {
    const auto subcommands = command.get_subcommands({});
    const auto left = command.remaining();
    if (!subcommands.empty() && !left.empty()) {
      std::string names;
      for (const CLI::App* sub : subcommands)
        names += (names.empty() ? "" : ", ") + sub->get_name();
      return fmt::format("unknown command '{}' (one of: {})", left.front(), names);
    }
  }
  return e.what();
}

}  // namespace

int main(int argc, char** argv) {
  // A closed stdout (`anguilla check m.lua | head -1`) is an error the command names ("cannot
  // write the results to stdout: Broken pipe"), not a silent death by SIGPIPE.
  std::signal(SIGPIPE, SIG_IGN);
  route_glog_to_spdlog();
  CLI::App app{
      "anguilla: runtime for the robotic eel REEL II (gaits, missions, CAN joints, DDS bus)",
      "anguilla"};
  // Logs go to stderr: stdout carries data (`anguilla echo --json`, `anguilla topics`).
  spdlog::set_default_logger(spdlog::stderr_color_mt("anguilla"));
  spdlog::cfg::load_env_levels();  // SPDLOG_LEVEL=debug shows the debug lines
  app.require_subcommand(1);
  app.set_version_flag("--version", "anguilla " ANGUILLA_VERSION);
  anguilla::app::add_gait_command(app);
  anguilla::app::add_run_command(app);
  anguilla::app::add_check_command(app);
  anguilla::app::add_test_command(app);
  anguilla::app::add_sim_command(app);
  anguilla::app::add_echo_command(app);
  anguilla::app::add_topics_command(app);
  anguilla::app::add_publish_command(app);
  anguilla::app::add_recover_command(app);
  anguilla::app::add_teleop_command(app);
  std::string path;
  // Output a command printed but that never reached its destination is a failure: results,
  // and --help and --version text as well.
  const auto stdout_lost = [&path, &app] {
    std::cout.flush();
    if (std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout.good()) return 0;
    deepest_command(app, &path);
    std::fprintf(stderr, "%s: error: cannot write the results to stdout: %s\n", path.c_str(),
                 std::strerror(errno));
    return 1;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::Success& e) {  // --help, --help-all, --version
    const int code = app.exit(e);
    return stdout_lost() != 0 ? 1 : code;
  } catch (const CLI::RuntimeError& e) {  // a command's own exit code (gait solve: 3)
    return e.get_exit_code();
  } catch (const CLI::ParseError& e) {
    const CLI::App* command = deepest_command(app, &path);
    std::fprintf(stderr, "%s: error: %s (see %s --help)\n", path.c_str(),
                 anguilla::app::error_line(usage_error_text(*command, e)).c_str(), path.c_str());
    return 2;
  } catch (const std::exception& e) {
    deepest_command(app, &path);
    std::fprintf(stderr, "%s: error: %s\n", path.c_str(),
                 anguilla::app::error_line(e.what()).c_str());
    return 1;
  }
  return stdout_lost();
}
