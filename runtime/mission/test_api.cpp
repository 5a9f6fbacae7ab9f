#include "runtime/mission/test_api.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/eel_api.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/sandbox.h"

namespace anguilla::mission {

namespace {

constexpr const char* kTestsKey = "anguilla.tests";

bool check_test(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    if (lua_type(L, 1) != LUA_TSTRING || lua_type(L, 2) != LUA_TFUNCTION || lua_gettop(L) != 2) {
      c.error_text = where + ": test(name, function() ... end) takes a name and a function (got " +
                     describe_value(L, 1) + ", " + describe_value(L, 2) + ")";
      return false;
    }
    if (c.phase != Phase::kCollect || L != c.body) {
      c.error_text = where + ": test() belongs at the top level of a test file";
      return false;
    }
    const std::string name = lua_tostring(L, 1);
    if (name.empty() || name.size() > 200) {
      c.error_text = where + ": test(): the name must have 1 to 200 bytes";
      return false;
    }
    if (std::find(c.test_names.begin(), c.test_names.end(), name) != c.test_names.end()) {
      c.error_text = where + ": test(\"" + name + "\") is defined twice";
      return false;
    }
    c.test_names.push_back(name);
    return true;
  } catch (const std::exception& e) {
    c.error_text = e.what();
    return false;
  }
}

int l_test(lua_State* L) {
  if (!check_test(L)) return raise_context_error(L);
  lua_getfield(L, LUA_REGISTRYINDEX, kTestsKey);
  lua_createtable(L, 0, 2);
  lua_pushvalue(L, 1);
  lua_setfield(L, -2, "name");
  lua_pushvalue(L, 2);
  lua_setfield(L, -2, "fn");
  lua_rawseti(L, -2, static_cast<lua_Integer>(lua_rawlen(L, -2) + 1));
  return 0;
}

/// Records an expectation; false with error_text set if it failed (or the call is bad).
bool expectation(lua_State* L, bool near) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    const int what_index = near ? 4 : 2;
    std::string what = lua_type(L, what_index) == LUA_TSTRING ? lua_tostring(L, what_index) : "";
    std::string failure;
    if (near) {
      for (int i = 1; i <= 3; ++i) {
        if (lua_type(L, i) != LUA_TNUMBER) {
          c.error_text = where + ": expect.near(a, b, tol, what) takes numbers a, b, tol (got " +
                         describe_value(L, i) + " as argument " + std::to_string(i) + ")";
          return false;
        }
      }
      const double a = lua_tonumber(L, 1), b = lua_tonumber(L, 2), tol = lua_tonumber(L, 3);
      if (!(tol >= 0.0) || !std::isfinite(tol)) {
        c.error_text =
            where + ": expect.near: tol=" + format_number(tol) + " must be a finite number >= 0";
        return false;
      }
      const double diff = std::fabs(a - b);
      if (!(diff <= tol)) {
        failure = fmt::format("expect.near failed{}: a={}, b={}, |a-b|={} > tol={}",
                              what.empty() ? "" : " (" + what + ")", format_number(a),
                              format_number(b), format_number(diff), format_number(tol));
      }
    } else if (lua_toboolean(L, 1) == 0) {
      failure = fmt::format("expect.that failed{}: got {}", what.empty() ? "" : " (" + what + ")",
                            describe_value(L, 1));
    }
    c.record("expect", {{"fn", near ? "expect.near" : "expect.that"},
                        {"where", where},
                        {"what", what},
                        {"ok", failure.empty()},
                        {"args", {lua_to_json(L, 1), lua_to_json(L, 2), lua_to_json(L, 3)}}});
    if (failure.empty()) {
      ++c.expectations_passed;
      return true;
    }
    c.expectation_failures.push_back(where + ": " + failure);
    c.error_text = where + ": " + failure;
    return false;
  } catch (const std::exception& e) {
    c.error_text = e.what();
    return false;
  }
}

int l_expect_near(lua_State* L) {
  if (!expectation(L, true)) return raise_context_error(L);
  return 0;
}

int l_expect_that(lua_State* L) {
  if (!expectation(L, false)) return raise_context_error(L);
  return 0;
}

bool fetch_truth(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    auto truth = c.backend.truth();
    if (!truth) {
      c.error_text = where +
                     ": expect.truth() needs the simulated driver (this runtime has no "
                     "ground truth)";
      return false;
    }
    c.state_scratch = *truth;
    c.record("call", {{"fn", "expect.truth"}, {"where", where}, {"result", to_json(*truth)}});
    return true;
  } catch (const std::exception& e) {
    c.error_text = where + ": expect.truth: " + e.what();
    return false;
  }
}

int l_truth(lua_State* L) {
  if (!fetch_truth(L)) return raise_context_error(L);
  push_eel_state(L, MissionContext::from(L).state_scratch);
  return 1;
}

/// Reads the named number fields of the table at 1 (raw); "" or an error naming the field.
std::string read_numbers(lua_State* L, const char* fn,
                         const std::vector<std::pair<const char*, double*>>& fields,
                         const std::vector<const char*>& strings, std::string* string_value,
                         std::vector<std::string>* seen) {
  if (lua_gettop(L) != 1 || lua_type(L, 1) != LUA_TTABLE) {
    return fmt::format("{} takes one table of named arguments (got {})", fn, describe_value(L, 1));
  }
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    const std::string key = lua_type(L, -2) == LUA_TSTRING ? lua_tostring(L, -2) : "";
    const std::string value = describe_value(L, -1);
    const bool is_string = lua_type(L, -1) == LUA_TSTRING;
    const bool is_number = lua_type(L, -1) == LUA_TNUMBER;
    const double v = is_number ? lua_tonumber(L, -1) : 0.0;
    const std::string text = is_string ? lua_tostring(L, -1) : "";
    lua_pop(L, 1);
    bool known = false;
    for (const char* s : strings) {
      if (key == s) {
        known = true;
        if (!is_string) {
          lua_pop(L, 1);
          return fmt::format("{}: {}={} must be a string", fn, key, value);
        }
        *string_value = text;
      }
    }
    for (const auto& [name, out] : fields) {
      if (key == name) {
        known = true;
        if (!is_number || !std::isfinite(v)) {
          lua_pop(L, 1);
          return fmt::format("{}: {}={} must be a finite number", fn, key, value);
        }
        *out = v;
      }
    }
    if (!known) {
      std::string expected;
      for (const char* s : strings) expected += std::string(expected.empty() ? "" : ", ") + s;
      for (const auto& f : fields) expected += std::string(expected.empty() ? "" : ", ") + f.first;
      lua_pop(L, 1);
      return fmt::format("{}: unknown argument {} (expected {})", fn,
                         key.empty() ? value : "'" + key + "'", expected);
    }
    seen->push_back(key);
  }
  return "";
}

bool has(const std::vector<std::string>& seen, const char* key) {
  return std::find(seen.begin(), seen.end(), key) != seen.end();
}

bool inject_fault(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    FaultRequest f;
    double joint = 1.0;
    double at = c.now();
    std::vector<std::string> seen;
    std::string error =
        read_numbers(L, "sim.fault", {{"joint", &joint}, {"at", &at}}, {"kind"}, &f.kind, &seen);
    static const char* kinds[] = {"drop-heartbeat", "stuck", "refuse-sdo", "bus-off",
                                  "corrupt",        "emcy",  "fault"};
    if (error.empty() && !has(seen, "kind")) error = "sim.fault: missing argument 'kind'";
    if (error.empty() && std::none_of(std::begin(kinds), std::end(kinds),
                                      [&](const char* k) { return f.kind == k; })) {
      error = "sim.fault: kind=\"" + f.kind +
              "\" is not a fault kind (drop-heartbeat, stuck, refuse-sdo, bus-off, corrupt, "
              "emcy, fault)";
    }
    const double joints = static_cast<double>(c.backend.state().shape.size());
    const double max_joint = joints > 0 ? joints : 16.0;
    if (error.empty() && (joint != std::floor(joint) || joint < 1 || joint > max_joint)) {
      error = fmt::format("sim.fault: joint={} is out of range: a whole number in [1, {}]",
                          format_number(joint), max_joint);
    }
    if (error.empty() && (at < 0 || at > 1e6)) {
      error = "sim.fault: at=" + format_number(at) +
              " is out of range: mission time [s] in [0, 1e6] (as --fault's)";
    }
    if (!error.empty()) {
      c.error_text = where + ": " + error;
      return false;
    }
    f.joint = static_cast<int>(joint);
    f.at = at;
    c.record("call", {{"fn", "sim.fault"},
                      {"where", where},
                      {"args", {{"kind", f.kind}, {"joint", f.joint}, {"at", f.at}}}});
    c.backend.inject_fault(f);
    return true;
  } catch (const std::exception& e) {
    c.error_text = where + ": sim.fault: " + e.what();
    return false;
  }
}

int l_fault(lua_State* L) {
  if (!inject_fault(L)) return raise_context_error(L);
  return 0;
}

bool disturb(lua_State* L) noexcept {
  MissionContext& c = MissionContext::from(L);
  const std::string where = lua_where(L, 1);
  try {
    if (c.must_die(L, nullptr)) {
      c.error_text = c.kill.reason;
      return false;
    }
    DisturbRequest d;
    std::vector<std::string> seen;
    std::string unused;
    std::string error = read_numbers(L, "sim.disturb",
                                     {{"current_x", &d.current_x},
                                      {"current_y", &d.current_y},
                                      {"push_x", &d.push_x},
                                      {"push_y", &d.push_y},
                                      {"push_yaw", &d.push_yaw}},
                                     {}, &unused, &seen);
    for (const std::string& k : seen)
      if (k == "current_x" || k == "current_y") d.sets_current = true;
    if (error.empty() && seen.empty()) {
      error = "sim.disturb needs at least one of current_x, current_y, push_x, push_y, push_yaw";
    }
    const std::pair<const char*, double> bounds[] = {{"current_x", 5.0},
                                                     {"current_y", 5.0},
                                                     {"push_x", 100.0},
                                                     {"push_y", 100.0},
                                                     {"push_yaw", 100.0}};
    const double values[] = {d.current_x, d.current_y, d.push_x, d.push_y, d.push_yaw};
    for (int i = 0; i < 5 && error.empty(); ++i) {
      if (std::fabs(values[i]) > bounds[i].second) {
        error = fmt::format("sim.disturb: {}={} is out of range: |{}| <= {}", bounds[i].first,
                            format_number(values[i]), bounds[i].first, bounds[i].second);
      }
    }
    if (!error.empty()) {
      c.error_text = where + ": " + error;
      return false;
    }
    c.record("call", {{"fn", "sim.disturb"},
                      {"where", where},
                      {"args",
                       {{"current_x", d.current_x},
                        {"current_y", d.current_y},
                        {"push_x", d.push_x},
                        {"push_y", d.push_y},
                        {"push_yaw", d.push_yaw}}}});
    c.backend.disturb(d);
    return true;
  } catch (const std::exception& e) {
    c.error_text = where + ": sim.disturb: " + e.what();
    return false;
  }
}

int l_disturb(lua_State* L) {
  if (!disturb(L)) return raise_context_error(L);
  return 0;
}

void add_function(lua_State* L, const char* name, lua_CFunction f) {
  lua_pushcfunction(L, f);
  lua_setfield(L, -2, name);
}

}  // namespace

void push_registered_tests(lua_State* L) { lua_getfield(L, LUA_REGISTRYINDEX, kTestsKey); }

void install_test_api(lua_State* L) {
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kTestsKey);
  lua_pushcfunction(L, l_test);
  set_reserved_global(L, "test");

  lua_createtable(L, 0, 3);
  add_function(L, "near", l_expect_near);
  add_function(L, "that", l_expect_that);
  add_function(L, "truth", l_truth);
  make_read_only(L, "expect");
  set_reserved_global(L, "expect");

  lua_createtable(L, 0, 2);
  add_function(L, "fault", l_fault);
  add_function(L, "disturb", l_disturb);
  make_read_only(L, "sim");
  set_reserved_global(L, "sim");
}

}  // namespace anguilla::mission
