#include "runtime/config/yaml_reader.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <limits>
#include <map>
#include <system_error>

#include <fmt/format.h>

#include "runtime/model/number_text.h"

namespace anguilla::config {

namespace {

/// yaml-cpp marks are 0-based, -1 when unknown.
int line_of(const YAML::Node& node, int fallback) {
  const int line = node.Mark().line;
  return line >= 0 ? line + 1 : fallback;
}

std::string truncated(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  if (s.size() > kMaxEcho) s = s.substr(0, kMaxEcho - 3) + "...";
  return s;
}

std::string_view last_component(std::string_view path) {
  const auto dot = path.rfind('.');
  return dot == std::string_view::npos ? path : path.substr(dot + 1);
}

/// The YAML 1.2 spellings of infinity and not-a-number (from_chars knows "inf" and "nan").
bool is_yaml_special_float(std::string_view s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.remove_prefix(1);
  for (std::string_view special : {".inf", ".Inf", ".INF", ".nan", ".NaN", ".NAN"})
    if (s == special) return true;
  return false;
}

/// Integer text with an optional sign and a 0x / 0o prefix; false if it is not one.
template <typename Int>
std::errc parse_integer(std::string_view s, Int* out) {
  bool negative = false;
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) {
    negative = s[0] == '-';
    s.remove_prefix(1);
  }
  int base = 10;
  if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X' || s[1] == 'o')) {
    base = s[1] == 'o' ? 8 : 16;
    s.remove_prefix(2);
  }
  if (s.empty() || s[0] == '+' || s[0] == '-') return std::errc::invalid_argument;
  std::string digits;
  if (negative) digits.push_back('-');
  digits.append(s);
  const char* end = digits.data() + digits.size();
  const auto [ptr, ec] = std::from_chars(digits.data(), end, *out, base);
  if (ec != std::errc{}) return ec;
  return ptr == end ? std::errc{} : std::errc::invalid_argument;
}

}  // namespace

ConfigError config_error(const std::string& file, int line, const std::string& key,
                         const std::string& why, const std::string& got) {
  return ConfigError(file, line, key,
                     fmt::format("{}:{}: {}: {} (got {})", file, line,
                                 key.empty() ? "(top level)" : key, why, truncated(got)));
}

std::string Range::describe() const {
  return fmt::format("{}{:g}, {:g}{}{}{}", lo_open ? '(' : '[', lo, hi, hi_open ? ')' : ']',
                     unit.empty() ? "" : " ", unit);
}

YamlValue::YamlValue(YAML::Node node, std::string path, int line, const std::string& file)
    : node_(std::move(node)), path_(std::move(path)), line_(line), file_(&file) {}

std::string YamlValue::echo() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null";
  if (node_.IsScalar())
    return truncated(node_.Tag() == "!" ? '"' + node_.Scalar() + '"' : node_.Scalar());
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << node_;
  return truncated(out.c_str());
}

void YamlValue::fail(const std::string& why) const {
  throw config_error(*file_, line_, path_, why, echo());
}

std::string YamlValue::kind() const {
  if (!node_.IsDefined() || node_.IsNull()) return "null (an empty value)";
  if (node_.IsSequence()) return "a list";
  if (node_.IsMap()) return "a map";
  if (node_.Tag() == "!") return "quoted text";
  if (node_.Tag() != "?") return fmt::format("a value tagged {}", node_.Tag());
  return "a single value";
}

std::string YamlValue::plain_scalar(const char* expected) const {
  if (!node_.IsScalar() || node_.Tag() != "?")
    fail(fmt::format("expected {}, got {}", expected, kind()));
  return node_.Scalar();
}

double YamlValue::number() const {
  std::string s = plain_scalar("a number");
  if (is_yaml_special_float(s)) fail("must be a finite number");
  double v = 0.0;
  switch (model::parse_decimal(s, &v)) {  // the one strict reader of typed numbers
    case model::NumberText::kOk:
      break;
    case model::NumberText::kMalformed:
      fail("expected a number");
    case model::NumberText::kOutOfRange:
      fail("must be a finite number");
    case model::NumberText::kTooSmall:
      fail(std::string(model::kTooSmallText));
  }
  if (!std::isfinite(v)) fail("must be a finite number");
  return v;
}

double YamlValue::number(const Range& range) const {
  const double v = number();
  if (!range.contains(v)) fail("must be in " + range.describe());
  return v;
}

std::int64_t YamlValue::integer(std::int64_t lo, std::int64_t hi) const {
  const std::string s = plain_scalar("an integer");
  std::int64_t v = 0;
  const std::errc ec = parse_integer(s, &v);
  if (ec == std::errc::result_out_of_range || (ec == std::errc{} && (v < lo || v > hi)))
    fail(fmt::format("must be an integer in {}..{}", lo, hi));
  if (ec != std::errc{}) {
    double d = 0.0;
    const auto [ptr, dec] = std::from_chars(s.data(), s.data() + s.size(), d);
    fail(dec == std::errc{} && ptr == s.data() + s.size() ? "expected an integer (no fraction)"
                                                          : "expected an integer");
  }
  return v;
}

std::uint64_t YamlValue::unsigned_integer() const {
  const std::string s = plain_scalar("an integer");
  std::uint64_t v = 0;
  const std::errc ec = s.starts_with('-') ? std::errc::result_out_of_range : parse_integer(s, &v);
  if (ec == std::errc::result_out_of_range) fail("must be an integer in 0..2^64-1");
  if (ec != std::errc{}) fail("expected an integer");
  return v;
}

bool YamlValue::boolean() const {
  const std::string s = plain_scalar("true or false");
  if (s == "true" || s == "True" || s == "TRUE") return true;
  if (s == "false" || s == "False" || s == "FALSE") return false;
  fail("expected true or false");
}

std::string YamlValue::text() const {
  if (!node_.IsDefined() || node_.IsNull())
    fail("expected text, got null (an empty value, or a bare ~: quote it)");
  if (!node_.IsScalar()) fail(fmt::format("expected text, got {}", kind()));
  return node_.Scalar();
}

std::vector<YamlValue> YamlValue::list() const {
  if (!node_.IsSequence()) fail(fmt::format("expected a list, got {}", kind()));
  std::vector<YamlValue> elements;
  for (std::size_t i = 0; i < node_.size(); ++i) {
    const YAML::Node element = node_[i];
    elements.emplace_back(element, fmt::format("{}[{}]", path_, i), line_of(element, line_),
                          *file_);
  }
  return elements;
}

std::vector<std::string> key_paths(const std::vector<KeySpec>& keys, bool leaves_only,
                                   const std::string& prefix) {
  std::vector<std::string> paths;
  for (const KeySpec& k : keys) {
    const std::string path = prefix.empty() ? k.key : prefix + "." + k.key;
    if (!k.is_section() || !leaves_only) paths.push_back(path);
    if (k.is_section()) {
      std::vector<std::string> sub = key_paths(k.keys, leaves_only, path);
      paths.insert(paths.end(), sub.begin(), sub.end());
    }
  }
  return paths;
}

void read_section(const YamlValue& section, const std::vector<KeySpec>& keys,
                  const std::vector<std::string>& all_paths,
                  const std::function<void(const YamlValue&)>& on_read) {
  const YAML::Node& node = section.node();
  if (!node.IsDefined() || node.IsNull()) return;
  if (!node.IsMap())
    section.fail(fmt::format("expected a section (a map of keys), got {}",
                             section.is_list() ? "a list" : "a single value"));
  const std::string prefix = section.path().empty() ? "" : section.path() + ".";
  std::map<std::string, int> first_line;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const YAML::Node key = it->first;  // copies (shared handles): it-> is a temporary
    const int line = line_of(key, section.line());
    if (!key.IsScalar())
      YamlValue(key, section.path(), line, section.file()).fail("a key must be plain text");
    const std::string name = key.Scalar();
    const YamlValue value(YAML::Node(it->second), prefix + name, line, section.file());
    if (const auto first = first_line.find(name); first != first_line.end())
      value.fail(fmt::format("key given twice (first on line {})", first->second));
    first_line.emplace(name, line);

    const auto spec =
        std::find_if(keys.begin(), keys.end(), [&](const KeySpec& k) { return k.key == name; });
    if (spec == keys.end()) {
      // Nearest known key by edit distance to its name (or its full path, for a dotted key);
      // a name that contains the other (rate / rate_hz) counts as 1. Keys of this section
      // win ties and beat the rest of the file by 1.
      std::string best;
      std::size_t best_score = std::numeric_limits<std::size_t>::max();
      auto consider = [&](const std::string& candidate, std::size_t penalty) {
        const std::string_view last = last_component(candidate);
        std::size_t d =
            std::min(edit_distance(name, last), edit_distance(prefix + name, candidate));
        const bool contains =
            name.size() >= 3 && last.size() >= 3 &&
            (last.find(name) != std::string_view::npos || name.find(last) != std::string::npos);
        if (contains) d = std::min<std::size_t>(d, 1);
        if (d + penalty < best_score) best_score = d + penalty, best = candidate;
      };
      for (const KeySpec& k : keys) consider(prefix + k.key, 0);
      for (const std::string& p : all_paths) consider(p, 1);
      value.fail(fmt::format("unknown key; did you mean {}?", best));
    }
    if (spec->is_section())
      read_section(value, spec->keys, all_paths, on_read);
    else
      spec->read(value);
    if (on_read) on_read(value);
  }
}

YAML::Node parse_yaml(const std::string& text, const std::string& file) {
  auto line_text = [&](int line) -> std::string {
    std::size_t begin = 0;
    for (int l = 1; l < line && begin != std::string::npos; ++l) {
      begin = text.find('\n', begin);
      if (begin != std::string::npos) ++begin;
    }
    if (begin == std::string::npos || begin >= text.size()) return "end of file";
    std::string s = text.substr(begin, text.find('\n', begin) - begin);
    s.erase(0, s.find_first_not_of(" \t"));
    return s;
  };
  std::vector<YAML::Node> documents;
  try {
    documents = YAML::LoadAll(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line >= 0 ? e.mark.line + 1 : 0;
    const std::string why = e.mark.column >= 0 ? fmt::format("YAML syntax error: {} at column {}",
                                                             e.msg, e.mark.column + 1)
                                               : fmt::format("YAML syntax error: {}", e.msg);
    throw ConfigError(
        file, line, "",
        fmt::format("{}:{}: (yaml): {} (got {})", file, line, why, truncated(line_text(line))));
  }
  if (documents.size() > 1) {
    const int line = line_of(documents[1], 0);
    throw ConfigError(file, line, "",
                      fmt::format("{}:{}: (yaml): expected one YAML document, found {} (got {})",
                                  file, line, documents.size(), truncated(line_text(line))));
  }
  return documents.empty() ? YAML::Node() : documents.front();
}

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diagonal = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t above = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] != b[j - 1])});
      diagonal = above;
    }
  }
  return row[b.size()];
}

}  // namespace anguilla::config
