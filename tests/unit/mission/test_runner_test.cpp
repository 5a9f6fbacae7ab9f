// anguilla test: the test-file convention (test("name", fn)), a fresh backend and Lua state per
// test, pass / fail / error per test, and the JUnit report.
#include "runtime/mission/test_runner.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

namespace fs = std::filesystem;
using testing::ScriptedBackend;

class TestRunner : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("anguilla_test_runner_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  TestFileResult run(const std::string& name, const std::string& text, bool simulator = true) {
    const fs::path path = dir_ / name;
    std::ofstream(path) << text;
    MissionOptions o;
    o.path = path.string();
    o.wait_slice_s = 0.01;
    return run_test_file(o, [this, simulator](const std::string&) {
      auto b = std::make_unique<ScriptedBackend>();
      if (simulator) b->enable_simulator();
      backends_.push_back(b.get());
      ++made_;
      return b;
    });
  }

  fs::path dir_;
  int made_ = 0;
  std::vector<ScriptedBackend*> backends_;  // valid only while a test runs
};

TEST_F(TestRunner, ReportsEachTestOnAFreshState) {
  const TestFileResult r = run("square_test.lua", R"(local side = mission.param("side", 1.0)
local runs = (runs or 0) + 1

test("closes the square", function()
  assert(leaked == nil, "a global of another test leaked")
  leaked = true
  for _ = 1, 4 do eel.forward{distance = side}; eel.turn{angle = math.pi / 2} end
  local s = expect.truth()
  expect.near(s.x, 4.05, 1e-9, "truth x")
  expect.that(runs == 1, "the top level ran once in this state")
end)

test("fails an expectation", function()
  assert(leaked == nil, "a global of another test leaked")
  eel.forward{distance = 1}
  pcall(expect.near, 1.0, 2.0, 0.5, "caught but still failing")
  log.info("went on")
end)

test("errors", function()
  error("broken")
end)

test("injects a fault", function()
  sim.fault{kind = "stuck", joint = 2, at = 3}
  sim.disturb{current_x = 0.1}
end)
)");
  ASSERT_EQ(r.cases.size(), 4u);
  EXPECT_EQ(made_, 5);  // one to list the tests, one per test
  EXPECT_EQ(r.cases[0].name, "closes the square");
  EXPECT_EQ(r.cases[0].verdict, TestVerdict::kPassed) << r.cases[0].message;
  EXPECT_EQ(r.cases[0].expectations, 2);
  EXPECT_EQ(r.cases[1].verdict, TestVerdict::kFailed);
  EXPECT_EQ(r.cases[1].message,
            "square_test.lua:16: expect.near failed (caught but still failing): a=1, b=2, "
            "|a-b|=1 > tol=0.5");
  EXPECT_EQ(r.cases[1].log_lines, std::vector<std::string>{"[info] went on"});
  EXPECT_EQ(r.cases[2].verdict, TestVerdict::kError);
  EXPECT_EQ(r.cases[2].message, "square_test.lua:21: broken");
  EXPECT_NE(r.cases[2].traceback.find("square_test.lua:21"), std::string::npos);
  EXPECT_EQ(r.cases[3].verdict, TestVerdict::kPassed) << r.cases[3].message;
  EXPECT_EQ(r.count(TestVerdict::kPassed), 2);
  EXPECT_FALSE(r.passed());
}

TEST_F(TestRunner, EachTestGetsItsOwnBackendThatEndsStopped) {
  std::vector<std::vector<std::string>> events;
  const fs::path path = dir_ / "two_test.lua";
  std::ofstream(path) << "test('a', function() eel.forward{distance = 1} end)\n"
                         "test('b', function() eel.turn{angle = 1} end)\n";
  MissionOptions o;
  o.path = path.string();
  const TestFileResult r = run_test_file(o, [&](const std::string&) {
    struct Recording : ScriptedBackend {
      explicit Recording(std::vector<std::vector<std::string>>& out) : out_(out) {}
      ~Recording() override { out_.push_back(events()); }
      std::vector<std::vector<std::string>>& out_;
    };
    return std::make_unique<Recording>(events);
  });
  ASSERT_EQ(r.cases.size(), 2u);
  EXPECT_TRUE(r.passed());
  ASSERT_EQ(events.size(), 3u);
  EXPECT_TRUE(events[0].empty());  // listing the tests moves nothing, stops nothing
  EXPECT_EQ(events[1],
            (std::vector<std::string>{"start forward", "end ok", "stop: mission completed"}));
  EXPECT_EQ(events[2],
            (std::vector<std::string>{"start turn", "end ok", "stop: mission completed"}));
}

TEST_F(TestRunner, AFileThatDoesNotLoadIsOneErrorCase) {
  const struct {
    const char* text;
    const char* message;
  } cases[] = {
      {"test('x', function() end)\nlocal = 1\n", "bad_test.lua:2: syntax error"},
      {"eel.forward{distance = 1}\n",
       "bad_test.lua:1: eel.forward: in a test file, motions belong "
       "inside test(\"name\", function() ... end)"},
      {"log.info('nothing here')\n", "no tests (define them with test("},
      {"test('x', function() end)\ntest('x', function() end)\n",
       "bad_test.lua:2: test(\"x\") is defined twice"},
  };
  for (const auto& c : cases) {
    const TestFileResult r = run("bad_test.lua", c.text);
    ASSERT_EQ(r.cases.size(), 1u) << c.text;
    EXPECT_EQ(r.cases[0].name, "(load)");
    EXPECT_EQ(r.cases[0].verdict, TestVerdict::kError);
    EXPECT_NE(r.cases[0].message.find(c.message), std::string::npos)
        << c.text << " -> " << r.cases[0].message;
  }
}

TEST_F(TestRunner, TestCallsInsideATestAreErrors) {
  const TestFileResult r =
      run("nested_test.lua", "test('outer', function() test('inner', function() end) end)\n");
  ASSERT_EQ(r.cases.size(), 1u);
  EXPECT_EQ(r.cases[0].verdict, TestVerdict::kError);
  EXPECT_NE(r.cases[0].message.find("test() belongs at the top level"), std::string::npos);
}

TEST_F(TestRunner, TheSimulatorApiNeedsASimulator) {
  const TestFileResult r =
      run("nosim_test.lua",
          "test('truth', function() expect.truth() end)\n"
          "test('fault', function() sim.fault{kind = 'stuck'} end)\n"
          "test('bad kind', function() sim.fault{kind = 'melt'} end)\n"
          "test('bad joint', function() sim.fault{kind = 'stuck', joint = 9} end)\n"
          "test('disturb', function() sim.disturb{push_x = 1e9} end)\n",
          false);
  ASSERT_EQ(r.cases.size(), 5u);
  for (const auto& c : r.cases) EXPECT_EQ(c.verdict, TestVerdict::kError) << c.name;
  EXPECT_NE(r.cases[0].message.find("expect.truth() needs the simulated driver"),
            std::string::npos);
  EXPECT_NE(r.cases[1].message.find("needs the simulated driver"), std::string::npos)
      << r.cases[1].message;
  EXPECT_NE(r.cases[2].message.find("kind=\"melt\" is not a fault kind"), std::string::npos);
  EXPECT_NE(r.cases[3].message.find("joint=9 is out of range: a whole number in [1, 4]"),
            std::string::npos)
      << r.cases[3].message;
  EXPECT_NE(r.cases[4].message.find("push_x=1000000000 is out of range"), std::string::npos)
      << r.cases[4].message;
}

TEST_F(TestRunner, WithoutTheTestApiTheNamesAreAbsent) {
  ScriptedBackend b;
  const auto run = testing::run_source(
      "assert(test == nil and expect == nil and sim == nil, 'test api present')", b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
}

TEST(JUnit, WritesSuitesCasesFailuresAndErrorsEscaped) {
  TestFileResult f;
  f.path = "tests/missions/square_test.lua";
  f.seconds = 1.5;
  f.cases.push_back({"closes <&> \"the\" square", TestVerdict::kPassed, "", "", 0.5, 2, {}});
  f.cases.push_back({"drifts",
                     TestVerdict::kFailed,
                     "square_test.lua:9: expect.near failed",
                     "stack traceback:\n\t[C]: in ?",
                     0.25,
                     0,
                     {"[info] hello"}});
  f.cases.push_back(
      {"breaks", TestVerdict::kError, "square_test.lua:12: boom\x01", "", 0.1, 0, {}});
  std::ostringstream out;
  write_junit(out, {f});
  const std::string xml = out.str();
  EXPECT_EQ(xml.rfind("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites", 0), 0u);
  EXPECT_NE(xml.find("<testsuites name=\"anguilla test\" tests=\"3\" failures=\"1\" errors=\"1\""),
            std::string::npos);
  EXPECT_NE(xml.find("<testsuite name=\"square_test\" file=\"tests/missions/square_test.lua\" "
                     "tests=\"3\" failures=\"1\" errors=\"1\""),
            std::string::npos);
  EXPECT_NE(xml.find("<testcase name=\"closes &lt;&amp;&gt; &quot;the&quot; square\" "
                     "classname=\"square_test\" time=\"0.500\"/>"),
            std::string::npos);
  EXPECT_NE(xml.find("<failure message=\"square_test.lua:9: expect.near failed\" type=\"failed\">"),
            std::string::npos);
  EXPECT_NE(xml.find("<system-out>[info] hello\n</system-out>"), std::string::npos);
  EXPECT_NE(xml.find("<error message=\"square_test.lua:12: boom\" type=\"error\">"),
            std::string::npos);
  EXPECT_EQ(xml.find('\x01'), std::string::npos);
  // Balanced: every opened element is closed.
  auto count = [&](const std::string& s) {
    std::size_t n = 0;
    for (std::size_t p = xml.find(s); p != std::string::npos; p = xml.find(s, p + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("<testsuite "), count("</testsuite>"));
  EXPECT_EQ(count("<testcase ") - count("\"/>\n"), count("</testcase>"));
  EXPECT_THROW(write_junit_file("/nonexistent_dir_xyz/r.xml", {f}), std::runtime_error);
}

}  // namespace
}  // namespace anguilla::mission
