#pragma once
/// \file
/// A checked reader of YAML files (yaml-cpp): every value is read together with its dotted key
/// path ("can.node_ids[2]") and its 1-based line, so that any refusal reads
///   "<file>:<line>: <key.path>: <why> (got <value>)".
/// Types are strict: a number must be a plain (unquoted) finite number, an integer has no
/// fraction, a flag is true or false, a list is a list and a section a map. A file is read
/// against a table of the keys it may hold (KeySpec), in file order, so the first problem
/// in the file is the one reported; an unknown key names the nearest known one.
///
/// Example:
///   const std::string file = "mine.yaml";  // must outlive every YamlValue of it
///   double rate = 0;
///   std::vector<KeySpec> keys{KeySpec::leaf(
///       "rate_hz", [&](const YamlValue& v) { rate = v.number(closed(10, 2000, "Hz")); })};
///   read_section(YamlValue(parse_yaml(text, file), "", 1, file), keys, key_paths(keys), {});

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "runtime/config/robot_config.h"

namespace anguilla::config {

/// Longest value echoed in a message; longer ones end in "...".
inline constexpr std::size_t kMaxEcho = 60;

/// The ConfigError "<file>:<line>: <key>: <why> (got <got>)", `got` truncated to kMaxEcho.
ConfigError config_error(const std::string& file, int line, const std::string& key,
                         const std::string& why, const std::string& got);

/// A range of numbers, each end closed or open, with a unit for messages:
/// closed(10, 2000, "Hz") describes itself as "[10, 2000] Hz", open_closed(0, 600, "s") as
/// "(0, 600] s".
struct Range {
  double lo = 0.0;
  double hi = 0.0;
  bool lo_open = false;
  bool hi_open = false;
  std::string_view unit;

  bool contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  std::string describe() const;
};
inline Range closed(double lo, double hi, std::string_view unit = {}) {
  return {lo, hi, false, false, unit};
}
inline Range open_closed(double lo, double hi, std::string_view unit = {}) {
  return {lo, hi, true, false, unit};
}

/// One value of a YAML file and where it is: its file, its line (1-based; for a key's value,
/// the key's line) and its dotted key path. Every accessor checks the type and throws
/// ConfigError naming the path, the line and the value. `file` is held by reference.
class YamlValue {
 public:
  YamlValue(YAML::Node node, std::string path, int line, const std::string& file);

  const YAML::Node& node() const { return node_; }
  const std::string& path() const { return path_; }
  int line() const { return line_; }
  const std::string& file() const { return *file_; }
  /// The value as written (maps and lists in flow style, quoted text in quotes, "null"),
  /// cut to kMaxEcho characters.
  std::string echo() const;
  /// Throws ConfigError "<file>:<line>: <path>: <why> (got <echo()>)".
  [[noreturn]] void fail(const std::string& why) const;

  /// A plain (unquoted) finite number: 3, -1.5, 1e-6. ".nan", ".inf", "nan" are refused.
  double number() const;
  /// number(), which must lie in `range` ("must be in [10, 2000] Hz").
  double number(const Range& range) const;
  /// A plain integer in [lo, hi]: decimal, 0x.. hexadecimal or 0o.. octal.
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const;
  /// A plain integer in 0..2^64-1.
  std::uint64_t unsigned_integer() const;
  /// true or false (also True/TRUE/False/FALSE); yes/no/on/off are refused as ambiguous.
  bool boolean() const;
  /// Any scalar's text (quoted or not); null is refused.
  std::string text() const;
  /// Whether the value is a list ([a, b] or "- a" lines).
  bool is_list() const { return node_.IsSequence(); }
  /// The elements of a list, each with its own line and the path "<path>[i]".
  std::vector<YamlValue> list() const;

 private:
  std::string plain_scalar(const char* expected) const;  ///< unquoted scalar text or fail()
  std::string kind() const;                              ///< "a list", "a map", "null", ...

  YAML::Node node_;
  std::string path_;
  int line_;
  const std::string* file_;
};

/// One key a section may hold: a leaf, read by `read`, or a subsection with its own keys.
struct KeySpec {
  std::string key;
  std::function<void(const YamlValue&)> read;  ///< leaves only
  std::vector<KeySpec> keys;                   ///< subsections only

  static KeySpec leaf(std::string key, std::function<void(const YamlValue&)> read) {
    return {std::move(key), std::move(read), {}};
  }
  static KeySpec section(std::string key, std::vector<KeySpec> keys) {
    return {std::move(key), {}, std::move(keys)};
  }
  bool is_section() const { return !read; }
};

/// The dotted path of every key in `keys`, sections and leaves, depth first in table order
/// ("can", "can.interface", ...). With `leaves_only`, leaves alone.
std::vector<std::string> key_paths(const std::vector<KeySpec>& keys, bool leaves_only = false,
                                   const std::string& prefix = {});

/// Reads the map `section` against `keys`, entry by entry in file order. Refuses a section
/// that is not a map (null reads as an empty section), a key given twice (naming the first
/// line), and an unknown key (naming the nearest of `keys` and of `all_paths`, every known
/// path of the file). Each leaf is read by its KeySpec::read, then passed to `on_read`
/// together with every subsection (for cross-checks that need a key's line and value).
void read_section(const YamlValue& section, const std::vector<KeySpec>& keys,
                  const std::vector<std::string>& all_paths,
                  const std::function<void(const YamlValue&)>& on_read);

/// Parses YAML text holding one document (empty text is an empty document). A syntax error
/// throws ConfigError "<file>:<line>: (yaml): <yaml-cpp's reason> at column <c> (got <that
/// line>)"; several documents are refused too.
YAML::Node parse_yaml(const std::string& text, const std::string& file);

/// Levenshtein distance (insertions, deletions, substitutions), for "did you mean".
std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace anguilla::config
