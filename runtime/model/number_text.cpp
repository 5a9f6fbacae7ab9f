#include "runtime/model/number_text.h"

#include <algorithm>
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

// For a decimal `text` that from_chars found beyond a double: whether its magnitude is below
// 1 (an underflow, 1e-400, 0.000...1) rather than above (an overflow, 1e400). Only the sign of
// the decimal order of its first nonzero digit matters: a double holds every order in
// [-307, 308], so an out-of-range order is far from 0.
bool below_one(std::string_view text) {
  if (!text.empty() && (text[0] == '+' || text[0] == '-')) text.remove_prefix(1);
  const std::size_t e = text.find_first_of("eE");
  const std::string_view mantissa = text.substr(0, e);
  long long exponent = 0;
  if (e != std::string_view::npos) {
    std::string_view digits = text.substr(e + 1);
    const bool negative = digits.starts_with('-');
    if (digits.starts_with('-') || digits.starts_with('+')) digits.remove_prefix(1);
    for (const char c : digits) {  // saturates: beyond 1e9 only the sign counts
      if (exponent < 1'000'000'000) exponent = exponent * 10 + (c - '0');
    }
    if (negative) exponent = -exponent;
  }
  const std::size_t point = std::min(mantissa.find('.'), mantissa.size());
  const std::size_t first = mantissa.find_first_of("123456789");
  if (first == std::string_view::npos) return true;  // all zeros: not out of range anyway
  const long long order = first < point ? static_cast<long long>(point - first) - 1
                                        : -static_cast<long long>(first - point);
  return order + exponent < 0;
}

}  // namespace

NumberText parse_decimal(std::string_view text, double* value) {
  const NumberText r = parse_all(text, value, std::chars_format::general);
  if (r == NumberText::kOutOfRange && below_one(text)) return NumberText::kTooSmall;
  return r;
}

NumberText parse_decimal(std::string_view text, std::int64_t* value) {
  return parse_all(text, value);
}

NumberText parse_decimal(std::string_view text, std::uint64_t* value) {
  if (text.starts_with('-')) return NumberText::kMalformed;
  return parse_all(text, value);
}

}  // namespace anguilla::model
