#include "runtime/app/step_syntax.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "runtime/model/number_text.h"

namespace anguilla::app {

namespace {

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::size_t start = 0;
  for (;;) {
    const std::size_t k = s.find(sep, start);
    out.push_back(s.substr(start, k - start));
    if (k == std::string::npos) return out;
    start = k + 1;
  }
}

/// A finite number with an optional unit suffix from `units` (the suffix's factor applies).
double number(const std::string& step, const std::string& text,
              std::initializer_list<std::pair<const char*, double>> units, const char* what) {
  double factor = 1.0;
  std::string digits = text;
  for (const auto& [suffix, f] : units) {
    const std::string sfx(suffix);
    if (digits.size() > sfx.size() && digits.ends_with(sfx)) {
      digits.resize(digits.size() - sfx.size());
      factor = f;
      break;
    }
  }
  double v = 0.0;
  const model::NumberText r = model::parse_decimal(digits, &v);
  if (r == model::NumberText::kTooSmall)
    throw std::invalid_argument(
        fmt::format("--do {}: {} '{}' {}", step, what, text, model::kTooSmallText));
  if (r != model::NumberText::kOk || !std::isfinite(v))
    throw std::invalid_argument(
        fmt::format("--do {}: {} '{}' is not a finite number", step, what, text));
  return v * factor;
}

}  // namespace

control::StepRequest parse_step(const std::string& text) {
  using control::StepKind;
  const std::vector<std::string> parts = split(text, ':');
  control::StepRequest r;
  r.label = text;
  const std::string& kind = parts[0];
  std::size_t max_parts = 3;
  if (kind == "forward") {
    r.kind = StepKind::kForward;
  } else if (kind == "turn") {
    r.kind = StepKind::kTurn;
  } else if (kind == "parallel") {
    r.kind = StepKind::kParallel;
  } else if (kind == "hold") {
    r.kind = StepKind::kHold;
    max_parts = 2;
  } else if (kind == "stop") {
    r.kind = StepKind::kStop;
    max_parts = 1;
  } else {
    throw std::invalid_argument(fmt::format(
        "--do {}: unknown step '{}' (forward:D, turn:A, parallel:D, hold:S, stop)", text, kind));
  }
  if (parts.size() > max_parts)
    throw std::invalid_argument(fmt::format("--do {}: too many ':' fields for {}", text, kind));
  if (r.kind != StepKind::kStop && parts.size() < 2)
    throw std::invalid_argument(
        fmt::format("--do {}: {} needs a value ({}:...)", text, kind, kind));
  switch (r.kind) {
    case StepKind::kForward:
    case StepKind::kParallel:
      r.amount = number(text, parts[1], {{"m", 1.0}}, "distance");
      if (std::abs(r.amount) > 100.0)
        throw std::invalid_argument(
            fmt::format("--do {}: distance {:g} m is outside [-100, 100]", text, r.amount));
      break;
    case StepKind::kTurn:
      r.amount = number(text, parts[1], {{"deg", std::numbers::pi / 180.0}, {"rad", 1.0}}, "angle");
      if (std::abs(r.amount) > std::numbers::pi + 1e-12)
        throw std::invalid_argument(fmt::format(
            "--do {}: angle {:.4g} rad is beyond +-pi (180deg): split it into several turns", text,
            r.amount));
      break;
    case StepKind::kHold:
      r.amount = number(text, parts[1], {{"s", 1.0}}, "duration");
      if (r.amount < 0.0 || r.amount > 86400.0)
        throw std::invalid_argument(
            fmt::format("--do {}: duration {:g} s is outside [0, 86400]", text, r.amount));
      break;
    case StepKind::kStop:
    case StepKind::kDrive:  // teleop's, not a --do step
      break;
  }
  if (parts.size() == 3) {
    std::string n = parts[2];
    if (n.ends_with("periods"))
      n.resize(n.size() - 7);
    else if (n.ends_with("period"))
      n.resize(n.size() - 6);
    std::int64_t v = 0;
    // Digits only: no sign either.
    if (n.find_first_not_of("0123456789") != std::string::npos ||
        model::parse_decimal(n, &v) != model::NumberText::kOk || v < 1 || v > 1000)
      throw std::invalid_argument(
          fmt::format("--do {}: periods '{}' must be a whole number in 1..1000", text, parts[2]));
    r.periods = static_cast<int>(v);
  }
  return r;
}

}  // namespace anguilla::app
