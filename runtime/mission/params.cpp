#include "runtime/mission/params.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/number_text.h"

namespace anguilla::mission {

ParamValue ParamValue::number_value(double v) {
  ParamValue p;
  p.type = Type::kNumber;
  p.number = v;
  return p;
}
ParamValue ParamValue::integer_value(long long v) {
  ParamValue p;
  p.type = Type::kInteger;
  p.integer = v;
  return p;
}
ParamValue ParamValue::boolean_value(bool v) {
  ParamValue p;
  p.type = Type::kBoolean;
  p.boolean = v;
  return p;
}
ParamValue ParamValue::string_value(std::string v) {
  ParamValue p;
  p.type = Type::kString;
  p.text = std::move(v);
  return p;
}

std::string ParamValue::to_string() const {
  switch (type) {
    case Type::kNumber:
      return fmt::format("{}", number);
    case Type::kInteger:
      return fmt::format("{}", integer);
    case Type::kBoolean:
      return boolean ? "true" : "false";
    case Type::kString:
      return fmt::format("\"{}\"", text);
  }
  return "?";
}

const char* to_string(ParamValue::Type type) {
  switch (type) {
    case ParamValue::Type::kNumber:
      return "number";
    case ParamValue::Type::kInteger:
      return "integer";
    case ParamValue::Type::kBoolean:
      return "boolean";
    case ParamValue::Type::kString:
      return "string";
  }
  return "?";
}

ParamSet::ParamSet(std::map<std::string, std::string> given) : given_(std::move(given)) {}

namespace {

bool valid_name(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  if (!(std::isalpha(static_cast<unsigned char>(name[0])) || name[0] == '_')) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

ParamValue parse_as(const std::string& name, const std::string& text, const ParamValue& like) {
  const std::string bad = fmt::format("parameter '{}': -p {}={}", name, name, text);
  switch (like.type) {
    case ParamValue::Type::kBoolean:
      if (text == "true") return ParamValue::boolean_value(true);
      if (text == "false") return ParamValue::boolean_value(false);
      throw std::invalid_argument(bad + " is not a boolean (true or false)");
    case ParamValue::Type::kString:
      return ParamValue::string_value(text);
    case ParamValue::Type::kInteger: {
      // Decimal digits only (model/number_text.h): strtoll took " 5", "0x10" would be hex
      // with another base.
      std::int64_t v = 0;
      if (model::parse_decimal(text, &v) != model::NumberText::kOk) {
        throw std::invalid_argument(
            bad + fmt::format(" is not an integer (the default is {})", like.to_string()));
      }
      return ParamValue::integer_value(v);
    }
    case ParamValue::Type::kNumber: {
      // Decimal only: strtod took " 1", "0x1" and "1e-400" (as 0, here kTooSmall).
      double v = 0.0;
      const model::NumberText r = model::parse_decimal(text, &v);
      if (r == model::NumberText::kTooSmall)
        throw std::invalid_argument(fmt::format("{} {}", bad, model::kTooSmallText));
      if (r == model::NumberText::kOutOfRange)
        throw std::invalid_argument(bad + " is outside the range of a double");
      if (r != model::NumberText::kOk) {
        throw std::invalid_argument(bad + " is not a number");
      }
      if (!std::isfinite(v)) throw std::invalid_argument(bad + " is not a finite number");
      return ParamValue::number_value(v);
    }
  }
  throw std::invalid_argument(bad);
}

/// `subject` names the value: "the default 5", "-p side=7".
void check_range(const std::string& name, const ParamValue& v, const ParamRange& range,
                 const std::string& subject) {
  const double x = v.as_double();
  if ((range.min && x < *range.min) || (range.max && x > *range.max)) {
    throw std::invalid_argument(fmt::format("parameter '{}': {} is out of range [{}, {}]", name,
                                            subject,
                                            range.min ? fmt::format("{}", *range.min) : "-inf",
                                            range.max ? fmt::format("{}", *range.max) : "inf"));
  }
}

bool same(const ParamValue& a, const ParamValue& b) {
  return a.type == b.type && a.number == b.number && a.integer == b.integer &&
         a.boolean == b.boolean && a.text == b.text;
}

}  // namespace

ParamValue ParamSet::declare(const std::string& name, const ParamValue& default_value,
                             const ParamRange& range) {
  if (!valid_name(name)) {
    throw std::invalid_argument(fmt::format(
        "mission.param: name \"{}\" is not a valid parameter name (letters, digits, _)", name));
  }
  for (const Declared& d : declared_) {
    if (d.name == name) {
      if (!same(d.default_value, default_value)) {
        throw std::invalid_argument(
            fmt::format("parameter '{}' declared twice with different defaults ({} and {})", name,
                        d.default_value.to_string(), default_value.to_string()));
      }
      return d.value;
    }
  }
  const bool numeric = default_value.type == ParamValue::Type::kNumber ||
                       default_value.type == ParamValue::Type::kInteger;
  if ((range.min || range.max) && !numeric) {
    throw std::invalid_argument(
        fmt::format("parameter '{}': min/max apply to numbers only (the "
                    "default {} is a {})",
                    name, default_value.to_string(), to_string(default_value.type)));
  }
  for (const auto& bound : {range.min, range.max}) {
    if (bound && !std::isfinite(*bound)) {
      throw std::invalid_argument(
          fmt::format("parameter '{}': min/max must be finite (got {})", name, *bound));
    }
  }
  if (range.min && range.max && *range.min > *range.max) {
    throw std::invalid_argument(
        fmt::format("parameter '{}': min {} is greater than max {}", name, *range.min, *range.max));
  }
  if (default_value.type == ParamValue::Type::kNumber && !std::isfinite(default_value.number)) {
    throw std::invalid_argument(fmt::format("parameter '{}': the default {} is not finite", name,
                                            default_value.to_string()));
  }
  if (numeric) check_range(name, default_value, range, "the default " + default_value.to_string());
  Declared d{name, default_value, default_value, range, false};
  if (auto it = given_.find(name); it != given_.end()) {
    d.value = parse_as(name, it->second, default_value);
    if (numeric) check_range(name, d.value, range, fmt::format("-p {}={}", name, it->second));
    d.from_command_line = true;
  }
  declared_.push_back(d);
  return d.value;
}

std::vector<std::string> ParamSet::undeclared() const {
  std::vector<std::string> out;
  for (const auto& [name, text] : given_) {
    const bool known = std::any_of(declared_.begin(), declared_.end(),
                                   [&](const Declared& d) { return d.name == name; });
    if (!known) out.push_back(name);
  }
  return out;
}

std::string ParamSet::unknown_message() const {
  const auto unknown = undeclared();
  if (unknown.empty()) return "";
  std::vector<std::string> names;
  for (const Declared& d : declared_) names.push_back(d.name);
  std::sort(names.begin(), names.end());
  std::string given;
  for (const auto& n : unknown) {
    if (!given.empty()) given += ", ";
    given += fmt::format("-p {}={}", n, given_.at(n));
  }
  return fmt::format("unknown parameter{} {} (the mission declares: {})",
                     unknown.size() > 1 ? "s" : "", given,
                     names.empty() ? "no parameters" : fmt::format("{}", fmt::join(names, ", ")));
}

std::pair<std::string, std::string> parse_param_assignment(std::string_view text) {
  const auto eq = text.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument(
        fmt::format("-p {}: expected name=value (e.g. -p side=2.5)", std::string(text)));
  }
  return {std::string(text.substr(0, eq)), std::string(text.substr(eq + 1))};
}

}  // namespace anguilla::mission
