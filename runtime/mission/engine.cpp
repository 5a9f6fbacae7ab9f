#include "runtime/mission/engine.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/engine_steps.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"

namespace anguilla::mission {

using namespace engine_steps;

MissionEngine::MissionEngine(MissionOptions options, MissionBackend& backend,
                             Transcript* transcript)
    : options_(std::move(options)),
      backend_(backend),
      transcript_(transcript),
      ctx_(std::make_unique<MissionContext>(options_, backend_, transcript_)) {
  status_.mission = ctx_->mission_name;
}

MissionEngine::~MissionEngine() {
  if (L_ != nullptr) {
    ctx_->phase = Phase::kDone;
    lua_sethook(L_, budget_hook, LUA_MASKCOUNT, 1);
    lua_close(L_);
  }
}

void MissionEngine::request_pause() {
  {
    std::lock_guard<std::mutex> lock(ctx_->requests.mutex);
    ctx_->requests.pause = true;
  }
  ctx_->requests.changed.notify_all();
}

void MissionEngine::request_resume() {
  {
    std::lock_guard<std::mutex> lock(ctx_->requests.mutex);
    ctx_->requests.pause = false;
  }
  ctx_->requests.changed.notify_all();
}

void MissionEngine::request_abort(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(ctx_->requests.mutex);
    if (!ctx_->requests.abort) {
      ctx_->requests.abort_reason = reason.empty() ? "abort requested" : reason;
    }
    ctx_->requests.abort = true;
  }
  ctx_->requests.changed.notify_all();
}

void MissionEngine::quick_stop(const std::string& reason) {
  bool first = false;
  {
    std::lock_guard<std::mutex> lock(ctx_->requests.mutex);
    first = !ctx_->requests.quick_stop;
    if (first) ctx_->requests.quick_stop_reason = reason.empty() ? "quick stop requested" : reason;
    ctx_->requests.quick_stop = true;
  }
  ctx_->requests.changed.notify_all();
  if (first) {
    try {
      backend_.quick_stop(reason);
    } catch (...) {
    }
  }
}

void MissionEngine::set_status_listener(std::function<void(const EngineStatus&)> listener) {
  std::lock_guard<std::mutex> lock(status_mutex_);
  listener_ = std::move(listener);
}

EngineStatus MissionEngine::status() const {
  std::lock_guard<std::mutex> lock(status_mutex_);
  return status_;
}

void MissionEngine::set_state(EngineStatus::State state, const std::string& primitive, int step) {
  EngineStatus copy;
  std::function<void(const EngineStatus&)> listener;
  {
    std::lock_guard<std::mutex> lock(status_mutex_);
    status_.state = state;
    status_.primitive = primitive;
    if (step >= 0) status_.step = step;
    if (end_.set)
      status_.last_error = end_.where.empty() ? end_.reason : end_.where + ": " + end_.reason;
    copy = status_;
    listener = listener_;
  }
  if (listener) {
    try {
      listener(copy);
    } catch (...) {
    }
  }
}

int MissionEngine::protected_call(int (*fn)(lua_State*), void* data) {
  lua_pushcfunction(L_, fn);
  lua_pushlightuserdata(L_, data);
  const int status = lua_pcall(L_, 1, 0, 0);
  if (status != LUA_OK) {
    protected_error_ =
        lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1) : "(error object is not a string)";
    lua_pop(L_, 1);
  }
  return status;
}

bool MissionEngine::prepare() {
  try {
    options_.budgets.validate();
    options_.limits.validate();
    if (!std::isfinite(options_.wait_slice_s) || options_.wait_slice_s <= 0.0 ||
        options_.wait_slice_s > 10.0) {
      throw std::invalid_argument(
          fmt::format("wait_slice_s must be in (0, 10] s (got {})", options_.wait_slice_s));
    }
  } catch (const std::invalid_argument& e) {
    end_with(OutcomeStatus::kFailed, e.what(), "");
    return false;
  }
  if (!options_.source.empty()) {
    source_ = options_.source;
  } else {
    std::ifstream in(options_.path, std::ios::binary);
    if (!in) {
      end_with(
          OutcomeStatus::kFailed,
          fmt::format("cannot open the mission file '{}': {}", options_.path, std::strerror(errno)),
          "");
      return false;
    }
    std::ostringstream text;
    text << in.rdbuf();
    source_ = text.str();
    if (source_.size() > kMaxMissionBytes) {
      end_with(OutcomeStatus::kFailed,
               fmt::format("the mission file '{}' is larger than 4 MiB", options_.path), "");
      return false;
    }
  }
  L_ = lua_newstate(&MemoryBudget::allocate, &ctx_->memory);
  if (L_ == nullptr) {
    end_with(OutcomeStatus::kFailed, "cannot create a Lua state (memory budget too small?)", "");
    return false;
  }
  ctx_->attach(L_);
  ctx_->main = L_;
  lua_atpanic(L_, on_panic);
  lua_sethook(L_, budget_hook, LUA_MASKCOUNT, kHookInterval);
  SetupArgs args;
  args.sandbox = {options_.lib_dir, options_.budgets.pattern_steps};
  args.limits = &options_.limits;
  args.test_api = options_.test_api || options_.tests.has_value();
  args.text = &source_;
  args.chunkname = "@" + ctx_->mission_name;
  if (protected_call(setup_fn, &args) != LUA_OK) {
    if (args.syntax_error) {
      std::string where, rest;
      if (split_where(protected_error_, where, rest)) {
        end_with(OutcomeStatus::kFailed, "syntax error: " + rest, where);
      } else {
        end_with(OutcomeStatus::kFailed, protected_error_, "");
      }
    } else if (ctx_->memory.refused()) {
      end_with(OutcomeStatus::kFailed,
               fmt::format("memory budget exceeded while building the sandbox (cap {})",
                           format_bytes(ctx_->memory.cap())),
               "");
    } else {
      end_with(OutcomeStatus::kFailed, "building the sandbox failed: " + protected_error_, "");
    }
    return false;
  }
  body_ = args.body;
  return true;
}

bool MissionEngine::end_by_request(const std::string& where) {
  if (ctx_->requests.quick_stop) {
    end_with(OutcomeStatus::kAborted, "quick stop: " + ctx_->requests.reason_of_quick_stop(),
             where);
  } else {
    end_with(OutcomeStatus::kAborted, "aborted: " + ctx_->requests.reason_of_abort(), where);
  }
  return false;
}

bool MissionEngine::pause_if_requested(bool moving) {
  ControlRequests& r = ctx_->requests;
  if (!r.pause || r.abort || r.quick_stop) return true;
  if (moving) backend_.pause();
  ctx_->record("control", {{"event", "pause"}, {"moving", moving}});
  set_state(EngineStatus::State::kPaused, ctx_->pending.fn, -1);
  {
    std::unique_lock<std::mutex> lock(r.mutex);
    r.changed.wait(lock, [&] { return !r.pause || r.abort || r.quick_stop; });
  }
  if (r.abort || r.quick_stop) return false;
  if (moving) backend_.resume();
  ctx_->record("control", {{"event", "resume"}, {"moving", moving}});
  set_state(EngineStatus::State::kRunning, ctx_->pending.fn, -1);
  return true;
}

nlohmann::json MissionEngine::state_json() {
  if (transcript_ == nullptr) return nullptr;
  return to_json(backend_.state());
}

bool MissionEngine::perform_motion() {
  MissionContext& c = *ctx_;
  const MissionContext::Pending& p = c.pending;
  const std::string& where = p.call.request.where;
  try {
    if (!pause_if_requested(false)) return end_by_request(where);
    if (c.requests.abort || c.requests.quick_stop) return end_by_request(where);
    const int step = c.steps;
    if (!p.internal) {
      set_state(EngineStatus::State::kRunning, to_string(p.call.request.kind), step);
      c.record("step_start", {{"step", step},
                              {"fn", p.fn},
                              {"request", to_json(p.call.request)},
                              {"state", state_json()}});
    }
    std::uint64_t id = 0;
    try {
      id = backend_.start_motion(p.call.request);
    } catch (const std::invalid_argument& e) {
      c.delivered.refused = e.what();
      c.record("step_end", {{"step", step}, {"fn", p.fn}, {"refused", c.delivered.refused}});
      return true;
    }
    if (!p.internal) ++c.steps;
    for (;;) {
      if (c.requests.abort || c.requests.quick_stop) return end_by_request(where);
      if (!pause_if_requested(true)) return end_by_request(where);
      std::optional<MotionResult> result = backend_.wait_motion(id, options_.wait_slice_s);
      if (result) {
        c.delivered.result = *result;
        break;
      }
    }
    if (!p.internal) {
      c.record("step_end", {{"step", step},
                            {"fn", p.fn},
                            {"result", to_json(*c.delivered.result)},
                            {"state", state_json()}});
      set_state(EngineStatus::State::kRunning, "", step);
    }
    return true;
  } catch (const std::exception& e) {
    end_with(OutcomeStatus::kFailed, fmt::format("the runtime failed in {}: {}", p.fn, e.what()),
             where);
    return false;
  }
}

bool MissionEngine::drive(lua_State* thread) {
  MissionContext& c = *ctx_;
  for (;;) {
    c.meter.begin(options_.budgets.instructions, options_.budgets.wall_s,
                  "since the last motion call");
    int results = 0;
    c.running = thread;
    const int status = lua_resume(thread, L_, 0, &results);
    if (status == LUA_OK || status == LUA_YIELD) lua_pop(thread, results);
    if (status == LUA_OK) {
      if (c.must_die(thread, nullptr)) {  // e.g. a memory error the mission caught
        end_with(c.kill.status, c.kill.reason, c.kill.where);
        return false;
      }
      return true;
    }
    if (status == LUA_YIELD) {
      if (!c.pending.active) {
        std::string where = lua_where(thread, 0);
        end_with(OutcomeStatus::kFailed,
                 "coroutine.yield() reached the mission body: only motions may suspend it (use "
                 "coroutine.wrap for coroutines of your own)",
                 where == "?" ? "" : where);
        return false;
      }
      c.pending.active = false;
      if (!perform_motion()) return false;
      continue;
    }
    describe_error(thread, status);
    return false;
  }
}

MissionOutcome MissionEngine::run() {
  if (ran_) throw std::logic_error("MissionEngine::run: a mission engine runs once");
  ran_ = true;
  MissionContext& c = *ctx_;
  nlohmann::json params = nlohmann::json::object();
  for (const auto& [name, value] : options_.params) params[name] = value;
  c.record("mission", {{"event", "start"},
                       {"path", options_.path},
                       {"name", c.mission_name},
                       {"params", params},
                       {"lib_dir", options_.lib_dir},
                       {"budgets", budgets_json(options_.budgets)},
                       {"test_api", options_.test_api || options_.tests.has_value()}});
  set_state(EngineStatus::State::kRunning, "", 0);
  if (!prepare()) return finish();
  if (c.requests.abort || c.requests.quick_stop) {
    end_by_request("");
    return finish();
  }
  c.body = body_;
  c.phase = options_.tests ? Phase::kCollect : Phase::kBody;
  if (!drive(body_)) return finish();
  if (options_.tests && options_.tests->index) {
    const std::string unknown = c.params.unknown_message();
    if (!unknown.empty()) {
      end_with(OutcomeStatus::kFailed, unknown, "");
      return finish();
    }
    ThreadArgs args;
    args.index = *options_.tests->index + 1;
    if (protected_call(start_test_fn, &args) != LUA_OK || args.thread == nullptr) {
      end_with(OutcomeStatus::kFailed,
               fmt::format("test number {} is not defined (the file defines {} tests)", args.index,
                           c.test_names.size()),
               "");
      return finish();
    }
    test_body_ = args.thread;
    c.body = test_body_;
    c.phase = Phase::kBody;
    if (!drive(test_body_)) return finish();
  }
  if (!c.moved) {
    const std::string unknown = c.params.unknown_message();
    if (!unknown.empty()) end_with(OutcomeStatus::kFailed, unknown, "");
  }
  return finish();
}

MissionOutcome run_mission(const MissionOptions& options, MissionBackend& backend,
                           Transcript* transcript) {
  MissionEngine engine(options, backend, transcript);
  return engine.run();
}

}  // namespace anguilla::mission
