#include <cstdio>
#include <exception>

#include <glog/logging.h>
#include <CLI/CLI.hpp>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include "runtime/app/commands.h"

int main(int argc, char** argv) {
  // Ceres logs through glog; its per-iteration chatter is not for operators (errors still show).
  FLAGS_minloglevel = google::GLOG_ERROR;
  FLAGS_logtostderr = true;
  google::InitGoogleLogging("anguilla");
  CLI::App app{
      "anguilla: runtime for the robotic eel REEL II (gaits, missions, CAN joints, DDS bus)",
      "anguilla"};
  // Logs go to stderr: stdout carries data (`anguilla echo --json`, `anguilla topics`).
  spdlog::set_default_logger(spdlog::stderr_color_mt("anguilla"));
  app.require_subcommand(1);
  app.set_version_flag("--version", "anguilla 0.1.0");
  anguilla::app::add_gait_command(app);
  anguilla::app::add_run_command(app);
  anguilla::app::add_check_command(app);
  anguilla::app::add_test_command(app);
  anguilla::app::add_sim_command(app);
  anguilla::app::add_echo_command(app);
  anguilla::app::add_topics_command(app);
  anguilla::app::add_publish_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return e.get_exit_code();  // the command has said why
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "anguilla: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
