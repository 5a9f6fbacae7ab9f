#include "runtime/mission/engine.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/eel_api.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_api.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/sandbox.h"
#include "runtime/mission/test_api.h"

namespace anguilla::mission {

const char* to_string(OutcomeStatus status) {
  switch (status) {
    case OutcomeStatus::kCompleted:
      return "completed";
    case OutcomeStatus::kFailed:
      return "failed";
    case OutcomeStatus::kAborted:
      return "aborted";
  }
  return "?";
}

const char* to_string(EngineStatus::State state) {
  switch (state) {
    case EngineStatus::State::kIdle:
      return "idle";
    case EngineStatus::State::kRunning:
      return "running";
    case EngineStatus::State::kPaused:
      return "paused";
    case EngineStatus::State::kSucceeded:
      return "succeeded";
    case EngineStatus::State::kFailed:
      return "failed";
    case EngineStatus::State::kAborted:
      return "aborted";
  }
  return "?";
}

namespace {

constexpr std::size_t kMaxMissionBytes = 4 << 20;
constexpr const char* kBodyKey = "anguilla.body";
constexpr const char* kTestBodyKey = "anguilla.test_body";
constexpr const char* kHandlerKey = "anguilla.handler";

/// The count hook: budgets and abort requests. Once the mission must die it raises at every
/// instruction, call and return, so no pcall or xpcall handler can run on.
void budget_hook(lua_State* L, lua_Debug* ar) {
  MissionContext& c = MissionContext::from(L);
  if (ar->event == LUA_HOOKCOUNT && !c.kill.active) {
    c.meter.add_instructions(static_cast<std::uint64_t>(lua_gethookcount(L)));
  }
  if (c.must_die(L, ar)) {
    lua_sethook(L, budget_hook, LUA_MASKCOUNT | LUA_MASKCALL | LUA_MASKRET, 1);
    lua_pushlstring(L, c.kill.reason.data(), c.kill.reason.size());
    lua_error(L);
  }
}

int on_panic(lua_State* L) {
  const char* message = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "?";
  std::fprintf(stderr, "anguilla mission: Lua panic (unprotected error): %s\n", message);
  try {
    MissionContext::from(L).backend.quick_stop(std::string("Lua panic: ") + message);
  } catch (...) {
  }
  std::abort();
}

struct SetupArgs {
  SandboxConfig sandbox;
  const MotionLimits* limits = nullptr;
  bool test_api = false;
  const std::string* text = nullptr;
  std::string chunkname;
  bool syntax_error = false;
  lua_State* body = nullptr;
};

int setup_fn(lua_State* L) {
  auto* a = static_cast<SetupArgs*>(lua_touserdata(L, 1));
  open_sandbox(L, a->sandbox);
  install_eel_api(L, *a->limits);
  install_mission_api(L);
  if (a->test_api) install_test_api(L);
  if (load_mission_chunk(L, a->text->data(), a->text->size(), a->chunkname.c_str()) != LUA_OK) {
    a->syntax_error = true;
    return lua_error(L);
  }
  lua_State* body = lua_newthread(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kBodyKey);
  lua_xmove(L, body, 1);
  a->body = body;
  return 0;
}

struct ThreadArgs {
  std::size_t index = 0;     ///< 1-based entry of the list
  const char* reason = nullptr;
  lua_State* thread = nullptr;
  std::size_t count = 0;
};

int count_handlers_fn(lua_State* L) {
  auto* a = static_cast<ThreadArgs*>(lua_touserdata(L, 1));
  push_abort_handlers(L);
  a->count = lua_rawlen(L, -1);
  return 0;
}

int start_handler_fn(lua_State* L) {
  auto* a = static_cast<ThreadArgs*>(lua_touserdata(L, 1));
  lua_State* thread = lua_newthread(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kHandlerKey);
  push_abort_handlers(L);
  lua_rawgeti(L, -1, static_cast<lua_Integer>(a->index));
  lua_pushstring(L, a->reason);
  lua_xmove(L, thread, 2);
  a->thread = thread;
  return 0;
}

int start_test_fn(lua_State* L) {
  auto* a = static_cast<ThreadArgs*>(lua_touserdata(L, 1));
  push_registered_tests(L);
  if (lua_rawgeti(L, -1, static_cast<lua_Integer>(a->index)) != LUA_TTABLE) return 0;
  lua_State* thread = lua_newthread(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kTestBodyKey);
  lua_getfield(L, -1, "fn");
  lua_xmove(L, thread, 1);
  a->thread = thread;
  return 0;
}

int collect_garbage_fn(lua_State* L) {
  lua_gc(L, LUA_GCCOLLECT);
  return 0;
}

struct Described {
  std::string message;
  std::string traceback;
};

int describe_fn(lua_State* L) {
  auto* thread = static_cast<lua_State*>(lua_touserdata(L, 1));
  auto* out = static_cast<Described*>(lua_touserdata(L, 2));
  try {
    if (lua_type(thread, -1) == LUA_TSTRING) {
      std::size_t n = 0;
      const char* s = lua_tolstring(thread, -1, &n);
      out->message.assign(s, n);
    } else if (lua_type(thread, -1) == LUA_TNUMBER) {
      out->message = format_number(lua_tonumber(thread, -1));
    } else {
      out->message = std::string("(error object is a ") +
                     lua_typename(thread, lua_type(thread, -1)) + " value)";
    }
  } catch (...) {
  }
  luaL_traceback(L, thread, nullptr, 0);
  try {
    out->traceback = lua_tostring(L, -1);
  } catch (...) {
  }
  return 0;
}

/// Splits "file.lua:12: message" into ("file.lua:12", "message"). An error re-raised on its
/// way out (coroutine.wrap prefixes its caller's position) keeps the innermost position:
/// "a.lua:13: a.lua:9: why" gives ("a.lua:9", "why").
bool split_where(const std::string& message, std::string& where, std::string& rest) {
  static const std::regex kPrefix(R"(^([^\s:][^:\n]*):(\d+): ([\s\S]*)$)");
  std::smatch m;
  if (!std::regex_match(message, m, kPrefix)) return false;
  where = m[1].str() + ":" + m[2].str();
  rest = m[3].str();
  std::string inner_where, inner_rest;
  if (split_where(rest, inner_where, inner_rest)) {
    where = inner_where;
    rest = inner_rest;
  }
  return true;
}

nlohmann::json budgets_json(const Budgets& b) {
  return {{"instructions", b.instructions},         {"wall_s", b.wall_s},
          {"memory_bytes", b.memory_bytes},         {"pattern_steps", b.pattern_steps},
          {"abort_instructions", b.abort_instructions}, {"abort_wall_s", b.abort_wall_s},
          {"abort_memory_bytes", b.abort_memory_bytes}};
}

}  // namespace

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
    if (end_.set) status_.last_error = end_.where.empty() ? end_.reason : end_.where + ": " + end_.reason;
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

void MissionEngine::end_with(OutcomeStatus status, std::string reason, std::string where,
                             std::string traceback) {
  if (end_.set) return;
  end_ = {true, status, std::move(reason), std::move(where), std::move(traceback)};
  ctx_->record("error", {{"status", to_string(status)},
                         {"message", end_.reason},
                         {"where", end_.where},
                         {"traceback", end_.traceback}});
}

int MissionEngine::protected_call(int (*fn)(lua_State*), void* data) {
  lua_pushcfunction(L_, fn);
  lua_pushlightuserdata(L_, data);
  const int status = lua_pcall(L_, 1, 0, 0);
  if (status != LUA_OK) {
    protected_error_ = lua_type(L_, -1) == LUA_TSTRING ? lua_tostring(L_, -1)
                                                      : "(error object is not a string)";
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
      throw std::invalid_argument(fmt::format("wait_slice_s must be in (0, 10] s (got {})",
                                              options_.wait_slice_s));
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
      end_with(OutcomeStatus::kFailed,
               fmt::format("cannot open the mission file '{}': {}", options_.path,
                           std::strerror(errno)),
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
    end_with(c.kill.status, c.kill.reason, c.kill.where.empty() || c.kill.where == "?" ? where
                                                                                     : c.kill.where,
             d.traceback);
  } else {
    end_with(OutcomeStatus::kFailed, reason, where, d.traceback);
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
                "in the on_abort handlers");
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
    c.record("abort_handler", {{"index", i},
                               {"ok", error.empty()},
                               {"error", error},
                               {"where", where}});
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
               fmt::format("test number {} is not defined (the file defines {} tests)",
                           args.index, c.test_names.size()),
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
