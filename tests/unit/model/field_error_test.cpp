#include "runtime/model/field_error.h"

#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "runtime/model/eel_parameters.h"

namespace anguilla::model {
namespace {

TEST(FieldError, WhatDropsTheMarksAndRenderUsesTheCallersNames) {
  const FieldError e("steps_per_period", "`steps_per_period` = 3 at `period` = 6.28 is too few");
  EXPECT_STREQ(e.what(), "steps_per_period = 3 at period = 6.28 is too few");
  EXPECT_EQ(e.field(), "steps_per_period");
  EXPECT_EQ(e.render({{"steps_per_period", "--steps"}}), "--steps = 3 at period = 6.28 is too few");
  const FieldError in_file = e.prefixed("g`x.json: ");  // a prefix is not parsed for marks
  EXPECT_STREQ(in_file.what(), "g`x.json: steps_per_period = 3 at period = 6.28 is too few");
  EXPECT_EQ(in_file.render({{"period", "--period"}}),
            "g`x.json: steps_per_period = 3 at --period = 6.28 is too few");
}

TEST(CheckRange, NamesTheValueInFullAndTheBoundsCompactly) {
  EXPECT_NO_THROW(check_range("period", 6.28, 0.1, 1000.0));
  EXPECT_NO_THROW(check_range("period", 0.1, 0.1, 1000.0));  // bounds are inclusive
  try {
    check_range("period", -1e300, 0.1, std::numeric_limits<double>::max());
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_STREQ(e.what(), "period = -1e+300 is out of range [0.1, 1.79769e+308]");
  }
  try {
    check_range("mu_perp", std::numeric_limits<double>::quiet_NaN(), 0.0, 1000.0);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_STREQ(e.what(), "mu_perp = nan is not a finite number");
  }
  try {
    check_range("periods", 1000000000, 1, 1000);
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_STREQ(e.what(), "periods = 1000000000 is out of range [1, 1000]");
  }
  try {
    check_range("z0", 4.0, -3.0, 3.0, "`z0`[6]");
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "z0");
    EXPECT_EQ(e.render({{"z0", "--z0"}}), "--z0[6] = 4 is out of range [-3, 3]");
  }
}

TEST(Abbreviate, KeepsShortTextAndCutsLongText) {
  EXPECT_EQ(abbreviate("short"), "short");
  EXPECT_EQ(abbreviate(std::string(70000, 'x'), 8), "xxxxxxxx... (70000 characters)");
}

TEST(EelParameters, RangesNameTheField) {
  EelParameters p;
  p.mu_perp = 1e308;
  try {
    p.validate();
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "mu_perp");
    EXPECT_STREQ(e.what(), "mu_perp = 1e+308 is out of range [0, 1000]");
  }
  p = EelParameters{};
  p.mass = 1e-300;
  EXPECT_THROW(p.validate(), FieldError);
  EXPECT_THROW(drag_law_from_string(std::string(100, 'q')), FieldError);
}

}  // namespace
}  // namespace anguilla::model
