#pragma once
/// \file
/// The mission engine: runs one Lua mission against a MissionBackend.
///
/// The mission file is loaded into a fresh sandboxed state (sandbox.h) and its body runs as a
/// Lua coroutine. Each motion call (eel.forward, ...) yields; the engine starts the motion on
/// the backend, calls wait_motion in wall-time slices (MissionOptions::wait_slice_s) until the
/// result arrives, and resumes the coroutine with it, so a mission reads as plain sequential
/// code. Between slices, and before a motion starts, it acts on the requests other threads
/// make (pause, resume, abort, quick stop); while Lua code runs, the count hook acts on abort
/// requests and enforces the budgets (budgets.h).
///
/// How a mission ends:
///   completed  the body returned              -> backend.stop("mission completed")
///   failed     a Lua error, a budget, a failed motion with on_fail = "error", an unknown -p
///              name, the runtime failing       -> on_abort handlers, then backend.stop(reason)
///   aborted    request_abort(reason)           -> on_abort handlers, then backend.stop(reason)
///              quick_stop(reason)              -> backend.quick_stop(reason) at once (on the
///                                                 calling thread); no handlers
/// The on_abort handlers run with their own budget; if they blow it, the engine calls
/// backend.quick_stop instead of stop. If backend.stop throws, quick_stop follows.
///
/// Thread-safety: run() on one thread; request_pause/resume/abort, quick_stop and status()
/// from any thread (MissionBackend::quick_stop must then accept a call from that thread while
/// wait_motion runs).
///
/// Example (the `anguilla run` command):
///   MissionEngine engine(options, backend, &transcript);
///   on_ctrl_c([&] { engine.request_abort("Ctrl-C"); }, [&] { engine.quick_stop("Ctrl-C twice");
///   }); MissionOutcome outcome = engine.run();

#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/mission/mission_backend.h"
#include "runtime/mission/mission_types.h"
#include "runtime/mission/transcript.h"

struct lua_State;

namespace anguilla::mission {

class MissionContext;

class MissionEngine {
 public:
  /// `backend` and `transcript` (may be null) must outlive the engine.
  MissionEngine(MissionOptions options, MissionBackend& backend, Transcript* transcript = nullptr);
  ~MissionEngine();
  MissionEngine(const MissionEngine&) = delete;
  MissionEngine& operator=(const MissionEngine&) = delete;

  /// Runs the mission to its end (once; a second call throws std::logic_error). Never throws
  /// for anything the mission or the backend does: that is the outcome.
  MissionOutcome run();

  /// Pause: the running motion is paused (backend.pause) and no new one starts until resume.
  void request_pause();
  void request_resume();
  /// Abort: the mission ends (aborted) at the next wait slice or within kHookInterval Lua
  /// instructions; on_abort handlers run, then backend.stop(reason).
  void request_abort(const std::string& reason);
  /// Quick stop: backend.quick_stop(reason) now, on this thread; the mission ends (aborted).
  void quick_stop(const std::string& reason);

  /// Called on the engine's thread at every change of state, step or primitive.
  void set_status_listener(std::function<void(const EngineStatus&)> listener);
  EngineStatus status() const;

 private:
  struct End {
    bool set = false;
    OutcomeStatus status = OutcomeStatus::kFailed;
    std::string reason, where, traceback;
  };

  bool prepare();
  bool drive(lua_State* thread);
  bool perform_motion();
  nlohmann::json state_json();
  bool pause_if_requested(bool moving);
  bool end_by_request(const std::string& where);
  void end_with(OutcomeStatus status, std::string reason, std::string where,
                std::string traceback = "");
  void describe_error(lua_State* thread, int status);
  void run_abort_handlers(MissionOutcome& outcome);
  void quick_stop_after_abort_budget(MissionOutcome& outcome);
  void reset_thread(lua_State* thread);
  int protected_call(int (*fn)(lua_State*), void* data);
  void set_state(EngineStatus::State state, const std::string& primitive, int step);
  MissionOutcome finish();

  MissionOptions options_;
  MissionBackend& backend_;
  Transcript* transcript_;
  std::unique_ptr<MissionContext> ctx_;
  lua_State* L_ = nullptr;
  lua_State* body_ = nullptr;
  lua_State* test_body_ = nullptr;
  std::string source_;
  std::string protected_error_;
  End end_;
  bool ran_ = false;

  mutable std::mutex status_mutex_;
  EngineStatus status_;
  std::function<void(const EngineStatus&)> listener_;
};

/// Runs one mission: MissionEngine(options, backend, transcript).run().
MissionOutcome run_mission(const MissionOptions& options, MissionBackend& backend,
                           Transcript* transcript = nullptr);

}  // namespace anguilla::mission
