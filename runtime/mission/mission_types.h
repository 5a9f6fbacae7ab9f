#pragma once
/// \file
/// What the engine is given (MissionOptions) and what it returns (MissionOutcome), and the
/// status it reports while running (EngineStatus, for the DDS mission status topic).
///
/// Example:
///   MissionOptions options;
///   options.path = "scripts/missions/square.lua";
///   options.params = {{"side", "1.5"}};           // from -p side=1.5
///   options.lib_dir = "scripts/missions/lib";
///   MissionOutcome outcome = run_mission(options, backend, &transcript);
///   if (outcome.status != OutcomeStatus::kCompleted)
///     std::cerr << outcome.where << ": " << outcome.reason << "\n" << outcome.traceback;

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "runtime/mission/budgets.h"
#include "runtime/mission/motion_args.h"

namespace anguilla::mission {

struct MissionOptions {
  std::string path;                           ///< the mission file (names the chunk: basename)
  std::map<std::string, std::string> params;  ///< -p name=value, the value as typed
  std::string lib_dir;                        ///< require() folder; "" disables require
  Budgets budgets;
  MotionLimits limits;
  bool test_api = false;       ///< adds test(), expect.*, sim.* (anguilla test)
  double wait_slice_s = 0.05;  ///< wall time per MissionBackend::wait_motion call [s]
  /// The mission text; "" = read `path`. For tests, benchmarks and embedding.
  std::string source;

  /// Set by run_test_file (test_runner.h): collect the test names only (index nullopt), or
  /// run the file's test number `index` (0-based) after its top level.
  struct TestSelection {
    std::optional<std::size_t> index;
  };
  std::optional<TestSelection> tests;
};

enum class OutcomeStatus {
  kCompleted,  ///< the mission body returned
  kFailed,     ///< a Lua error, a failed motion (on_fail = "error"), a budget, the runtime
  kAborted,    ///< an abort or quick-stop request (operator, Ctrl-C, DDS mission command)
};
const char* to_string(OutcomeStatus status);

struct MissionOutcome {
  OutcomeStatus status = OutcomeStatus::kFailed;
  std::string reason;                    ///< "" when completed; the message without its file:line
  std::string where;                     ///< "square.lua:12" ("" if unknown)
  std::string traceback;                 ///< Lua traceback of the error ("" if none)
  int motions = 0;                       ///< motions started on the backend
  std::vector<std::string> checkpoints;  ///< mission.checkpoint names, in order
  std::vector<std::string> abort_handler_errors;  ///< "where: message" per failed handler
  bool stopped = false;                           ///< backend.stop was called at the end
  bool quick_stopped = false;                     ///< backend.quick_stop was called
  std::vector<std::string> tests;                 ///< test names (test files)
  int expectations_passed = 0;                    ///< expect.* checks that held
  std::vector<std::string> expectation_failures;  ///< "where: message" per failed expect
  std::vector<std::string> log_lines;             ///< "[info] message" (first 1000)
};

/// For the DDS mission status (MissionStatus_: state IDLE..ABORTED, step, primitive).
struct EngineStatus {
  enum class State { kIdle, kRunning, kPaused, kSucceeded, kFailed, kAborted };
  State state = State::kIdle;
  std::string mission;    ///< the mission file's name
  int step = 0;           ///< 0-based index of the current (or last) motion
  std::string primitive;  ///< "forward", "turn", ..., "" between motions
  std::string last_error;
};
const char* to_string(EngineStatus::State state);

}  // namespace anguilla::mission
