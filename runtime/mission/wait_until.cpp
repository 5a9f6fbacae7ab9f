// eel.wait_until: polls a condition between short waits, as a chain of continuations (the
// condition may itself call motions, so it runs with lua_callk).
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/eel_api.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/motion_calls.h"

namespace anguilla::mission {

namespace {

using motion_calls::finish_motion;
using motion_calls::may_wait_here;
using motion_calls::parameters_known;
using motion_calls::Step;

// eel.wait_until(fn, {timeout=, poll=, on_fail=}). The stack of the call keeps its state:
// 1 fn, 2 options, 3 deadline (mission time or nil), 4 poll [s], 5 raise on timeout, 6 start.

struct WaitUntilArgs {
  double timeout = std::numeric_limits<double>::quiet_NaN();
  double poll = 0.1;
  bool raise = true;
  double start = 0.0;
};
thread_local WaitUntilArgs tl_wait_until;

bool prepare_wait_until(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  try {
    const std::string where = lua_where(L, 1);
    const std::string fn = "eel.wait_until";
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    if (!may_wait_here(L, c, fn, where)) return false;
    auto fail = [&](const std::string& why) {
      c.error_text = fmt::format("{}: {}: {}", where, fn, why);
      c.record("call", {{"fn", fn}, {"where", where}, {"error", why}});
      return false;
    };
    if (lua_gettop(L) > 2) return fail("takes (fn, {timeout=, poll=, on_fail=})");
    if (lua_type(L, 1) != LUA_TFUNCTION) {
      return fail("the condition must be a function (got " + describe_value(L, 1) + ")");
    }
    WaitUntilArgs a;
    if (!lua_isnoneornil(L, 2)) {
      if (lua_type(L, 2) != LUA_TTABLE) {
        return fail("the options must be a table {timeout=, poll=, on_fail=} (got " +
                    describe_value(L, 2) + ")");
      }
      lua_pushnil(L);
      while (lua_next(L, 2) != 0) {
        const std::string key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "";
        const std::string value = describe_value(L, -1);
        const bool number = lua_type(L, -1) == LUA_TNUMBER;
        const double v = number ? lua_tonumber(L, -1) : 0.0;
        lua_pop(L, 1);
        if (key == "on_fail") {
          if (value != "\"error\"" && value != "\"return\"") {
            lua_pop(L, 1);
            return fail("on_fail=" + value + " must be \"error\" or \"return\"");
          }
          a.raise = value == "\"error\"";
          continue;
        }
        if (key != "timeout" && key != "poll") {
          lua_pop(L, 1);
          return fail("unknown option " + (key.empty() ? value : "'" + key + "'") +
                      " (expected timeout, poll, on_fail)");
        }
        if (!number || !std::isfinite(v)) {
          lua_pop(L, 1);
          return fail(key + "=" + value + " must be a finite number");
        }
        if (key == "timeout") {
          if (v <= 0.0 || v > c.options.limits.max_timeout_s) {
            lua_pop(L, 1);
            return fail(fmt::format("timeout={} is out of range: 0 < timeout <= {} s", value,
                                    c.options.limits.max_timeout_s));
          }
          a.timeout = v;
        } else {
          if (v < 0.01 || v > 60.0) {
            lua_pop(L, 1);
            return fail("poll=" + value + " is out of range: 0.01 <= poll <= 60 s");
          }
          a.poll = v;
        }
      }
    }
    if (!parameters_known(c, where)) return false;
    c.moved = true;
    a.start = c.now();
    tl_wait_until = a;
    c.pending.call.request.where = where;
    c.pending.fn = fn;
    c.record("call", {{"fn", fn}, {"args", lua_to_json(L, 2)}, {"where", where}});
    return true;
  } catch (const std::exception& e) {
    c.error_text = e.what();
    return false;
  }
}

/// One check of the condition's value: kDone (result in delivered), kYield (a wait slice is
/// pending) or kError.
Step wait_until_step(lua_State* L, bool condition) noexcept {
  MissionContext& c = MissionContext::from(L);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return Step::kError;
    }
    const double deadline =
        lua_isnil(L, 3) ? std::numeric_limits<double>::quiet_NaN() : lua_tonumber(L, 3);
    const double poll = lua_tonumber(L, 4);
    const double start = lua_tonumber(L, 6);
    const std::string where = lua_where(L, 1);
    const double now = c.now();
    if (condition) {
      c.delivered = {};
      c.delivered.result = MotionResult{true, "", 0.0, 0.0, 0, 0.0, {}, {}};
      c.record(
          "step_end",
          {{"fn", "eel.wait_until"}, {"where", where}, {"ok", true}, {"waited_s", now - start}});
      return Step::kDone;
    }
    if (std::isfinite(deadline) && now >= deadline) {
      const std::string reason = fmt::format("timeout: the condition was still false after {} s",
                                             format_number(now - start));
      c.record("step_end",
               {{"fn", "eel.wait_until"}, {"where", where}, {"ok", false}, {"reason", reason}});
      if (lua_toboolean(L, 5)) {
        c.error_text = fmt::format(
            "{}: eel.wait_until failed: {} (pass on_fail = \"return\" to "
            "handle it)",
            where, reason);
        return Step::kError;
      }
      c.delivered = {};
      c.delivered.result = MotionResult{false, reason, 0.0, 0.0, 0, 0.0, {}, {}};
      return Step::kDone;
    }
    double slice = poll;
    if (std::isfinite(deadline)) slice = std::max(1e-3, std::min(poll, deadline - now));
    MotionCall call;
    call.request.kind = MotionKind::kWait;
    call.request.seconds = slice;
    call.request.where = where;
    c.pending = {true, true, call, "eel.wait_until", nullptr};
    c.delivered = {};
    return Step::kYield;
  } catch (const std::exception& e) {
    c.error_text = e.what();
    return Step::kError;
  }
}

int wait_until_check(lua_State* L, int status, lua_KContext ctx);

int wait_until_poll(lua_State* L, int /*status*/, lua_KContext /*ctx*/) {
  lua_settop(L, 6);
  lua_pushvalue(L, 1);
  lua_callk(L, 0, 1, 0, wait_until_check);
  return wait_until_check(L, LUA_OK, 0);
}

int wait_until_resume(lua_State* L, int /*status*/, lua_KContext /*ctx*/) {
  if (!finish_motion(L)) return raise_context_error(L);
  return wait_until_poll(L, LUA_OK, 0);
}

int wait_until_check(lua_State* L, int /*status*/, lua_KContext /*ctx*/) {
  const bool condition = lua_toboolean(L, 7) != 0;
  lua_settop(L, 6);
  switch (wait_until_step(L, condition)) {
    case Step::kError:
      return raise_context_error(L);
    case Step::kDone:
      push_motion_result(L, *MissionContext::from(L).delivered.result);
      return 1;
    case Step::kYield:
      break;
  }
  return lua_yieldk(L, 0, 0, wait_until_resume);
}

}  // namespace

int l_wait_until(lua_State* L) {
  if (!prepare_wait_until(L)) return raise_context_error(L);
  const WaitUntilArgs a = tl_wait_until;  // trivially destructible
  lua_settop(L, 2);
  if (std::isfinite(a.timeout)) {
    lua_pushnumber(L, a.start + a.timeout);
  } else {
    lua_pushnil(L);
  }
  lua_pushnumber(L, a.poll);
  lua_pushboolean(L, a.raise ? 1 : 0);
  lua_pushnumber(L, a.start);
  return wait_until_poll(L, LUA_OK, 0);
}

}  // namespace anguilla::mission
