#pragma once
/// \file
/// Numbers read from text a person typed (command-line options, mission parameters, step
/// fields), strictly: all of the text is the number, written in decimal. No leading or
/// trailing blanks, no hex ("0x10"), no trailing characters ("1:3", "6.28x"), at most one
/// leading sign ('+' is allowed as well as '-'). strtod and strtol take all of those and
/// more, which is how "0x10" or " 2" used to pass as numbers (issue 10).
///
///   double v;
///   parse_decimal("1e-3", &v)     NumberText::kOk (v = 0.001)
///   parse_decimal("0x10", &v)     NumberText::kMalformed
///   parse_decimal("1e400", &v)    NumberText::kOutOfRange
///   parse_decimal("1e-400", &v)   NumberText::kTooSmall: nonzero, but would round to 0
///   parse_decimal("inf", &v)      NumberText::kOk (v = inf): the caller checks finiteness
///
/// Callers turn the result into a message naming the value and where it came from; a
/// kTooSmall is told with kTooSmallText, the same words for every caller:
///   "--fixes 1e-400 is too small for a double (it would round to 0)".

#include <cstdint>
#include <string_view>

namespace anguilla::model {

enum class NumberText {
  kOk,
  kMalformed,   ///< not a decimal number in all of the text
  kOutOfRange,  ///< a number, but beyond the type (1e400 for a double, 2^63 for an int64)
  kTooSmall,    ///< a nonzero double too close to 0 to represent (1e-400): it would round to 0
};

/// How a kTooSmall value is reported, after the value and where it came from.
inline constexpr std::string_view kTooSmallText = "is too small for a double (it would round to 0)";

/// A double in decimal or scientific notation (std::chars_format::general); "inf" and "nan"
/// parse (kOk): callers that want a finite value check std::isfinite.
NumberText parse_decimal(std::string_view text, double* value);
/// A signed integer in decimal digits.
NumberText parse_decimal(std::string_view text, std::int64_t* value);
/// An unsigned integer in decimal digits; a '-' sign is malformed (not wrapped around).
NumberText parse_decimal(std::string_view text, std::uint64_t* value);

}  // namespace anguilla::model
