#include "runtime/mission/lua_values.h"

#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include <lua.hpp>

namespace anguilla::mission {

std::string lua_where(lua_State* L, int level) {
  lua_Debug ar;
  for (int l = level; lua_getstack(L, l, &ar) != 0; ++l) {
    if (lua_getinfo(L, "Sl", &ar) != 0 && ar.currentline > 0) {
      return fmt::format("{}:{}", ar.short_src, ar.currentline);
    }
  }
  return "?";
}

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  return fmt::format("{}", value);
}

std::string describe_value(lua_State* L, int idx) {
  switch (lua_type(L, idx)) {
    case LUA_TNUMBER:
      if (lua_isinteger(L, idx)) return fmt::format("{}", lua_tointeger(L, idx));
      return format_number(lua_tonumber(L, idx));
    case LUA_TSTRING: {
      std::size_t n = 0;
      const char* s = lua_tolstring(L, idx, &n);
      if (n > 40) return fmt::format("\"{}...\" ({} bytes)", std::string_view(s, 40), n);
      return fmt::format("\"{}\"", std::string_view(s, n));
    }
    case LUA_TBOOLEAN:
      return lua_toboolean(L, idx) ? "true" : "false";
    case LUA_TNIL:
    case LUA_TNONE:
      return "nil";
    default:
      return fmt::format("a {}", lua_typename(L, lua_type(L, idx)));
  }
}

nlohmann::json lua_to_json(lua_State* L, int idx, int depth) {
  idx = lua_absindex(L, idx);
  switch (lua_type(L, idx)) {
    case LUA_TNIL:
    case LUA_TNONE:
      return nullptr;
    case LUA_TBOOLEAN:
      return lua_toboolean(L, idx) != 0;
    case LUA_TNUMBER: {
      if (lua_isinteger(L, idx)) return static_cast<long long>(lua_tointeger(L, idx));
      const double v = lua_tonumber(L, idx);
      if (!std::isfinite(v)) return format_number(v);
      return v;
    }
    case LUA_TSTRING: {
      std::size_t n = 0;
      const char* s = lua_tolstring(L, idx, &n);
      return std::string(s, std::min<std::size_t>(n, 1024));
    }
    case LUA_TTABLE: {
      if (depth <= 0 || lua_checkstack(L, 3) == 0) return "<table>";
      nlohmann::json object = nlohmann::json::object();
      nlohmann::json array = nlohmann::json::array();
      bool is_array = true;
      int entries = 0;
      lua_pushnil(L);
      while (lua_next(L, idx) != 0) {
        if (++entries > 64) {
          lua_pop(L, 2);
          object["..."] = "more entries";
          is_array = false;
          break;
        }
        std::string key;
        if (lua_type(L, -2) == LUA_TSTRING) {
          key = lua_tostring(L, -2);  // a string key: no conversion, lua_next stays valid
          is_array = false;
        } else if (lua_isinteger(L, -2)) {
          const lua_Integer k = lua_tointeger(L, -2);
          if (k != static_cast<lua_Integer>(array.size()) + 1) is_array = false;
          key = fmt::format("{}", k);
        } else {
          key = fmt::format("<{}>", lua_typename(L, lua_type(L, -2)));
          is_array = false;
        }
        nlohmann::json value = lua_to_json(L, -1, depth - 1);
        if (is_array) array.push_back(value);
        object[key] = std::move(value);
        lua_pop(L, 1);
      }
      // lua_next visits the array part in order, so a pure 1..n sequence comes out in order.
      if (is_array && !array.empty()) return array;
      return object;
    }
    default:
      return fmt::format("<{}>", lua_typename(L, lua_type(L, idx)));
  }
}

namespace {

void set_number(lua_State* L, const char* key, double value) {
  lua_pushnumber(L, value);
  lua_setfield(L, -2, key);
}

void push_numbers(lua_State* L, const std::vector<double>& values) {
  lua_createtable(L, static_cast<int>(values.size()), 0);
  for (std::size_t i = 0; i < values.size(); ++i) {
    lua_pushnumber(L, values[i]);
    lua_rawseti(L, -2, static_cast<lua_Integer>(i + 1));
  }
}

}  // namespace

void push_motion_result(lua_State* L, const MotionResult& r) {
  lua_createtable(L, 0, 8);
  lua_pushboolean(L, r.ok ? 1 : 0);
  lua_setfield(L, -2, "ok");
  lua_pushlstring(L, r.reason.data(), r.reason.size());
  lua_setfield(L, -2, "reason");
  set_number(L, "position_error", r.position_error);
  set_number(L, "heading_error", r.heading_error);
  lua_pushinteger(L, r.periods);
  lua_setfield(L, -2, "periods");
  set_number(L, "energy", r.energy);
  if (r.injected_at) set_number(L, "injected_at", *r.injected_at);
  if (r.detected_at) set_number(L, "detected_at", *r.detected_at);
}

void push_eel_state(lua_State* L, const EelState& s) {
  lua_createtable(L, 0, 7);
  set_number(L, "t", s.t);
  set_number(L, "x", s.x);
  set_number(L, "y", s.y);
  set_number(L, "theta", s.theta);
  lua_createtable(L, 0, 3);
  set_number(L, "px", s.px);
  set_number(L, "py", s.py);
  set_number(L, "ptheta", s.ptheta);
  lua_setfield(L, -2, "p");
  push_numbers(L, s.shape);
  lua_setfield(L, -2, "shape");
  push_numbers(L, s.covariance);
  lua_setfield(L, -2, "covariance");
}

namespace {

nlohmann::json number_json(double v) {
  if (!std::isfinite(v)) return format_number(v);
  return v;
}

}  // namespace

nlohmann::json to_json(const MotionResult& r) {
  nlohmann::json j = {{"ok", r.ok},
                      {"reason", r.reason},
                      {"position_error", number_json(r.position_error)},
                      {"heading_error", number_json(r.heading_error)},
                      {"periods", r.periods},
                      {"energy", number_json(r.energy)}};
  if (r.injected_at) j["injected_at"] = number_json(*r.injected_at);
  if (r.detected_at) j["detected_at"] = number_json(*r.detected_at);
  return j;
}

nlohmann::json to_json(const EelState& s) {
  nlohmann::json shape = nlohmann::json::array();
  for (double v : s.shape) shape.push_back(number_json(v));
  nlohmann::json covariance = nlohmann::json::array();
  for (double v : s.covariance) covariance.push_back(number_json(v));
  return {
      {"t", number_json(s.t)},
      {"x", number_json(s.x)},
      {"y", number_json(s.y)},
      {"theta", number_json(s.theta)},
      {"p",
       {{"px", number_json(s.px)}, {"py", number_json(s.py)}, {"ptheta", number_json(s.ptheta)}}},
      {"shape", shape},
      {"covariance", covariance}};
}

nlohmann::json to_json(const MotionRequest& r) {
  nlohmann::json j = {{"kind", to_string(r.kind)}};
  switch (r.kind) {
    case MotionKind::kForward:
    case MotionKind::kParallel:
      j["distance"] = number_json(r.distance);
      break;
    case MotionKind::kTurn:
      j["angle"] = number_json(r.angle);
      break;
    case MotionKind::kHold:
    case MotionKind::kWait:
      j["seconds"] = number_json(r.seconds);
      break;
    case MotionKind::kGoTo:
      j["x"] = number_json(r.x);
      j["y"] = number_json(r.y);
      if (r.heading) j["heading"] = number_json(*r.heading);
      break;
    case MotionKind::kStop:
      break;
  }
  if (r.periods) j["periods"] = *r.periods;
  if (r.timeout) j["timeout"] = number_json(*r.timeout);
  j["where"] = r.where;
  return j;
}

}  // namespace anguilla::mission
