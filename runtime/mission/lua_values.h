#pragma once
/// \file
/// Small Lua <-> C++ helpers shared by the mission bindings. The "never raises" functions
/// use only raw, non-allocating Lua API calls (lua_type, lua_next, lua_rawlen, lua_getinfo),
/// so they may run in frames holding C++ objects; the push_* functions allocate Lua objects
/// and may raise a memory error (a longjmp), so their callers must hold no C++ object whose
/// destructor matters.
///
/// Example:
///   std::string where = lua_where(L);          // "square.lua:12"
///   nlohmann::json args = lua_to_json(L, 1);   // {"distance": 1.5}
///   push_motion_result(L, result);             // {ok=true, reason="", ...}

#include <string>

#include <nlohmann/json.hpp>

#include "runtime/mission/mission_backend.h"

struct lua_State;

namespace anguilla::mission {

/// "file.lua:12" of the innermost Lua function at or above stack level `level` of thread L
/// (level 0 is the running function), or "?" if there is none. Never raises.
std::string lua_where(lua_State* L, int level = 1);

/// A short text naming the value at `idx`, for error messages: numbers in shortest
/// round-trip form (nan, inf), strings quoted and cut at 40 bytes, other values by type
/// ("a table"). Never raises.
std::string describe_value(lua_State* L, int idx);

/// The value at `idx` as JSON, for the transcript: tables read raw (no metamethods), at most
/// `depth` levels and 64 entries each; non-finite numbers as the strings "nan", "inf",
/// "-inf"; functions and other values as "<function>" etc. Never raises.
nlohmann::json lua_to_json(lua_State* L, int idx, int depth = 3);

/// Shortest round-trip text of a double ("1.5", "nan", "-inf", "1e+09").
std::string format_number(double value);

/// Pushes the Lua result table {ok, reason, position_error, heading_error, periods, energy}.
void push_motion_result(lua_State* L, const MotionResult& result);

/// Pushes {t, x, y, theta, p = {px, py, ptheta}, shape = {...}, covariance = {...}}.
void push_eel_state(lua_State* L, const EelState& state);

nlohmann::json to_json(const MotionResult& result);
nlohmann::json to_json(const EelState& state);
nlohmann::json to_json(const MotionRequest& request);

}  // namespace anguilla::mission
