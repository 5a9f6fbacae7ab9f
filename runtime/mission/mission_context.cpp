#include "runtime/mission/mission_context.h"

#include <cmath>
#include <filesystem>
#include <limits>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/lua_values.h"

namespace anguilla::mission {

std::string ControlRequests::reason_of_abort() {
  std::lock_guard<std::mutex> lock(mutex);
  return abort_reason;
}

std::string ControlRequests::reason_of_quick_stop() {
  std::lock_guard<std::mutex> lock(mutex);
  return quick_stop_reason;
}

MissionContext::MissionContext(const MissionOptions& options_, MissionBackend& backend_,
                               Transcript* transcript_)
    : options(options_),
      backend(backend_),
      transcript(transcript_),
      mission_name(options_.path.empty()
                       ? std::string("mission.lua")
                       : std::filesystem::path(options_.path).filename().string()),
      memory(options_.budgets.memory_bytes),
      params(options_.params) {
  memory.set_refusal_hook(
      [](void* self) {
        auto* c = static_cast<MissionContext*>(self);
        if (c->running == nullptr || !c->memory_where.empty()) return;
        try {
          c->memory_where = lua_where(c->running, 0);  // reads the call stack only
          if (c->memory_where == "?") c->memory_where.clear();
        } catch (...) {
        }
      },
      this);
}

MissionContext& MissionContext::from(lua_State* L) {
  return **static_cast<MissionContext**>(lua_getextraspace(L));
}

void MissionContext::attach(lua_State* L) {
  *static_cast<MissionContext**>(lua_getextraspace(L)) = this;
}

void MissionContext::begin_kill(OutcomeStatus status, std::string reason,
                                std::string where) noexcept {
  if (kill.active) return;
  try {
    kill.status = status;
    kill.reason = std::move(reason);
    kill.where = std::move(where);
  } catch (...) {
  }
  kill.active = true;
}

bool MissionContext::must_die(lua_State* L, lua_Debug* ar) noexcept {
  if (kill.active) return true;
  try {
    auto where = [&]() -> std::string {
      if (ar != nullptr && lua_getinfo(L, "Sl", ar) != 0 && ar->currentline > 0) {
        return fmt::format("{}:{}", ar->short_src, ar->currentline);
      }
      return lua_where(L, 0);
    };
    if (phase == Phase::kDone) {
      begin_kill(OutcomeStatus::kFailed, "the mission has ended (Lua code ran while closing)",
                 where());
    } else if (requests.quick_stop.load()) {
      begin_kill(OutcomeStatus::kAborted, "quick stop: " + requests.reason_of_quick_stop(),
                 where());
    } else if (phase != Phase::kAbort && requests.abort.load()) {
      begin_kill(OutcomeStatus::kAborted, "aborted: " + requests.reason_of_abort(), where());
    } else if (memory.refused()) {
      const std::string at = memory_where.empty() ? where() : memory_where;
      begin_kill(OutcomeStatus::kFailed,
                 fmt::format("memory budget exceeded{}: the Lua heap reached its cap of {} (an "
                             "allocation of {} was refused; budgets.{})",
                             phase == Phase::kAbort ? " in on_abort" : "",
                             format_bytes(memory.cap()), format_bytes(memory.refused_request()),
                             phase == Phase::kAbort ? "abort_memory_bytes" : "memory_bytes"),
                 at);
    } else if (auto why = meter.exceeded()) {
      begin_kill(OutcomeStatus::kFailed, *why, where());
    }
  } catch (...) {
    begin_kill(OutcomeStatus::kFailed, "out of memory in the mission engine", "");
  }
  return kill.active;
}

double MissionContext::now() noexcept {
  try {
    return backend.now();
  } catch (...) {
    return std::numeric_limits<double>::quiet_NaN();
  }
}

void MissionContext::record(std::string_view kind, nlohmann::json fields) noexcept {
  if (transcript == nullptr) return;
  try {
    const double t = now();
    if (std::isfinite(t) && !fields.contains("t")) fields["t"] = t;
    transcript->write(kind, fields);
  } catch (...) {
  }
}

void MissionContext::log(const std::string& level, std::string message,
                         const std::string& where) noexcept {
  try {
    constexpr std::size_t kMaxLog = 2000;
    if (message.size() > kMaxLog) {
      message.resize(kMaxLog);
      message += "... (truncated)";
    }
    record("log", {{"level", level}, {"message", message}, {"where", where}});
    if (log_lines.size() < 1000) log_lines.push_back("[" + level + "] " + message);
    backend.log(level, message, where);
  } catch (...) {
  }
}

}  // namespace anguilla::mission
