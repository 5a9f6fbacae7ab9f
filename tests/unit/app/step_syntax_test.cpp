#include "runtime/app/step_syntax.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace anguilla::app {
namespace {

using control::StepKind;
constexpr double kPi = std::numbers::pi;

struct Good {
  std::string text;
  StepKind kind;
  double amount;
  std::optional<int> periods;
};

TEST(StepSyntax, EveryDocumentedFormParses) {
  const std::vector<Good> good = {
      {"forward:3", StepKind::kForward, 3.0, std::nullopt},
      {"forward:-1.5", StepKind::kForward, -1.5, std::nullopt},
      {"forward:2.5m", StepKind::kForward, 2.5, std::nullopt},
      {"forward:+1e2", StepKind::kForward, 100.0, std::nullopt},
      {"forward:-100m", StepKind::kForward, -100.0, std::nullopt},
      {"forward:2:4", StepKind::kForward, 2.0, 4},
      {"forward:2m:4periods", StepKind::kForward, 2.0, 4},
      {"forward:2:1period", StepKind::kForward, 2.0, 1},
      {"forward:0.5:1000", StepKind::kForward, 0.5, 1000},
      {"turn:1.5", StepKind::kTurn, 1.5, std::nullopt},
      {"turn:0.5rad:3periods", StepKind::kTurn, 0.5, 3},
      {"turn:90deg", StepKind::kTurn, kPi / 2, std::nullopt},
      {"turn:-45deg:2", StepKind::kTurn, -kPi / 4, 2},
      {"turn:180deg", StepKind::kTurn, kPi, std::nullopt},
      {"turn:-180deg", StepKind::kTurn, -kPi, std::nullopt},
      {"turn:3.14159", StepKind::kTurn, 3.14159, std::nullopt},
      {"parallel:0.5", StepKind::kParallel, 0.5, std::nullopt},
      {"parallel:-0.25m:2", StepKind::kParallel, -0.25, 2},
      {"hold:2", StepKind::kHold, 2.0, std::nullopt},
      {"hold:2.5s", StepKind::kHold, 2.5, std::nullopt},
      {"hold:0", StepKind::kHold, 0.0, std::nullopt},
      {"hold:86400s", StepKind::kHold, 86400.0, std::nullopt},
      {"stop", StepKind::kStop, 0.0, std::nullopt},
  };
  for (const Good& g : good) {
    SCOPED_TRACE(g.text);
    const control::StepRequest r = parse_step(g.text);
    EXPECT_EQ(r.kind, g.kind);
    EXPECT_NEAR(r.amount, g.amount, 1e-15 * (1 + std::abs(g.amount)));
    EXPECT_EQ(r.periods, g.periods);
    EXPECT_FALSE(r.timeout);
    EXPECT_EQ(r.label, g.text);
  }
}

struct Bad {
  std::string text;
  std::string why;  ///< part of the message besides the step text
};

TEST(StepSyntax, BadStepsAreErrorsNamingTheText) {
  const std::vector<Bad> bad = {
      {"", "unknown step ''"},
      {"fly:1", "unknown step 'fly'"},
      {"Forward:1", "unknown step 'Forward'"},
      {"forward", "needs a value"},
      {"turn", "needs a value"},
      {"hold", "needs a value"},
      {"forward:", "distance '' is not a finite number"},
      {"forward::3", "distance ''"},
      {"forward:1x", "distance '1x'"},
      {"forward:1mm", "distance '1mm'"},
      {"forward:m", "distance 'm'"},
      {"forward:1.2.3", "distance '1.2.3'"},
      {"forward:nan", "distance 'nan'"},
      {"forward:NaN", "distance 'NaN'"},
      {"forward:inf", "distance 'inf'"},
      {"forward:-infinity", "distance '-infinity'"},
      {"forward:1e400", "distance '1e400'"},
      {"forward:-1e400m", "distance '-1e400m'"},
      {"forward: 1", "distance ' 1'"},
      {"forward:1 ", "distance '1 '"},
      {"forward:0x10", "distance '0x10'"},
      {"forward:100.5", "outside [-100, 100]"},
      {"parallel:-101", "outside [-100, 100]"},
      {"forward:1:2:3", "too many ':' fields"},
      {"forward:1:", "periods ''"},
      {"forward:1:0", "periods '0'"},
      {"forward:1:1001", "periods '1001'"},
      {"forward:1:-2", "periods '-2'"},
      {"forward:1:2.5", "periods '2.5'"},
      {"forward:1:periods", "periods 'periods'"},
      {"forward:1:4 periods", "periods '4 periods'"},
      {"forward:1: 4", "periods ' 4'"},
      {"forward:1:99999999999999999999", "periods '99999999999999999999'"},
      {"turn:181deg", "beyond +-pi"},
      {"turn:-3.2", "beyond +-pi"},
      {"turn:90 deg", "angle '90 deg'"},
      {"turn:deg", "angle 'deg'"},
      {"turn:1e400deg", "angle '1e400deg'"},
      {"turn:90degrees", "angle '90degrees'"},
      {"hold:-1", "outside [0, 86400]"},
      {"hold:86401", "outside [0, 86400]"},
      {"hold:2m", "duration '2m'"},
      {"hold:1e-400", "duration '1e-400' is too small for a double (it would round to 0)"},
      {"forward:-1e-400m", "distance '-1e-400m' is too small for a double (it would round to 0)"},
      {"hold:nan", "duration 'nan'"},
      {"hold:2:3", "too many ':' fields"},
      {"stop:1", "too many ':' fields"},
  };
  for (const Bad& b : bad) {
    try {
      const control::StepRequest r = parse_step(b.text);
      ADD_FAILURE() << "'" << b.text << "' was accepted (amount " << r.amount << ")";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("--do " + b.text + ":"), std::string::npos)
          << "'" << b.text << "': " << what;
      EXPECT_NE(what.find(b.why), std::string::npos) << "'" << b.text << "': " << what;
    }
  }
}

}  // namespace
}  // namespace anguilla::app
