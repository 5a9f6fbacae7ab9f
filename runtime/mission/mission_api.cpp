#include "runtime/mission/mission_api.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/eel_api.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/sandbox.h"

namespace anguilla::mission {

namespace {

constexpr const char* kAbortHandlersKey = "anguilla.on_abort";
constexpr lua_Unsigned kMaxAbortHandlers = 32;

bool declare_param(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    auto fail = [&](const std::string& why) {
      c.error_text = where + ": " + why;
      c.record("call", {{"fn", "mission.param"}, {"where", where}, {"error", why}});
      return false;
    };
    if (lua_type(L, 1) != LUA_TSTRING) {
      return fail("mission.param(name, default, {min=, max=}): the name must be a string (got " +
                  describe_value(L, 1) + ")");
    }
    const std::string name = lua_tostring(L, 1);
    if (lua_gettop(L) > 3)
      return fail("mission.param('" + name + "') takes (name, default, {min=, max=})");
    ParamValue default_value;
    switch (lua_type(L, 2)) {
      case LUA_TNUMBER:
        default_value = lua_isinteger(L, 2) ? ParamValue::integer_value(lua_tointeger(L, 2))
                                            : ParamValue::number_value(lua_tonumber(L, 2));
        break;
      case LUA_TBOOLEAN:
        default_value = ParamValue::boolean_value(lua_toboolean(L, 2) != 0);
        break;
      case LUA_TSTRING:
        default_value = ParamValue::string_value(lua_tostring(L, 2));
        break;
      default:
        return fail("mission.param('" + name +
                    "'): the default must be a number, a boolean or a string (got " +
                    describe_value(L, 2) + ")");
    }
    ParamRange range;
    if (!lua_isnoneornil(L, 3)) {
      if (lua_type(L, 3) != LUA_TTABLE) {
        return fail("mission.param('" + name +
                    "'): the options must be a table {min=, max=} (got " + describe_value(L, 3) +
                    ")");
      }
      lua_pushnil(L);
      while (lua_next(L, 3) != 0) {
        const std::string key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "";
        const std::string value = describe_value(L, -1);
        const bool number = lua_type(L, -1) == LUA_TNUMBER;
        const double v = number ? lua_tonumber(L, -1) : 0.0;
        lua_pop(L, 1);
        if (key != "min" && key != "max") {
          lua_pop(L, 1);
          return fail("mission.param('" + name + "'): unknown option " +
                      (key.empty() ? value : "'" + key + "'") + " (expected min, max)");
        }
        if (!number || !std::isfinite(v)) {
          lua_pop(L, 1);
          return fail("mission.param('" + name + "'): " + key + "=" + value +
                      " must be a finite number");
        }
        (key == "min" ? range.min : range.max) = v;
      }
    }
    if (c.moved) {
      return fail("mission.param('" + name +
                  "') after the first motion: declare parameters at the top of the mission, so "
                  "-p names are checked before anything moves");
    }
    try {
      c.param_scratch = c.params.declare(name, default_value, range);
    } catch (const std::invalid_argument& e) {
      return fail(e.what());
    }
    c.record("call", {{"fn", "mission.param"},
                      {"where", where},
                      {"args", {{"name", name}, {"default", default_value.to_string()}}},
                      {"result", c.param_scratch.to_string()}});
    return true;
  } catch (const std::exception& e) {
    c.error_text = where + ": mission.param: " + e.what();
    return false;
  }
}

int l_param(lua_State* L) {
  if (!declare_param(L)) return raise_context_error(L);
  const ParamValue& v = MissionContext::from(L).param_scratch;
  switch (v.type) {
    case ParamValue::Type::kNumber:
      lua_pushnumber(L, v.number);
      break;
    case ParamValue::Type::kInteger:
      lua_pushinteger(L, static_cast<lua_Integer>(v.integer));
      break;
    case ParamValue::Type::kBoolean:
      lua_pushboolean(L, v.boolean ? 1 : 0);
      break;
    case ParamValue::Type::kString:
      lua_pushlstring(L, v.text.data(), v.text.size());
      break;
  }
  return 1;
}

/// Checks of mission.on_abort; the registration itself happens in the lua_CFunction.
bool check_on_abort(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    if (lua_gettop(L) != 1 || lua_type(L, 1) != LUA_TFUNCTION) {
      c.error_text =
          where + ": mission.on_abort(fn) takes one function (got " + describe_value(L, 1) + ")";
      return false;
    }
    if (c.phase == Phase::kAbort) {
      c.error_text = where + ": mission.on_abort cannot be called inside an on_abort handler";
      return false;
    }
    c.record("call", {{"fn", "mission.on_abort"}, {"where", where}});
    return true;
  } catch (const std::exception& e) {
    c.error_text = e.what();
    return false;
  }
}

int l_on_abort(lua_State* L) {
  if (!check_on_abort(L)) return raise_context_error(L);
  lua_getfield(L, LUA_REGISTRYINDEX, kAbortHandlersKey);
  if (lua_rawlen(L, -1) >= kMaxAbortHandlers) {
    return luaL_error(L, "mission.on_abort: at most %d handlers",
                      static_cast<int>(kMaxAbortHandlers));
  }
  lua_pushvalue(L, 1);
  lua_rawseti(L, -2, static_cast<lua_Integer>(lua_rawlen(L, -2) + 1));
  return 0;
}

bool checkpoint(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    std::size_t n = 0;
    const char* s = lua_type(L, 1) == LUA_TSTRING ? lua_tolstring(L, 1, &n) : nullptr;
    if (s == nullptr || n == 0 || n > 128 || lua_gettop(L) != 1) {
      c.error_text = where + ": mission.checkpoint(name) takes one name of 1 to 128 bytes (got " +
                     describe_value(L, 1) + ")";
      return false;
    }
    const std::string name(s, n);
    c.checkpoints.push_back(name);
    c.record("checkpoint", {{"name", name}, {"where", where}});
    c.backend.checkpoint(name, where);
    return true;
  } catch (const std::exception& e) {
    c.error_text = where + ": mission.checkpoint: the runtime failed: " + e.what();
    return false;
  }
}

int l_checkpoint(lua_State* L) {
  if (!checkpoint(L)) return raise_context_error(L);
  return 0;
}

bool write_log(lua_State* L, const char* level) noexcept {
  MissionContext& c = MissionContext::from(L);
  if (c.must_die(L, nullptr)) {
    c.error_text = c.kill.reason;
    return false;
  }
  std::size_t n = 0;
  const char* s = lua_tolstring(L, -1, &n);  // the joined message, a string
  c.log(level, std::string(s, n), lua_where(L, 1));
  return true;
}

/// log.<level>(...) and print(...). Upvalues: 1 = level, 2 = separator.
int l_log(lua_State* L) {
  const int n = lua_gettop(L);
  const char* separator = lua_tostring(L, lua_upvalueindex(2));
  luaL_Buffer b;
  luaL_buffinit(L, &b);
  for (int i = 1; i <= n; ++i) {
    if (i > 1) luaL_addstring(&b, separator);
    luaL_tolstring(L, i, nullptr);
    luaL_addvalue(&b);
  }
  luaL_pushresult(&b);
  if (!write_log(L, lua_tostring(L, lua_upvalueindex(1)))) return raise_context_error(L);
  return 0;
}

void add_function(lua_State* L, const char* name, lua_CFunction f) {
  lua_pushcfunction(L, f);
  lua_setfield(L, -2, name);
}

void push_log_function(lua_State* L, const char* level, const char* separator) {
  lua_pushstring(L, level);
  lua_pushstring(L, separator);
  lua_pushcclosure(L, l_log, 2);
}

}  // namespace

void push_abort_handlers(lua_State* L) { lua_getfield(L, LUA_REGISTRYINDEX, kAbortHandlersKey); }

void install_mission_api(lua_State* L) {
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kAbortHandlersKey);

  lua_createtable(L, 0, 3);
  add_function(L, "param", l_param);
  add_function(L, "on_abort", l_on_abort);
  add_function(L, "checkpoint", l_checkpoint);
  make_read_only(L, "mission");
  set_reserved_global(L, "mission");

  lua_createtable(L, 0, 3);
  for (const char* level : {"info", "warn", "error"}) {
    push_log_function(L, level, " ");
    lua_setfield(L, -2, level);
  }
  make_read_only(L, "log");
  set_reserved_global(L, "log");

  push_log_function(L, "info", "\t");
  set_reserved_global(L, "print");
}

}  // namespace anguilla::mission
