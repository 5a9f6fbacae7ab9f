// MissionEngine, part 2: how a mission ends (the error's description, the on_abort handlers
// under their own budget, the final stop or quick stop, the outcome).
#include <algorithm>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/engine.h"
#include "runtime/mission/engine_steps.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"

namespace anguilla::mission {

using namespace engine_steps;

void MissionEngine::end_with(OutcomeStatus status, std::string reason, std::string where,
                             std::string traceback) {
  if (end_.set) return;
  end_ = {true, status, std::move(reason), std::move(where), std::move(traceback)};
  ctx_->record("error", {{"status", to_string(status)},
                         {"message", end_.reason},
                         {"where", end_.where},
                         {"traceback", end_.traceback}});
}

void MissionEngine::describe_error(lua_State* thread, int status) {
  Described d;
  lua_pushcfunction(L_, describe_fn);
  lua_pushlightuserdata(L_, thread);
  lua_pushlightuserdata(L_, &d);
  if (lua_pcall(L_, 2, 0, 0) != LUA_OK) lua_pop(L_, 1);
  std::string where, reason;
  if (!split_where(d.message, where, reason)) {
    reason = d.message;
    where = lua_where(thread, 0);
    if (where == "?") where.clear();
  }
  MissionContext& c = *ctx_;
  if (!c.kill.active && (c.memory.refused() || status == LUA_ERRMEM)) c.must_die(thread, nullptr);
  if (!c.kill.active && status == LUA_ERRMEM) {
    c.begin_kill(OutcomeStatus::kFailed, "out of memory", where);
  }
  if (c.kill.active) {
    end_with(c.kill.status, c.kill.reason,
             c.kill.where.empty() || c.kill.where == "?" ? where : c.kill.where, d.traceback);
  } else {
    end_with(OutcomeStatus::kFailed, reason, where, d.traceback);
  }
}

void MissionEngine::reset_thread(lua_State* thread) {
  if (thread == nullptr) return;
  // Its to-be-closed variables run now, under the on_abort budget and a normal hook.
  lua_sethook(thread, budget_hook, LUA_MASKCOUNT, kHookInterval);
  lua_resetthread(thread);
}

void MissionEngine::quick_stop_after_abort_budget(MissionOutcome& outcome) {
  MissionContext& c = *ctx_;
  if (!c.requests.quick_stop) {
    const std::string why = "on_abort: " + c.kill.reason;
    try {
      backend_.quick_stop(why);
    } catch (...) {
    }
    c.record("control", {{"event", "quick_stop"}, {"reason", why}});
  }
  outcome.quick_stopped = true;
}

void MissionEngine::run_abort_handlers(MissionOutcome& outcome) {
  MissionContext& c = *ctx_;
  c.phase = Phase::kAbort;
  c.kill = {};
  c.memory.clear_refusal();
  c.memory.set_cap(std::max(c.memory.cap(), c.memory.used()) + options_.budgets.abort_memory_bytes);
  c.meter.begin(options_.budgets.abort_instructions, options_.budgets.abort_wall_s,
                "in the on_abort handlers", "abort_");
  c.running = test_body_ != nullptr ? test_body_ : body_;
  reset_thread(test_body_);
  reset_thread(body_);
  if (c.kill.active) {  // a to-be-closed variable's __close blew the budget
    outcome.abort_handler_errors.push_back("closing the mission's to-be-closed variables: " +
                                           c.kill.reason);
    quick_stop_after_abort_budget(outcome);
    return;
  }
  protected_call(collect_garbage_fn, nullptr);
  ThreadArgs count;
  if (protected_call(count_handlers_fn, &count) != LUA_OK) return;
  const std::string reason = end_.where.empty() ? end_.reason : end_.where + ": " + end_.reason;
  for (std::size_t i = 1; i <= count.count && !c.requests.quick_stop; ++i) {
    ThreadArgs args;
    args.index = i;
    args.reason = reason.c_str();
    if (protected_call(start_handler_fn, &args) != LUA_OK) {
      outcome.abort_handler_errors.push_back("on_abort: " + protected_error_);
      break;
    }
    c.body = args.thread;
    c.running = args.thread;
    int results = 0;
    const int status = lua_resume(args.thread, L_, 1, &results);
    std::string error;
    std::string where;
    if (status == LUA_OK) {
      lua_pop(args.thread, results);
      if (c.must_die(args.thread, nullptr)) error = c.kill.reason;
    } else if (status == LUA_YIELD) {
      where = lua_where(args.thread, 0);
      error = "an on_abort handler may not yield";
      reset_thread(args.thread);
    } else {
      Described d;
      lua_pushcfunction(L_, describe_fn);
      lua_pushlightuserdata(L_, args.thread);
      lua_pushlightuserdata(L_, &d);
      if (lua_pcall(L_, 2, 0, 0) != LUA_OK) lua_pop(L_, 1);
      if (!c.kill.active && (c.memory.refused() || status == LUA_ERRMEM)) {
        c.must_die(args.thread, nullptr);
      }
      error = c.kill.active ? c.kill.reason : d.message;
      where = c.kill.active ? c.kill.where : lua_where(args.thread, 0);
    }
    c.record("abort_handler",
             {{"index", i}, {"ok", error.empty()}, {"error", error}, {"where", where}});
    if (!error.empty()) {
      std::string text = error;
      if (!where.empty() && where != "?" && text.rfind(where, 0) != 0) text = where + ": " + text;
      outcome.abort_handler_errors.push_back(text);
    }
    if (c.kill.active) {
      quick_stop_after_abort_budget(outcome);
      break;
    }
  }
  c.body = nullptr;
}

MissionOutcome MissionEngine::finish() {
  MissionContext& c = *ctx_;
  MissionOutcome outcome;
  const bool collecting = options_.tests && !options_.tests->index;
  if (end_.set) {
    outcome.status = end_.status;
    outcome.reason = end_.reason;
    outcome.where = end_.where;
    outcome.traceback = end_.traceback;
    if (L_ != nullptr && !c.requests.quick_stop && !collecting) run_abort_handlers(outcome);
  } else {
    outcome.status = OutcomeStatus::kCompleted;
  }
  if (c.requests.quick_stop) outcome.quick_stopped = true;
  if (!outcome.quick_stopped && !collecting) {
    const std::string reason =
        outcome.status == OutcomeStatus::kCompleted
            ? std::string("mission completed")
            : fmt::format("mission {}: {}{}", to_string(outcome.status),
                          outcome.where.empty() ? "" : outcome.where + ": ", outcome.reason);
    try {
      backend_.stop(reason);
      outcome.stopped = true;
      c.record("control", {{"event", "stop"}, {"reason", reason}});
    } catch (const std::exception& e) {
      c.record("control", {{"event", "stop_failed"}, {"error", e.what()}});
      try {
        backend_.quick_stop("stop failed: " + std::string(e.what()));
      } catch (...) {
      }
      outcome.quick_stopped = true;
    }
  }
  if (outcome.status != OutcomeStatus::kCompleted) {
    try {
      backend_.log("error", outcome.reason, outcome.where);
    } catch (...) {
    }
  }
  outcome.motions = c.steps;
  outcome.checkpoints = c.checkpoints;
  outcome.tests = c.test_names;
  outcome.expectations_passed = c.expectations_passed;
  outcome.expectation_failures = c.expectation_failures;
  outcome.log_lines = c.log_lines;
  c.record("mission", {{"event", "end"},
                       {"status", to_string(outcome.status)},
                       {"reason", outcome.reason},
                       {"where", outcome.where},
                       {"traceback", outcome.traceback},
                       {"motions", outcome.motions},
                       {"stopped", outcome.stopped},
                       {"quick_stopped", outcome.quick_stopped},
                       {"abort_handler_errors", outcome.abort_handler_errors},
                       {"memory_peak_bytes", c.memory.peak()}});
  const EngineStatus::State final_state =
      outcome.status == OutcomeStatus::kCompleted ? EngineStatus::State::kSucceeded
      : outcome.status == OutcomeStatus::kAborted ? EngineStatus::State::kAborted
                                                  : EngineStatus::State::kFailed;
  set_state(final_state, "", -1);
  if (L_ != nullptr) {
    c.phase = Phase::kDone;
    lua_sethook(L_, budget_hook, LUA_MASKCOUNT, 1);
    lua_close(L_);
    L_ = nullptr;
  }
  return outcome;
}

}  // namespace anguilla::mission
