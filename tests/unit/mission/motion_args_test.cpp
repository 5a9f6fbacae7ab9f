// Bad motion arguments: each is a Lua error naming the call, the argument and its value at the
// call's file:line, and nothing reaches the backend.
#include "runtime/mission/motion_args.h"

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

using testing::MissionRun;
using testing::run_source;
using testing::ScriptedBackend;

struct BadCall {
  const char* call;
  const char* message;
};

class BadMotionArgument : public ::testing::TestWithParam<BadCall> {};

TEST_P(BadMotionArgument, IsALuaErrorAndNothingMoves) {
  ScriptedBackend b;
  const MissionRun run = run_source(std::string("log.info('first')\n") + GetParam().call + "\n", b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
  EXPECT_NE(run.outcome.reason.find(GetParam().message), std::string::npos)
      << "reason: " << run.outcome.reason;
  EXPECT_TRUE(b.motions().empty());
  EXPECT_EQ(b.count("start"), 0);
  EXPECT_EQ(b.count("stop:"), 1);
}

INSTANTIATE_TEST_SUITE_P(
    Calls, BadMotionArgument,
    ::testing::Values(
        BadCall{"eel.forward{distance = 0/0}", "eel.forward: distance=nan is not a finite number"},
        BadCall{"eel.forward{distance = math.huge}", "distance=inf is not a finite number"},
        BadCall{"eel.forward{distance = -math.huge}", "distance=-inf is not a finite number"},
        BadCall{"eel.forward{distance = '1'}", "distance=\"1\" must be a number"},
        BadCall{"eel.forward{distance = true}", "distance=true must be a number"},
        BadCall{"eel.forward{distance = {}}", "distance=a table must be a number"},
        BadCall{"eel.forward{distance = 1, speed = 2}",
                "unknown argument 'speed' (expected distance, periods, timeout, on_fail)"},
        BadCall{"eel.forward{distance = 5}", "distance=5 is out of range: 0 < |distance| <= 3 m"},
        BadCall{"eel.forward{distance = 1e9}", "distance=1000000000 is out of range"},
        BadCall{"eel.forward{distance = 0}", "distance=0 is out of range"},
        BadCall{"eel.forward{distance = 1, periods = 2.5}", "periods=2.5 is not a whole number"},
        BadCall{"eel.forward{distance = 1, periods = 0}",
                "periods=0 is out of range: 1 <= periods <= 50"},
        BadCall{"eel.forward{distance = 1, periods = 1e6}", "periods=1000000 is out of range"},
        BadCall{"eel.forward{}", "eel.forward: missing argument 'distance'"},
        BadCall{"eel.forward()", "eel.forward needs a table of named arguments"},
        BadCall{"eel.forward(1)", "eel.forward takes a table of named arguments"},
        BadCall{"eel.forward({distance = 1}, 2)", "takes one table of named arguments"},
        BadCall{"eel.forward{1}", "unexpected positional argument [1]=1"},
        BadCall{"eel.forward{distance = 1, timeout = -1}",
                "timeout=-1 is out of range: 0 < timeout <= 86400 s"},
        BadCall{"eel.forward{distance = 1, timeout = 0/0}", "timeout=nan is not a finite number"},
        BadCall{"eel.forward{distance = 1, on_fail = 'ignore'}",
                "on_fail=\"ignore\" must be \"error\" or \"return\""},
        BadCall{"eel.forward(setmetatable({}, {__index = {distance = 1}}))",
                "missing argument 'distance'"},
        BadCall{"eel.turn{angle = 7}", "eel.turn: angle=7 is out of range: 0 < |angle| <= 3.14"},
        BadCall{"eel.turn{angle = 2^1024}", "angle=inf is not a finite number"},
        BadCall{"eel.turn{distance = 1}", "unknown argument 'distance'"},
        BadCall{"eel.parallel{distance = 1.5}",
                "eel.parallel: distance=1.5 is out of range: 0 < |distance| <= 1 m"},
        BadCall{"eel.hold{seconds = -1}", "eel.hold: seconds=-1 is out of range"},
        BadCall{"eel.hold{seconds = 1e9}", "seconds=1000000000 is out of range"},
        BadCall{"eel.go_to{x = 1e300, y = 0}", "eel.go_to: x=1e+300 is out of range: |x| <= 100 m"},
        BadCall{"eel.go_to{x = 0}", "eel.go_to: missing argument 'y'"},
        BadCall{"eel.go_to{x = 0, y = 0, heading = 100}", "heading=100 is out of range"},
        BadCall{"eel.go_to{x = 0, y = 0/0}", "y=nan is not a finite number"},
        BadCall{"eel.wait{seconds = 0/0}", "eel.wait: seconds=nan is not a finite number"},
        BadCall{"eel.wait{seconds = 1, timeout = 2}", "unknown argument 'timeout'"},
        BadCall{"eel.stop{distance = 1}",
                "unknown argument 'distance' (expected timeout, on_fail)"},
        BadCall{"eel.stop(5)", "eel.stop takes a table of named arguments"},
        BadCall{"eel.wait_until(5)", "the condition must be a function (got 5)"},
        BadCall{"eel.wait_until(function() end, {timeout = 0/0})",
                "timeout=nan must be a finite number"},
        BadCall{"eel.wait_until(function() end, {poll = 0})", "poll=0 is out of range"},
        BadCall{"eel.wait_until(function() end, {foo = 1})", "unknown option 'foo'"},
        BadCall{"eel.state(1)", "eel.state() takes no arguments"}),
    [](const ::testing::TestParamInfo<BadCall>& info) {
      std::string name = std::to_string(info.index) + "_";
      for (const char* c = info.param.call; *c != '\0' && name.size() < 60; ++c) {
        if (std::isalnum(static_cast<unsigned char>(*c)))
          name += *c;
        else if (name.back() != '_')
          name += '_';
      }
      return name;
    });

TEST(MotionArguments, LimitsAreInclusiveAndSignsAllowed) {
  ScriptedBackend b;
  const MissionRun run = run_source(R"(
eel.forward{distance = 3}
eel.forward{distance = -3, periods = 50}
eel.turn{angle = math.pi}
eel.turn{angle = -math.pi}
eel.parallel{distance = -1}
eel.go_to{x = -100, y = 100, heading = -2 * math.pi}
eel.stop{}
eel.stop{timeout = 5}
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  EXPECT_EQ(b.motions().size(), 8u);
}

TEST(MotionArguments, LimitsComeFromTheOptionsAndAreVisibleToTheMission) {
  ScriptedBackend b;
  MissionOptions o = testing::source_options(R"(
assert(eel.limits.forward == 0.5 and eel.limits.turn == math.pi and eel.limits.periods == 50)
eel.forward{distance = 0.6}
)");
  o.limits.max_forward_m = 0.5;
  const MissionRun run = testing::run_options(o, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_NE(run.outcome.reason.find("distance=0.6 is out of range: 0 < |distance| <= 0.5 m"),
            std::string::npos)
      << run.outcome.reason;
  EXPECT_TRUE(b.motions().empty());
}

TEST(MotionArguments, TheRejectedCallIsInTheTranscript) {
  ScriptedBackend b;
  const MissionRun run = run_source("eel.turn{angle = 0/0}", b);
  const auto calls = run.lines_of("call");
  ASSERT_EQ(calls.size(), 1u);
  EXPECT_EQ(calls[0]["fn"], "eel.turn");
  EXPECT_EQ(calls[0]["args"]["angle"], "nan");
  EXPECT_EQ(calls[0]["where"], "mission.lua:1");
  EXPECT_NE(calls[0]["error"].get<std::string>().find("angle=nan"), std::string::npos);
}

TEST(MotionArguments, ValidateRejectsNonPositiveLimits) {
  MotionLimits l;
  l.max_turn_rad = 0.0;
  EXPECT_THROW(l.validate(), std::invalid_argument);
  ScriptedBackend b;
  MissionOptions o = testing::source_options("eel.stop()");
  o.limits.max_forward_m = std::nan("");
  const MissionRun run = testing::run_options(o, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_NE(run.outcome.reason.find("limits.max_forward_m"), std::string::npos);
}

}  // namespace
}  // namespace anguilla::mission
