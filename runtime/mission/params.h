#pragma once
/// \file
/// Mission parameters: `mission.param(name, default, {min=, max=})` in the mission, set from
/// the command line with `-p name=value`. The default's type decides how the text of a -p
/// value is read: a number (an integer default takes integers only), a boolean ("true" or
/// "false") or a string (the text as typed). Numbers are checked against min/max, and so is
/// the default. A -p name the mission never declares is an error, raised at the mission's
/// first motion (or at its end if it never moves), so a typo stops the mission before
/// anything moves; parameters are therefore declared before the first motion.
///
/// Example:
///   ParamSet params({{"side", "2.5"}});
///   ParamValue side = params.declare("side", ParamValue::number(1.0), {0.2, 3.0});  // 2.5
///   params.unknown_message();   // "" (every -p name was declared)

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace anguilla::mission {

struct ParamValue {
  enum class Type { kNumber, kInteger, kBoolean, kString };
  Type type = Type::kNumber;
  double number = 0.0;
  long long integer = 0;
  bool boolean = false;
  std::string text;

  static ParamValue number_value(double v);
  static ParamValue integer_value(long long v);
  static ParamValue boolean_value(bool v);
  static ParamValue string_value(std::string v);
  /// "2.5", "3", "true", "\"north\"" (strings quoted), for messages and the transcript.
  std::string to_string() const;
  /// The value as a double (numbers and integers only).
  double as_double() const {
    return type == Type::kInteger ? static_cast<double>(integer) : number;
  }
};

const char* to_string(ParamValue::Type type);

struct ParamRange {
  std::optional<double> min, max;
};

class ParamSet {
 public:
  /// `given`: -p name -> text as typed.
  explicit ParamSet(std::map<std::string, std::string> given = {});

  /// Declares a parameter and returns its value: the -p text read as the default's type, or
  /// the default. Throws std::invalid_argument with a message naming the parameter and value
  /// (a bad name, a non-numeric range on a non-number, min > max, the default or the value out
  /// of range or of the wrong type, a second declaration with another default).
  ParamValue declare(const std::string& name, const ParamValue& default_value,
                     const ParamRange& range);

  /// -p names never declared, sorted.
  std::vector<std::string> undeclared() const;
  /// "" if every -p name was declared, else "unknown parameter -p sidee=2 (the mission
  /// declares: laps, side)".
  std::string unknown_message() const;

  struct Declared {
    std::string name;
    ParamValue value;
    ParamValue default_value;
    ParamRange range;
    bool from_command_line = false;
  };
  const std::vector<Declared>& declared() const { return declared_; }
  const std::map<std::string, std::string>& given() const { return given_; }

 private:
  std::map<std::string, std::string> given_;
  std::vector<Declared> declared_;
};

/// Splits "-p" text "name=value" (the value may contain '='). Throws std::invalid_argument
/// naming the text if there is no '=' or the name is empty.
std::pair<std::string, std::string> parse_param_assignment(std::string_view text);

}  // namespace anguilla::mission
