#include "runtime/mission/motion_args.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/lua_values.h"

namespace anguilla::mission {

void MotionLimits::validate() const {
  const std::pair<const char*, double> fields[] = {
      {"max_forward_m", max_forward_m},
      {"max_turn_rad", max_turn_rad},
      {"max_parallel_m", max_parallel_m},
      {"max_hold_s", max_hold_s},
      {"max_periods", static_cast<double>(max_periods)},
      {"max_timeout_s", max_timeout_s},
      {"max_go_to_m", max_go_to_m}};
  for (const auto& [name, value] : fields) {
    if (!std::isfinite(value) || value <= 0.0) {
      throw std::invalid_argument(
          fmt::format("limits.{} must be a finite number > 0 (got {})", name, value));
    }
  }
}

std::string motion_call_name(MotionKind kind) { return std::string("eel.") + to_string(kind); }

namespace {

enum class Field { kDistance, kAngle, kSeconds, kX, kY, kHeading, kPeriods, kTimeout, kOnFail };

const char* field_name(Field f) {
  switch (f) {
    case Field::kDistance:
      return "distance";
    case Field::kAngle:
      return "angle";
    case Field::kSeconds:
      return "seconds";
    case Field::kX:
      return "x";
    case Field::kY:
      return "y";
    case Field::kHeading:
      return "heading";
    case Field::kPeriods:
      return "periods";
    case Field::kTimeout:
      return "timeout";
    case Field::kOnFail:
      return "on_fail";
  }
  return "?";
}

struct Signature {
  std::vector<Field> required;
  std::vector<Field> optional;
};

Signature signature(MotionKind kind) {
  using F = Field;
  switch (kind) {
    case MotionKind::kForward:
    case MotionKind::kParallel:
      return {{F::kDistance}, {F::kPeriods, F::kTimeout, F::kOnFail}};
    case MotionKind::kTurn:
      return {{F::kAngle}, {F::kPeriods, F::kTimeout, F::kOnFail}};
    case MotionKind::kHold:
      return {{F::kSeconds}, {F::kTimeout, F::kOnFail}};
    case MotionKind::kStop:
      return {{}, {F::kTimeout, F::kOnFail}};
    case MotionKind::kGoTo:
      return {{F::kX, F::kY}, {F::kHeading, F::kTimeout, F::kOnFail}};
    case MotionKind::kWait:
      return {{F::kSeconds}, {F::kOnFail}};
  }
  return {};
}

std::string expected_list(const Signature& s) {
  std::string out;
  for (const auto* list : {&s.required, &s.optional}) {
    for (Field f : *list) {
      if (!out.empty()) out += ", ";
      out += field_name(f);
    }
  }
  return out.empty() ? "no arguments" : out;
}

std::string example(MotionKind kind) {
  switch (kind) {
    case MotionKind::kForward:
      return "eel.forward{distance = 1.0}";
    case MotionKind::kTurn:
      return "eel.turn{angle = math.rad(90)}";
    case MotionKind::kParallel:
      return "eel.parallel{distance = 0.5}";
    case MotionKind::kHold:
      return "eel.hold{seconds = 2}";
    case MotionKind::kStop:
      return "eel.stop()";
    case MotionKind::kGoTo:
      return "eel.go_to{x = 1.0, y = 2.0}";
    case MotionKind::kWait:
      return "eel.wait{seconds = 1}";
  }
  return "";
}

/// Range of a magnitude: 0 < |v| <= max.
std::string check_magnitude(const std::string& call, const char* name, double v, double max,
                            const char* unit) {
  if (v == 0.0 || std::fabs(v) > max) {
    return fmt::format("{}: {}={} is out of range: 0 < |{}| <= {} {}", call, name, format_number(v),
                       name, format_number(max), unit);
  }
  return "";
}

std::string check_positive(const std::string& call, const char* name, double v, double max,
                           const char* unit) {
  if (v <= 0.0 || v > max) {
    return fmt::format("{}: {}={} is out of range: 0 < {} <= {} {}", call, name, format_number(v),
                       name, format_number(max), unit);
  }
  return "";
}

}  // namespace

std::string parse_motion_call(lua_State* L, MotionKind kind, const MotionLimits& limits,
                              MotionCall& out) {
  const std::string call = motion_call_name(kind);
  const Signature sig = signature(kind);
  out = MotionCall{};
  out.request.kind = kind;
  const int top = lua_gettop(L);
  if (top == 0 || (top == 1 && lua_isnil(L, 1))) {
    if (!sig.required.empty()) {
      return fmt::format("{} needs a table of named arguments ({}), e.g. {}", call,
                         expected_list(sig), example(kind));
    }
    return "";
  }
  if (top > 1) {
    return fmt::format("{} takes one table of named arguments, e.g. {} (got {} arguments)", call,
                       example(kind), top);
  }
  if (lua_type(L, 1) != LUA_TTABLE) {
    return fmt::format("{} takes a table of named arguments, e.g. {} (got {})", call, example(kind),
                       describe_value(L, 1));
  }

  double values[9] = {};
  bool present[9] = {};
  lua_pushnil(L);
  while (lua_next(L, 1) != 0) {
    if (lua_type(L, -2) != LUA_TSTRING) {
      std::string key = describe_value(L, -2);
      std::string value = describe_value(L, -1);
      lua_pop(L, 2);
      return fmt::format("{}: unexpected positional argument [{}]={} (arguments are named: {})",
                         call, key, value, example(kind));
    }
    const std::string key = lua_tostring(L, -2);
    const Field* field = nullptr;
    for (const auto* list : {&sig.required, &sig.optional}) {
      for (const Field& f : *list) {
        if (key == field_name(f)) field = &f;
      }
    }
    if (field == nullptr) {
      lua_pop(L, 2);
      return fmt::format("{}: unknown argument '{}' (expected {})", call, key, expected_list(sig));
    }
    const int i = static_cast<int>(*field);
    if (*field == Field::kOnFail) {
      std::size_t n = 0;
      const char* s = lua_type(L, -1) == LUA_TSTRING ? lua_tolstring(L, -1, &n) : nullptr;
      const std::string text = s != nullptr ? std::string(s, n) : "";
      if (text != "error" && text != "return") {
        std::string value = describe_value(L, -1);
        lua_pop(L, 2);
        return fmt::format("{}: on_fail={} must be \"error\" or \"return\"", call, value);
      }
      out.raise_on_fail = text == "error";
      present[i] = true;
      lua_pop(L, 1);
      continue;
    }
    if (lua_type(L, -1) != LUA_TNUMBER) {
      std::string value = describe_value(L, -1);
      lua_pop(L, 2);
      return fmt::format("{}: {}={} must be a number", call, key, value);
    }
    const double v = lua_tonumber(L, -1);
    lua_pop(L, 1);
    if (!std::isfinite(v)) {
      lua_pop(L, 1);
      return fmt::format("{}: {}={} is not a finite number", call, key, format_number(v));
    }
    values[i] = v;
    present[i] = true;
  }
  for (Field f : sig.required) {
    if (!present[static_cast<int>(f)]) {
      return fmt::format("{}: missing argument '{}', e.g. {}", call, field_name(f), example(kind));
    }
  }

  auto value = [&](Field f) { return values[static_cast<int>(f)]; };
  auto has = [&](Field f) { return present[static_cast<int>(f)]; };
  MotionRequest& r = out.request;
  std::string error;
  switch (kind) {
    case MotionKind::kForward:
      r.distance = value(Field::kDistance);
      error = check_magnitude(call, "distance", r.distance, limits.max_forward_m, "m");
      break;
    case MotionKind::kParallel:
      r.distance = value(Field::kDistance);
      error = check_magnitude(call, "distance", r.distance, limits.max_parallel_m, "m");
      break;
    case MotionKind::kTurn:
      r.angle = value(Field::kAngle);
      error = check_magnitude(call, "angle", r.angle, limits.max_turn_rad, "rad");
      break;
    case MotionKind::kHold:
    case MotionKind::kWait:
      r.seconds = value(Field::kSeconds);
      error = check_positive(call, "seconds", r.seconds, limits.max_hold_s, "s");
      break;
    case MotionKind::kGoTo:
      r.x = value(Field::kX);
      r.y = value(Field::kY);
      for (const char* name : {"x", "y"}) {
        const double v = name[0] == 'x' ? r.x : r.y;
        if (error.empty() && std::fabs(v) > limits.max_go_to_m) {
          error = fmt::format("{}: {}={} is out of range: |{}| <= {} m", call, name,
                              format_number(v), name, format_number(limits.max_go_to_m));
        }
      }
      if (has(Field::kHeading)) {
        r.heading = value(Field::kHeading);
        if (error.empty() && std::fabs(*r.heading) > 2.0 * M_PI) {
          error = fmt::format("{}: heading={} is out of range: |heading| <= 2 pi rad", call,
                              format_number(*r.heading));
        }
      }
      break;
    case MotionKind::kStop:
      break;
  }
  if (!error.empty()) return error;
  if (has(Field::kPeriods)) {
    const double p = value(Field::kPeriods);
    if (p != std::floor(p)) {
      return fmt::format("{}: periods={} is not a whole number", call, format_number(p));
    }
    if (p < 1.0 || p > limits.max_periods) {
      return fmt::format("{}: periods={} is out of range: 1 <= periods <= {}", call,
                         format_number(p), limits.max_periods);
    }
    r.periods = static_cast<int>(p);
  }
  if (has(Field::kTimeout)) {
    const double t = value(Field::kTimeout);
    error = check_positive(call, "timeout", t, limits.max_timeout_s, "s");
    if (!error.empty()) return error;
    r.timeout = t;
  }
  return "";
}

}  // namespace anguilla::mission
