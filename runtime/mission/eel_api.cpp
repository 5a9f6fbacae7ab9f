#include "runtime/mission/eel_api.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/sandbox.h"

namespace anguilla::mission {

int raise_context_error(lua_State* L) {
  MissionContext& c = MissionContext::from(L);
  lua_pushlstring(L, c.error_text.data(), c.error_text.size());
  return lua_error(L);
}

namespace {

enum class Step { kError, kYield, kDone };

/// The checks every waiting call makes before anything else. Sets error_text on failure.
bool may_wait_here(lua_State* L, MissionContext& c, const std::string& fn,
                   const std::string& where) {
  if (c.phase == Phase::kCollect) {
    c.error_text = fmt::format(
        "{}: {}: in a test file, motions belong inside test(\"name\", function() ... end)", where,
        fn);
    return false;
  }
  if (c.phase != Phase::kBody) {
    c.error_text = fmt::format("{}: {} is not allowed now (the mission is ending)", where, fn);
    return false;
  }
  if (L != c.body) {
    c.error_text = fmt::format(
        "{}: {}: motions run in the mission body only, not inside a coroutine of the mission's "
        "own (coroutine.create / coroutine.wrap)",
        where, fn);
    return false;
  }
  if (lua_isyieldable(L) == 0) {
    c.error_text = fmt::format(
        "{}: {} cannot be called here: Lua cannot wait for a motion inside a metamethod, an "
        "iterator, a table.sort comparator, a string.gsub callback or a module's top level",
        where, fn);
    return false;
  }
  return true;
}

/// Checks of a -p name the mission never declared, before the first motion.
bool parameters_known(MissionContext& c, const std::string& where) {
  if (c.moved) return true;
  const std::string unknown = c.params.unknown_message();
  if (unknown.empty()) return true;
  c.error_text = fmt::format("{}: {} (checked at the first motion, before anything moves)", where,
                             unknown);
  return false;
}

Step prepare_motion(lua_State* L, MotionKind kind) noexcept {
  MissionContext& c = MissionContext::from(L);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return Step::kError;
    }
    const std::string fn = motion_call_name(kind);
    const std::string where = lua_where(L, 1);
    if (c.phase == Phase::kAbort) {
      if (kind != MotionKind::kStop) {
        c.error_text = fmt::format(
            "{}: {} is not allowed in on_abort (the robot is being stopped; only eel.stop() "
            "is)",
            where, fn);
        return Step::kError;
      }
      c.record("call", {{"fn", fn}, {"where", where}, {"in", "on_abort"}});
      c.backend.stop("on_abort: eel.stop() at " + where);
      c.delivered = {};
      c.delivered.result = MotionResult{true, "", 0.0, 0.0, 0, 0.0};
      return Step::kDone;
    }
    if (!may_wait_here(L, c, fn, where)) return Step::kError;
    MotionCall call;
    const std::string error = parse_motion_call(L, kind, c.options.limits, call);
    if (!error.empty()) {
      c.error_text = where + ": " + error;
      c.record("call", {{"fn", fn}, {"args", lua_to_json(L, 1)}, {"where", where},
                        {"error", error}});
      return Step::kError;
    }
    if (!parameters_known(c, where)) return Step::kError;
    call.request.where = where;
    c.moved = true;
    c.pending = {true, false, call, fn, lua_to_json(L, 1)};
    c.delivered = {};
    c.record("call", {{"fn", fn}, {"args", c.pending.args}, {"where", where}});
    return Step::kYield;
  } catch (const std::exception& e) {
    c.error_text = fmt::format("{}: {}", motion_call_name(kind), e.what());
    return Step::kError;
  }
}

/// After the engine delivered: false (error_text set) if the call must raise.
bool finish_motion(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    const MissionContext::Pending& p = c.pending;
    if (!c.delivered.refused.empty()) {
      c.error_text = fmt::format("{}: {} refused by the runtime: {}", p.call.request.where, p.fn,
                                 c.delivered.refused);
      return false;
    }
    if (!c.delivered.result) {
      c.error_text = fmt::format("{}: {}: no result (engine error)", p.call.request.where, p.fn);
      return false;
    }
    const MotionResult& r = *c.delivered.result;
    if (!r.ok && p.call.raise_on_fail) {
      c.error_text = fmt::format(
          "{}: {} failed: {} (position error {} m, heading error {} rad; pass on_fail = "
          "\"return\" to handle it)",
          p.call.request.where, p.fn, r.reason.empty() ? "no reason given" : r.reason,
          format_number(r.position_error), format_number(r.heading_error));
      return false;
    }
    return true;
  } catch (const std::exception& e) {
    c.error_text = e.what();
    return false;
  }
}

int motion_continue(lua_State* L, int /*status*/, lua_KContext /*ctx*/) {
  if (!finish_motion(L)) return raise_context_error(L);
  push_motion_result(L, *MissionContext::from(L).delivered.result);
  return 1;
}

int l_motion(lua_State* L) {  // upvalue 1: the MotionKind
  const auto kind = static_cast<MotionKind>(lua_tointeger(L, lua_upvalueindex(1)));
  switch (prepare_motion(L, kind)) {
    case Step::kError:
      return raise_context_error(L);
    case Step::kDone:
      push_motion_result(L, *MissionContext::from(L).delivered.result);
      return 1;
    case Step::kYield:
      break;
  }
  return lua_yieldk(L, 0, 0, motion_continue);
}

bool fetch_state(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    if (lua_gettop(L) != 0) {
      c.error_text = where + ": eel.state() takes no arguments";
      return false;
    }
    c.state_scratch = c.backend.state();
    c.record("call", {{"fn", "eel.state"}, {"where", where}, {"result", to_json(c.state_scratch)}});
    return true;
  } catch (const std::exception& e) {
    c.error_text = fmt::format("{}: eel.state: the runtime failed: {}", where, e.what());
    return false;
  }
}

int l_state(lua_State* L) {
  if (!fetch_state(L)) return raise_context_error(L);
  push_eel_state(L, MissionContext::from(L).state_scratch);
  return 1;
}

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
    const double deadline = lua_isnil(L, 3) ? std::numeric_limits<double>::quiet_NaN()
                                            : lua_tonumber(L, 3);
    const double poll = lua_tonumber(L, 4);
    const double start = lua_tonumber(L, 6);
    const std::string where = lua_where(L, 1);
    const double now = c.now();
    if (condition) {
      c.delivered = {};
      c.delivered.result = MotionResult{true, "", 0.0, 0.0, 0, 0.0};
      c.record("step_end", {{"fn", "eel.wait_until"}, {"where", where}, {"ok", true},
                            {"waited_s", now - start}});
      return Step::kDone;
    }
    if (std::isfinite(deadline) && now >= deadline) {
      const std::string reason =
          fmt::format("timeout: the condition was still false after {} s", format_number(now - start));
      c.record("step_end", {{"fn", "eel.wait_until"}, {"where", where}, {"ok", false},
                            {"reason", reason}});
      if (lua_toboolean(L, 5)) {
        c.error_text = fmt::format("{}: eel.wait_until failed: {} (pass on_fail = \"return\" to "
                                   "handle it)",
                                   where, reason);
        return Step::kError;
      }
      c.delivered = {};
      c.delivered.result = MotionResult{false, reason, 0.0, 0.0, 0, 0.0};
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

void add_motion(lua_State* L, const char* name, MotionKind kind) {
  lua_pushinteger(L, static_cast<lua_Integer>(kind));
  lua_pushcclosure(L, l_motion, 1);
  lua_setfield(L, -2, name);
}

void set_number(lua_State* L, const char* name, double value) {
  lua_pushnumber(L, value);
  lua_setfield(L, -2, name);
}

}  // namespace

void install_eel_api(lua_State* L, const MotionLimits& limits) {
  lua_createtable(L, 0, 12);
  add_motion(L, "forward", MotionKind::kForward);
  add_motion(L, "turn", MotionKind::kTurn);
  add_motion(L, "parallel", MotionKind::kParallel);
  add_motion(L, "hold", MotionKind::kHold);
  add_motion(L, "stop", MotionKind::kStop);
  add_motion(L, "go_to", MotionKind::kGoTo);
  add_motion(L, "wait", MotionKind::kWait);
  lua_pushcfunction(L, l_wait_until);
  lua_setfield(L, -2, "wait_until");
  lua_pushcfunction(L, l_state);
  lua_setfield(L, -2, "state");
  lua_createtable(L, 0, 7);
  set_number(L, "forward", limits.max_forward_m);
  set_number(L, "turn", limits.max_turn_rad);
  set_number(L, "parallel", limits.max_parallel_m);
  set_number(L, "hold", limits.max_hold_s);
  lua_pushinteger(L, limits.max_periods);
  lua_setfield(L, -2, "periods");
  set_number(L, "timeout", limits.max_timeout_s);
  set_number(L, "go_to", limits.max_go_to_m);
  make_read_only(L, "eel.limits");
  lua_setfield(L, -2, "limits");
  make_read_only(L, "eel");
  set_reserved_global(L, "eel");
}

}  // namespace anguilla::mission
