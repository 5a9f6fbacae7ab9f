#include "runtime/model/number_text.h"

#include <charconv>
#include <system_error>

namespace anguilla::model {

namespace {

// from_chars on all of `text`, with one leading '+' allowed (from_chars takes only '-').
template <typename T, typename... Format>
NumberText parse_all(std::string_view text, T* value, Format... format) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  const auto r = std::from_chars(text.data(), text.data() + text.size(), *value, format...);
  if (r.ec == std::errc::result_out_of_range) return NumberText::kOutOfRange;
  if (r.ec != std::errc() || r.ptr != text.data() + text.size()) return NumberText::kMalformed;
  return NumberText::kOk;
}

}  // namespace

NumberText parse_decimal(std::string_view text, double* value) {
  return parse_all(text, value, std::chars_format::general);
}

NumberText parse_decimal(std::string_view text, std::int64_t* value) {
  return parse_all(text, value);
}

NumberText parse_decimal(std::string_view text, std::uint64_t* value) {
  if (text.starts_with('-')) return NumberText::kMalformed;
  return parse_all(text, value);
}

}  // namespace anguilla::model
