// mission.param and -p: values read as the default's type, ranges checked, unknown -p names an
// error before anything moves.
#include "runtime/mission/params.h"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

using testing::MissionRun;
using testing::ScriptedBackend;

MissionRun run_with(const std::string& source, std::map<std::string, std::string> params,
                    ScriptedBackend& b) {
  MissionOptions o = testing::source_options(source);
  o.params = std::move(params);
  return testing::run_options(o, b);
}

TEST(ParamSet, ReadsTheCommandLineAsTheDefaultsType) {
  ParamSet p({{"side", "2.5"}, {"laps", "3"}, {"loud", "true"}, {"name", "42"}});
  EXPECT_EQ(p.declare("side", ParamValue::number_value(1.0), {0.2, 3.0}).number, 2.5);
  const ParamValue laps = p.declare("laps", ParamValue::integer_value(1), {1.0, 10.0});
  EXPECT_EQ(laps.type, ParamValue::Type::kInteger);
  EXPECT_EQ(laps.integer, 3);
  EXPECT_TRUE(p.declare("loud", ParamValue::boolean_value(false), {}).boolean);
  const ParamValue name = p.declare("name", ParamValue::string_value("x"), {});
  EXPECT_EQ(name.type, ParamValue::Type::kString);
  EXPECT_EQ(name.text, "42");
  EXPECT_EQ(p.declare("other", ParamValue::number_value(0.5), {}).number, 0.5);  // default
  EXPECT_EQ(p.unknown_message(), "");
}

TEST(ParamSet, RejectsBadValuesNamingThem) {
  auto message = [](std::map<std::string, std::string> given, const ParamValue& def,
                    ParamRange range) {
    try {
      ParamSet p(std::move(given));
      p.declare("side", def, range);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const auto num = ParamValue::number_value(1.0);
  EXPECT_EQ(message({{"side", "abc"}}, num, {}), "parameter 'side': -p side=abc is not a number");
  EXPECT_EQ(message({{"side", "nan"}}, num, {}),
            "parameter 'side': -p side=nan is not a finite number");
  EXPECT_EQ(message({{"side", "9"}}, num, {0.2, 3.0}),
            "parameter 'side': -p side=9 is out of range [0.2, 3]");
  EXPECT_EQ(message({{"side", "2.5"}}, ParamValue::integer_value(2), {}),
            "parameter 'side': -p side=2.5 is not an integer (the default is 2)");
  EXPECT_EQ(message({{"side", "yes"}}, ParamValue::boolean_value(true), {}),
            "parameter 'side': -p side=yes is not a boolean (true or false)");
  // Decimal text only (issue 10): strtod/strtoll took hex, blanks and junk after a sign.
  for (const char* text : {"0x1", " 1", "1 ", "+ 1", "2,5", ""}) {
    EXPECT_EQ(message({{"side", text}}, num, {}),
              fmt::format("parameter 'side': -p side={} is not a number", text));
  }
  EXPECT_EQ(message({{"side", "1e400"}}, num, {}),
            "parameter 'side': -p side=1e400 is outside the range of a double");
  // Underflow in the words of every number the command line reads (model/number_text.h).
  EXPECT_EQ(message({{"side", "1e-400"}}, num, {}),
            "parameter 'side': -p side=1e-400 is too small for a double (it would round to 0)");
  for (const char* text : {"0x10", " 3", "3 ", "1e2", "99999999999999999999"}) {
    EXPECT_EQ(
        message({{"side", text}}, ParamValue::integer_value(2), {}),
        fmt::format("parameter 'side': -p side={} is not an integer (the default is 2)", text));
  }
  EXPECT_EQ(message({}, ParamValue::number_value(5.0), {0.2, 3.0}),
            "parameter 'side': the default 5 is out of range [0.2, 3]");
  EXPECT_EQ(message({}, num, {3.0, 0.2}), "parameter 'side': min 3 is greater than max 0.2");
  EXPECT_EQ(message({}, ParamValue::string_value("a"), {0.0, 1.0}),
            "parameter 'side': min/max apply to numbers only (the default \"a\" is a string)");
}

TEST(ParamSet, NamesUndeclaredCommandLineParameters) {
  ParamSet p({{"sidee", "2"}, {"laps", "3"}});
  p.declare("laps", ParamValue::integer_value(1), {});
  p.declare("side", ParamValue::number_value(1), {});
  EXPECT_EQ(p.undeclared(), std::vector<std::string>{"sidee"});
  EXPECT_EQ(p.unknown_message(), "unknown parameter -p sidee=2 (the mission declares: laps, side)");
}

TEST(ParamSet, ParsesAssignments) {
  EXPECT_EQ(parse_param_assignment("side=2.5"),
            std::make_pair(std::string("side"), std::string("2.5")));
  EXPECT_EQ(parse_param_assignment("label=a=b").second, "a=b");
  EXPECT_THROW(parse_param_assignment("side"), std::invalid_argument);
  EXPECT_THROW(parse_param_assignment("=2"), std::invalid_argument);
}

TEST(MissionParam, ValuesReachTheMissionWithTheirTypes) {
  ScriptedBackend b;
  const MissionRun run =
      run_with(R"(
local side = mission.param("side", 1.0, {min = 0.2, max = 3.0})
local laps = mission.param("laps", 2, {min = 1, max = 10})
local loud = mission.param("loud", false)
local label = mission.param("label", "none")
assert(side == 2.5 and math.type(side) == "float", "side")
assert(laps == 4 and math.type(laps) == "integer", "laps")
assert(loud == true, "loud")
assert(label == "north", "label")
assert(mission.param("side", 1.0, {min = 0.2, max = 3.0}) == 2.5, "second declaration")
eel.forward{distance = side}
)",
               {{"side", "2.5"}, {"laps", "4"}, {"loud", "true"}, {"label", "north"}}, b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  ASSERT_EQ(b.motions().size(), 1u);
  EXPECT_EQ(b.motions()[0].distance, 2.5);
  const auto calls = run.lines_of("call");
  ASSERT_GE(calls.size(), 1u);
  EXPECT_EQ(calls[0]["fn"], "mission.param");
  EXPECT_EQ(calls[0]["result"], "2.5");
}

TEST(MissionParam, OutOfRangeCommandLineValueFailsAtTheDeclaration) {
  ScriptedBackend b;
  const MissionRun run = run_with(
      "local side = mission.param('side', 1.0, {min = 0.2, max = 3.0})\n"
      "eel.forward{distance = side}\n",
      {{"side", "7"}}, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:1");
  EXPECT_EQ(run.outcome.reason, "parameter 'side': -p side=7 is out of range [0.2, 3]");
  EXPECT_TRUE(b.motions().empty());
}

TEST(MissionParam, UnknownCommandLineNameFailsBeforeTheFirstMotion) {
  ScriptedBackend b;
  const MissionRun run = run_with(
      "local side = mission.param('side', 1.0)\n"
      "eel.forward{distance = side}\n",
      {{"sidee", "2"}}, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
  EXPECT_NE(run.outcome.reason.find("unknown parameter -p sidee=2 (the mission declares: side)"),
            std::string::npos)
      << run.outcome.reason;
  EXPECT_TRUE(b.motions().empty());
}

TEST(MissionParam, UnknownCommandLineNameFailsAMissionThatNeverMoves) {
  ScriptedBackend b;
  const MissionRun run = run_with("log.info('hello')\n", {{"speed", "2"}}, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_NE(run.outcome.reason.find("unknown parameter -p speed=2"), std::string::npos);
}

TEST(MissionParam, DeclarationsAfterTheFirstMotionAreRefused) {
  ScriptedBackend b;
  const MissionRun run =
      run_with("eel.forward{distance = 1}\nlocal late = mission.param('late', 1)\n", {}, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
  EXPECT_NE(run.outcome.reason.find("after the first motion"), std::string::npos);
}

TEST(MissionParam, BadDeclarationsNameTheProblem) {
  const std::pair<const char*, const char*> cases[] = {
      {"mission.param(1, 2)", "the name must be a string (got 1)"},
      {"mission.param('a b', 2)", "name \"a b\" is not a valid parameter name"},
      {"mission.param('x', {})", "the default must be a number, a boolean or a string"},
      {"mission.param('x', 1, {mn = 0})", "unknown option 'mn' (expected min, max)"},
      {"mission.param('x', 1, {min = 0/0})", "min=nan must be a finite number"},
      {"mission.param('x', 1, 5)", "the options must be a table"},
      {"mission.param('x', 1); mission.param('x', 2)", "declared twice with different defaults"},
  };
  for (const auto& [source, message] : cases) {
    ScriptedBackend b;
    const MissionRun run = run_with(source, {}, b);
    EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed) << source;
    EXPECT_EQ(run.outcome.where, "mission.lua:1") << source;
    EXPECT_NE(run.outcome.reason.find(message), std::string::npos)
        << source << " -> " << run.outcome.reason;
  }
}

}  // namespace
}  // namespace anguilla::mission
