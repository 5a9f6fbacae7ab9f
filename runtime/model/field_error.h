#pragma once
/// \file
/// FieldError: a bad value, named by the field that holds it. The libraries name their own
/// fields (`steps_per_period`, `z0[3]`, `mu_perp`); whoever filled a field from somewhere else
/// (a command-line option, a file) shows the message with its own names: library errors never
/// name command-line flags, the command line maps them.
///
/// Field names are marked with backticks in the message: what() drops the marks, render()
/// replaces each marked name the caller knows by its own name (others keep theirs).
///
///   throw FieldError("steps_per_period", "`steps_per_period` = 3 is below 8");
///   e.what()                                       "steps_per_period = 3 is below 8"
///   e.render({{"steps_per_period", "--steps"}})    "--steps = 3 is below 8"
///
/// check_range() is the one range check: "`name` = value is out of range [lo, hi]", with the
/// value in full (shortest round-trip digits) and the bounds compactly (%g: 1.79769e+308).

#include <cmath>
#include <map>
#include <stdexcept>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace anguilla::model {

class FieldError : public std::invalid_argument {
 public:
  /// `field` is the name of the offending field (a root name like "z0", not "z0[3]");
  /// `message` marks every field name it mentions as `name`; `prefix` (not parsed for
  /// marks: a file path, say) goes in front as it is.
  FieldError(std::string field, std::string message, std::string prefix = {});

  const std::string& field() const { return field_; }
  /// The message with each marked name replaced by names[name] where given.
  std::string render(const std::map<std::string, std::string, std::less<>>& names) const;
  /// The same error with `prefix` in front of the message ("g.json: ").
  FieldError prefixed(std::string_view prefix) const;

 private:
  std::string field_;
  std::string marked_;
  std::string prefix_;
};

/// "1e+06", "0.1", "-3.14159": how a bound is printed in range errors.
std::string compact(double value);

/// `text` itself if it has at most `max` characters, else its first `max` characters, "..."
/// and its length: how a message quotes what a user typed or a file held (a 60 KB value is
/// not echoed back whole).
///   abbreviate(std::string(70000, 'x'), 8)   "xxxxxxxx... (70000 characters)"
std::string abbreviate(std::string_view text, std::size_t max = 60);

/// Throws FieldError(`field`) unless lo <= value <= hi (and value is finite); `name` is how
/// the value is named in the message (default: the field).
///   check_range("period", period, 0.1, 1000.0);   // "`period` = 1e+300 is out of range [0.1,
///   1000]"
template <typename T>
void check_range(const std::string& field, T value, T lo, T hi, std::string_view name = {}) {
  bool ok = lo <= value && value <= hi;
  if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(value);
  if (ok) return;
  const std::string shown = name.empty() ? "`" + field + "`" : std::string(name);
  if constexpr (std::is_floating_point_v<T>) {
    if (!std::isfinite(value))
      throw FieldError(field, fmt::format("{} = {} is not a finite number", shown, value));
  }
  throw FieldError(field,
                   fmt::format("{} = {} is out of range [{}, {}]", shown, value,
                               compact(static_cast<double>(lo)), compact(static_cast<double>(hi))));
}

}  // namespace anguilla::model
