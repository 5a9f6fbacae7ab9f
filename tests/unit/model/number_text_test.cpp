#include "runtime/model/number_text.h"

#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::model {
namespace {

// Every form a person types for a number, against the value strtod gives for it.
TEST(NumberText, DecimalFormsParseToTheirValue) {
  for (const char* text : {"0", "1", "-1", "+1", "1.5", ".5", "5.", "-0.25", "1e3", "1E-3",
                           "+2.5e+2", "6.283185307179586", "1e-300", "1.7976931348623157e308"}) {
    double v = 0.0;
    ASSERT_EQ(parse_decimal(text, &v), NumberText::kOk) << text;
    EXPECT_EQ(v, std::strtod(text, nullptr)) << text;
  }
}

// What strtod takes but a strict reader must not: blanks, hex, trailing characters, signs
// doubled, empty text.
TEST(NumberText, NonDecimalTextIsMalformed) {
  for (const char* text :
       {"",    " ",   " 1",  "1 ", "1\n", "0x10", "0X1p3", "1:3",   "6.28x", "1,5",
        "++1", "+-1", "--1", "+",  "-",   "e5",   "1e",    "1.2.3", "one",   "1_000"}) {
    double v = 0.0;
    EXPECT_EQ(parse_decimal(text, &v), NumberText::kMalformed) << "'" << text << "'";
  }
}

TEST(NumberText, InfinityAndNanParseForTheCallerToRefuse) {
  double v = 0.0;
  ASSERT_EQ(parse_decimal("inf", &v), NumberText::kOk);
  EXPECT_TRUE(std::isinf(v));
  ASSERT_EQ(parse_decimal("nan", &v), NumberText::kOk);
  EXPECT_TRUE(std::isnan(v));
}

TEST(NumberText, BeyondTheTypeIsOutOfRange) {
  double d = 0.0;
  EXPECT_EQ(parse_decimal("1e400", &d), NumberText::kOutOfRange);
  EXPECT_EQ(parse_decimal("-1e400", &d), NumberText::kOutOfRange);
  std::int64_t i = 0;
  EXPECT_EQ(parse_decimal("9223372036854775808", &i), NumberText::kOutOfRange);
  ASSERT_EQ(parse_decimal("-9223372036854775808", &i), NumberText::kOk);
  EXPECT_EQ(i, std::numeric_limits<std::int64_t>::min());
  std::uint64_t u = 0;
  EXPECT_EQ(parse_decimal("18446744073709551616", &u), NumberText::kOutOfRange);
  ASSERT_EQ(parse_decimal("18446744073709551615", &u), NumberText::kOk);
  EXPECT_EQ(u, std::numeric_limits<std::uint64_t>::max());
}

// A nonzero double too close to 0 is its own result, not "out of range" (which callers told
// as "beyond [lo, hi]" or "not a finite number"): the law is strtod's, which rounds each to 0
// (or a subnormal it cannot keep) with ERANGE; the beyond-the-largest ones stay kOutOfRange.
TEST(NumberText, BelowTheSmallestDoubleIsTooSmallAndAboveTheLargestOutOfRange) {
  const std::string tiny_digits = "0." + std::string(400, '0') + "1";
  const std::string huge_digits = "1" + std::string(400, '0');
  for (const std::string& text :
       {std::string("1e-400"), std::string("-1e-400"), std::string("+1e-400"),
        std::string("2.4e-324"), std::string("1000e-330"), std::string("1E-99999999999999999999"),
        tiny_digits}) {
    errno = 0;
    const double by_strtod = std::strtod(text.c_str(), nullptr);
    ASSERT_EQ(errno, ERANGE) << text;
    ASSERT_LT(std::fabs(by_strtod), std::numeric_limits<double>::min()) << text;
    double v = 0.0;
    EXPECT_EQ(parse_decimal(text, &v), NumberText::kTooSmall) << text;
  }
  for (const std::string& text : {std::string("1e400"), std::string("-0.0001e400"),
                                  std::string("1e99999999999999999999"), huge_digits}) {
    errno = 0;
    ASSERT_TRUE(std::isinf(std::strtod(text.c_str(), nullptr))) << text;
    double v = 0.0;
    EXPECT_EQ(parse_decimal(text, &v), NumberText::kOutOfRange) << text;
  }
  // Subnormals and zeros written small are representable.
  double v = 1.0;
  EXPECT_EQ(parse_decimal("1e-310", &v), NumberText::kOk);
  EXPECT_EQ(v, std::strtod("1e-310", nullptr));
  EXPECT_EQ(parse_decimal("0e-400", &v), NumberText::kOk);
  EXPECT_EQ(v, 0.0);
}

TEST(NumberText, IntegersTakeDigitsOnly) {
  std::int64_t i = 0;
  ASSERT_EQ(parse_decimal("+42", &i), NumberText::kOk);
  EXPECT_EQ(i, 42);
  ASSERT_EQ(parse_decimal("-7", &i), NumberText::kOk);
  EXPECT_EQ(i, -7);
  for (const char* text : {"1.5", "1e3", "0x10", " 2", "2 ", "", "+", "08x"}) {
    EXPECT_EQ(parse_decimal(text, &i), NumberText::kMalformed) << "'" << text << "'";
  }
  std::uint64_t u = 0;
  EXPECT_EQ(parse_decimal("-1", &u), NumberText::kMalformed);  // not 2^64 - 1
  EXPECT_EQ(parse_decimal("-0", &u), NumberText::kMalformed);
}

}  // namespace
}  // namespace anguilla::model
