#include "runtime/mission/pattern_guard.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <fmt/format.h>

#include <lua.hpp>

namespace anguilla::mission {

namespace {

constexpr std::string_view kSpecials = "^$*+?.([%-";

/// Index just past the single-character class starting at `i` (lstrlib's classEnd).
std::size_t class_end(std::string_view p, std::size_t i) {
  if (i >= p.size()) return i;
  const char c = p[i++];
  if (c == '%') return std::min(i + 1, p.size());
  if (c == '[') {
    if (i < p.size() && p[i] == '^') ++i;
    // The first ']' after '[' (or '[^') is a literal; look for the closing one after it.
    do {
      if (i >= p.size()) return p.size();
      const char d = p[i++];
      if (d == '%' && i < p.size()) ++i;
    } while (i < p.size() && p[i] != ']');
    return std::min(i + 1, p.size());
  }
  return i;
}

}  // namespace

PatternShape analyse_pattern(std::string_view p) {
  PatternShape s;
  s.length = p.size();
  s.specials = p.find_first_of(kSpecials) != std::string_view::npos;
  std::size_t i = 0;
  if (!p.empty() && p[0] == '^') {
    s.anchored = true;
    i = 1;
  }
  while (i < p.size()) {
    const char c = p[i];
    if (c == '(' || c == ')') {
      ++i;
      continue;
    }
    if (c == '$' && i + 1 == p.size()) break;
    if (c == '%' && i + 1 < p.size()) {
      const char e = p[i + 1];
      if (e == 'b') {  // %bxy: a linear scan for the balanced end
        ++s.balances;
        i += 4;
        continue;
      }
      if (e == 'f') {  // %f[set]: a frontier test, constant time
        i = class_end(p, i + 2);
        continue;
      }
      if (e >= '0' && e <= '9') {  // back-reference: compares up to n bytes
        ++s.back_references;
        i += 2;
        continue;
      }
    }
    const std::size_t end = class_end(p, i);
    if (end < p.size()) {
      const char q = p[end];
      if (q == '*' || q == '+' || q == '-') {
        ++s.repetitions;
        i = end + 1;
        continue;
      }
      if (q == '?') {
        ++s.optionals;
        i = end + 1;
        continue;
      }
    }
    i = std::max(end, i + 1);
  }
  return s;
}

double worst_case_steps(const PatternShape& shape, std::size_t subject_bytes, PatternCall call) {
  const double n1 = static_cast<double>(subject_bytes) + 1.0;
  const double m = static_cast<double>(shape.length);
  if (call == PatternCall::kFindPlain || (call == PatternCall::kFind && !shape.specials)) {
    return n1 * std::max(m, 1.0);
  }
  const bool anchored = shape.anchored && call != PatternCall::kGmatch;
  const double starts = anchored ? 1.0 : n1;
  return starts * std::pow(n1, shape.repetitions + shape.back_references + shape.balances) *
         std::pow(2.0, shape.optionals) * (2.0 * m + 1.0);
}

namespace {

const char* call_name(PatternCall call) {
  switch (call) {
    case PatternCall::kFind:
    case PatternCall::kFindPlain:
      return "string.find";
    case PatternCall::kMatch:
      return "string.match";
    case PatternCall::kGmatch:
      return "string.gmatch";
    case PatternCall::kGsub:
      return "string.gsub";
  }
  return "string pattern function";
}

thread_local std::string tl_message;  // outlives the longjmp of luaL_error

void refusal_message(PatternCall call, double steps, std::size_t n, double limit) noexcept {
  try {
    tl_message = fmt::format(
        "{}: the pattern may take up to {:.3g} matcher steps on a {}-byte string, over the "
        "sandbox's limit of {:.3g} (budgets.pattern_steps): use a shorter string, fewer "
        "repetitions (* + -) or a plain find",
        call_name(call), steps, n, limit);
  } catch (...) {
    tl_message = "pattern refused by the sandbox (budgets.pattern_steps)";
  }
}

/// Upvalues: 1 = the original C function, 2 = max steps, 3 = the PatternCall.
/// No C++ object lives in this frame: errors and the tail call may longjmp out of it.
int guarded_pattern_call(lua_State* L) {
  auto call = static_cast<PatternCall>(lua_tointeger(L, lua_upvalueindex(3)));
  const int subject_type = lua_type(L, 1);
  const int pattern_type = lua_type(L, 2);
  if ((subject_type == LUA_TSTRING || subject_type == LUA_TNUMBER) && pattern_type == LUA_TSTRING) {
    const std::size_t n = subject_type == LUA_TSTRING ? lua_rawlen(L, 1) : 64;
    std::size_t m = 0;
    const char* p = lua_tolstring(L, 2, &m);  // a string already: no conversion
    if (call == PatternCall::kFind && lua_toboolean(L, 4)) call = PatternCall::kFindPlain;
    const double steps = worst_case_steps(analyse_pattern({p, m}), n, call);
    const double limit = lua_tonumber(L, lua_upvalueindex(2));
    if (steps > limit) {
      refusal_message(call, steps, n, limit);
      return luaL_error(L, "%s", tl_message.c_str());
    }
  }
  const lua_CFunction original = lua_tocfunction(L, lua_upvalueindex(1));
  return original(L);
}

}  // namespace

void guard_pattern_functions(lua_State* L, int string_table, double max_steps) {
  string_table = lua_absindex(L, string_table);
  const struct {
    const char* name;
    PatternCall call;
  } functions[] = {{"find", PatternCall::kFind},
                   {"match", PatternCall::kMatch},
                   {"gmatch", PatternCall::kGmatch},
                   {"gsub", PatternCall::kGsub}};
  for (const auto& f : functions) {
    lua_getfield(L, string_table, f.name);
    if (lua_tocfunction(L, -1) == nullptr) {
      lua_pop(L, 1);
      luaL_error(L, "sandbox: string.%s is not a C function", f.name);
    }
    lua_pushnumber(L, max_steps);
    lua_pushinteger(L, static_cast<lua_Integer>(f.call));
    lua_pushcclosure(L, guarded_pattern_call, 3);
    lua_setfield(L, string_table, f.name);
  }
}

}  // namespace anguilla::mission
