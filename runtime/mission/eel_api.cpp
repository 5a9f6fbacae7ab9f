#include "runtime/mission/eel_api.h"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/motion_calls.h"
#include "runtime/mission/sandbox.h"

namespace anguilla::mission {

int raise_context_error(lua_State* L) {
  MissionContext& c = MissionContext::from(L);
  lua_pushlstring(L, c.error_text.data(), c.error_text.size());
  return lua_error(L);
}

namespace motion_calls {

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

bool parameters_known(MissionContext& c, const std::string& where) {
  if (c.moved) return true;
  const std::string unknown = c.params.unknown_message();
  if (unknown.empty()) return true;
  c.error_text =
      fmt::format("{}: {} (checked at the first motion, before anything moves)", where, unknown);
  return false;
}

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

}  // namespace motion_calls

namespace {

using motion_calls::finish_motion;
using motion_calls::may_wait_here;
using motion_calls::parameters_known;
using motion_calls::Step;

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
      c.delivered.result = MotionResult{true, "", 0.0, 0.0, 0, 0.0, {}, {}};
      return Step::kDone;
    }
    if (!may_wait_here(L, c, fn, where)) return Step::kError;
    MotionCall call;
    const std::string error = parse_motion_call(L, kind, c.options.limits, call);
    if (!error.empty()) {
      c.error_text = where + ": " + error;
      c.record("call",
               {{"fn", fn}, {"args", lua_to_json(L, 1)}, {"where", where}, {"error", error}});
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