#pragma once
/// \file
/// The state one running mission shares between the engine (engine.cpp, which drives the
/// Lua coroutines and the backend) and the API bindings (eel_api.cpp, mission_api.cpp,
/// test_api.cpp, which run inside Lua). Internal to runtime/mission.
///
/// Bindings reach it with MissionContext::from(L) (a pointer in the state's extra space).
/// A binding's lua_CFunction holds no C++ object with a destructor (Lua errors and yields are
/// longjmps): C++ work happens in MissionContext methods that return before any Lua call
/// that may raise, leaving their results in the context (error_text, delivered, ...).
///
/// A motion call hands over like this:
///   binding:  parse + check -> pending = {call}, record "call" -> lua_yieldk
///   engine:   sees pending -> pause? -> start_motion -> wait_motion slices -> delivered
///   binding continuation: delivered -> result table, or a Lua error (failed, refused, killed)

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "runtime/mission/budgets.h"
#include "runtime/mission/mission_backend.h"
#include "runtime/mission/mission_types.h"
#include "runtime/mission/motion_args.h"
#include "runtime/mission/params.h"
#include "runtime/mission/transcript.h"

struct lua_State;
struct lua_Debug;

namespace anguilla::mission {

enum class Phase {
  kSetup,    ///< building the state
  kCollect,  ///< a test file's top level: test() registers, motions are refused
  kBody,     ///< the mission body (or one test's body)
  kAbort,    ///< on_abort handlers: no motion but eel.stop(), their own budget
  kDone,     ///< closing the state: any Lua code (a __gc) dies at once
};

/// Requests from other threads (Ctrl-C handler, DDS mission commands).
struct ControlRequests {
  std::atomic<bool> pause{false};
  std::atomic<bool> abort{false};
  std::atomic<bool> quick_stop{false};
  std::mutex mutex;
  std::condition_variable changed;
  std::string abort_reason;       ///< guarded by mutex
  std::string quick_stop_reason;  ///< guarded by mutex

  std::string reason_of_abort();
  std::string reason_of_quick_stop();
};

class MissionContext {
 public:
  MissionContext(const MissionOptions& options, MissionBackend& backend, Transcript* transcript);

  static MissionContext& from(lua_State* L);
  /// Stores `this` in L's extra space (threads created later inherit it).
  void attach(lua_State* L);

  const MissionOptions& options;
  MissionBackend& backend;
  Transcript* transcript;
  std::string mission_name;  ///< "square.lua"
  MemoryBudget memory;
  BudgetMeter meter;
  ParamSet params;
  ControlRequests requests;
  Phase phase = Phase::kSetup;
  lua_State* main = nullptr;
  lua_State* body = nullptr;     ///< the only thread whose code may wait for motions
  lua_State* running = nullptr;  ///< the thread the engine resumed last
  std::string memory_where;      ///< where `running` was when the memory cap was first hit

  struct Pending {
    bool active = false;    ///< a motion waits for the engine
    bool internal = false;  ///< a wait slice of eel.wait_until (not a step of its own)
    MotionCall call;
    std::string fn;  ///< "eel.forward"
    nlohmann::json args;
  };
  Pending pending;
  struct Delivered {
    std::optional<MotionResult> result;
    std::string refused;  ///< start_motion threw std::invalid_argument: its message
  };
  Delivered delivered;
  bool moved = false;  ///< a motion was asked for: parameters are frozen
  int steps = 0;       ///< motions started on the backend

  /// Why running Lua code must die (a budget, an abort request). Once active, the count hook
  /// raises at every instruction and every API call raises, so pcall cannot hold it back.
  struct Kill {
    bool active = false;
    OutcomeStatus status = OutcomeStatus::kFailed;
    std::string reason;
    std::string where;
  };
  Kill kill;
  /// Checks the budgets and requests for the phase; sets `kill` and returns true if the
  /// running code must die. `ar` (from the hook) or L locate it. Never throws.
  bool must_die(lua_State* L, lua_Debug* ar) noexcept;
  void begin_kill(OutcomeStatus status, std::string reason, std::string where) noexcept;

  // Scratch the bindings push from (see the file comment).
  std::string error_text;
  EelState state_scratch;
  ParamValue param_scratch;

  // Records for the outcome.
  std::vector<std::string> checkpoints;
  std::vector<std::string> test_names;
  int expectations_passed = 0;
  std::vector<std::string> expectation_failures;
  std::vector<std::string> log_lines;

  /// Mission time from the backend, or NaN if it throws.
  double now() noexcept;
  /// A transcript line with "t" (mission time) added; never throws.
  void record(std::string_view kind, nlohmann::json fields) noexcept;
  /// log.* and print: backend.log + transcript + the outcome's log lines; never throws.
  void log(const std::string& level, std::string message, const std::string& where) noexcept;
};

}  // namespace anguilla::mission
