#pragma once
/// \file
/// A run session and the mission backend on its executor, for one mission or one test
/// (`anguilla run mission.lua`, `check`, `test`): the backend's log lines go to the run log
/// and, unless quiet, to stderr.

#include <cstdio>
#include <string>

#include "runtime/app/run_session.h"
#include "runtime/mission/executor_backend.h"

namespace anguilla::app {

struct SessionBackend {
  explicit SessionBackend(const RunSessionOptions& options, RunSessionHooks hooks = {})
      : session(options, std::move(hooks)),
        backend(session.executor(), [this](const std::string& level, const std::string& text) {
          session.log_event({{"t", session.executor().now()},
                             {"event", "log"},
                             {"level", level},
                             {"text", text}});
          if (!quiet) std::fprintf(stderr, "[mission %s] %s\n", level.c_str(), text.c_str());
        }) {}
  RunSession session;
  mission::ExecutorBackend backend;
  bool quiet = false;
};

}  // namespace anguilla::app
