// The engine: motions run one after the other (the mission yields in each), results come back
// as tables, failures raise (or return with on_fail = "return"), pcall works around motions,
// on_abort handlers run before the controlled stop.
#include "runtime/mission/engine.h"

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

using testing::MissionRun;
using testing::run_source;
using testing::ScriptedBackend;

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

bool any_contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines) {
    if (contains(l, part)) return true;
  }
  return false;
}

TEST(MissionEngine, RunsMotionsInOrderAndResumesWithTheirResults) {
  ScriptedBackend b;
  b.script({MotionResult{true, "", 0.25, -0.125, 4, 7.5, {}, {}}});
  const MissionRun run = run_source(R"(
local r = eel.forward{distance = 1.5, periods = 3}
assert(r.ok == true and r.reason == "" and r.position_error == 0.25)
assert(r.heading_error == -0.125 and r.periods == 4 and r.energy == 7.5)
log.info("after forward")
eel.turn{angle = math.rad(90), timeout = 30}
eel.parallel{distance = -0.5}
eel.hold{seconds = 2}
eel.go_to{x = 1, y = -2, heading = 0.5}
eel.stop()
eel.wait{seconds = 3}
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted)
      << run.outcome.where << ": " << run.outcome.reason;
  const auto m = b.motions();
  ASSERT_EQ(m.size(), 7u);
  EXPECT_EQ(m[0].kind, MotionKind::kForward);
  EXPECT_EQ(m[0].distance, 1.5);
  EXPECT_EQ(m[0].periods, 3);
  EXPECT_EQ(m[0].where, "mission.lua:2");
  EXPECT_EQ(m[1].kind, MotionKind::kTurn);
  EXPECT_DOUBLE_EQ(m[1].angle, M_PI / 2);
  EXPECT_EQ(m[1].timeout, 30.0);
  EXPECT_EQ(m[2].kind, MotionKind::kParallel);
  EXPECT_EQ(m[2].distance, -0.5);
  EXPECT_EQ(m[3].kind, MotionKind::kHold);
  EXPECT_EQ(m[3].seconds, 2.0);
  EXPECT_EQ(m[4].kind, MotionKind::kGoTo);
  EXPECT_EQ(m[4].x, 1.0);
  EXPECT_EQ(m[4].y, -2.0);
  EXPECT_EQ(m[4].heading, 0.5);
  EXPECT_EQ(m[5].kind, MotionKind::kStop);
  EXPECT_EQ(m[6].kind, MotionKind::kWait);
  EXPECT_EQ(run.outcome.motions, 7);
  // The log line comes after the first step ended and before the second began: the mission
  // really waited in eel.forward.
  std::vector<std::string> order;
  for (const auto& l : run.lines) {
    if (l["kind"] == "step_start" || l["kind"] == "step_end" || l["kind"] == "log") {
      order.push_back(l["kind"].get<std::string>() +
                      (l.contains("step") ? std::to_string(l["step"].get<int>()) : ""));
    }
  }
  ASSERT_GE(order.size(), 4u);
  EXPECT_EQ(order[0], "step_start0");
  EXPECT_EQ(order[1], "step_end0");
  EXPECT_EQ(order[2], "log");
  EXPECT_EQ(order[3], "step_start1");
  // Completed missions end with a controlled stop too.
  ASSERT_FALSE(b.events().empty());
  EXPECT_EQ(b.events().back(), "stop: mission completed");
  EXPECT_TRUE(run.outcome.stopped);
}

TEST(MissionEngine, PcallAroundAFailingMotionLetsTheMissionGoOn) {
  ScriptedBackend b;
  b.script({MotionResult{false, "timeout", 0.4, 0.1, 3, 2.0, {}, {}},
            MotionResult{false, "fault: joint 2", 0.0, 0.0, 0, 0.0, {}, {}}});
  const MissionRun run = run_source(R"(local ok, err = pcall(eel.forward, {distance = 1})
assert(not ok)
log.info(err)
local ok2, err2 = pcall(function() eel.turn{angle = 1} end)
assert(not ok2)
log.info(err2)
eel.forward{distance = 2}
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  EXPECT_EQ(b.motions().size(), 3u);
  const auto logs = b.logs();
  ASSERT_GE(logs.size(), 2u);
  EXPECT_TRUE(contains(logs[0], "mission.lua:1: eel.forward failed: timeout")) << logs[0];
  EXPECT_TRUE(contains(logs[1], "mission.lua:4: eel.turn failed: fault: joint 2")) << logs[1];
}

TEST(MissionEngine, OnFailReturnHandsBackTheFailedResult) {
  ScriptedBackend b;
  b.script({MotionResult{false, "stuck joint", 0.75, 0.5, 1, 0.5, {}, {}}});
  const MissionRun run = run_source(R"(
local r = eel.forward{distance = 1, on_fail = "return"}
assert(r.ok == false, "ok")
assert(r.reason == "stuck joint", r.reason)
assert(r.position_error == 0.75 and r.periods == 1)
eel.turn{angle = -1}
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  EXPECT_EQ(b.motions().size(), 2u);
}

TEST(MissionEngine, AFailedMotionFailsTheMissionWithFileLineAndTraceback) {
  ScriptedBackend b;
  b.script({MotionResult{true, "", 0, 0, 1, 0, {}, {}},
            MotionResult{false, "timeout", 0.4, 0, 3, 2, {}, {}}});
  const MissionRun run = run_source(R"(local function leg(d)
  eel.forward{distance = d}
end
leg(1)
leg(2)
eel.turn{angle = 1}
)",
                                    b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
  EXPECT_TRUE(contains(run.outcome.reason, "eel.forward failed: timeout")) << run.outcome.reason;
  EXPECT_TRUE(contains(run.outcome.traceback, "mission.lua:5")) << run.outcome.traceback;
  EXPECT_EQ(b.motions().size(), 2u);  // the turn never started
  EXPECT_EQ(b.count("stop: mission failed: mission.lua:2: eel.forward failed"), 1);
  ASSERT_EQ(run.lines_of("error").size(), 1u);
  EXPECT_EQ(run.lines_of("error")[0]["where"], "mission.lua:2");
}

TEST(MissionEngine, ARefusedMotionIsALuaErrorAtTheCall) {
  ScriptedBackend b;
  b.refuse(0, "x=40 is outside the tank");
  const MissionRun run = run_source(R"(local ok, err = pcall(eel.go_to, {x = 40, y = 0})
log.info(err)
eel.forward{distance = 1}
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  EXPECT_TRUE(
      any_contains(b.logs(), "mission.lua:1: eel.go_to refused by the runtime: x=40 is outside"));
  EXPECT_EQ(b.motions().size(), 1u);
}

TEST(MissionEngine, AYieldOfTheBodyItselfIsAnError) {
  ScriptedBackend b;
  const MissionRun run = run_source("eel.forward{distance = 1}\ncoroutine.yield(42)\n", b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(contains(run.outcome.reason, "coroutine.yield() reached the mission body"));
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
  EXPECT_EQ(b.count("stop:"), 1);
}

TEST(MissionEngine, OnAbortHandlersRunInOrderBeforeTheStop) {
  ScriptedBackend b;
  const MissionRun run =
      run_source(R"(mission.on_abort(function(reason) log.warn("one: " .. reason) end)
mission.on_abort(function() error("two broke") end)
mission.on_abort(function() eel.forward{distance = 1} end)
mission.on_abort(function() log.warn("four"); eel.stop() end)
eel.forward{distance = 1}
error("boom")
)",
                 b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:6");
  EXPECT_EQ(run.outcome.reason, "boom");
  const auto logs = b.logs();
  EXPECT_TRUE(any_contains(logs, "one: mission.lua:6: boom"));
  EXPECT_TRUE(any_contains(logs, "four"));
  ASSERT_EQ(run.outcome.abort_handler_errors.size(), 2u);
  EXPECT_TRUE(contains(run.outcome.abort_handler_errors[0], "mission.lua:2: two broke"));
  EXPECT_TRUE(contains(run.outcome.abort_handler_errors[1], "not allowed in on_abort"));
  EXPECT_EQ(b.motions().size(), 1u);  // the handler's forward never reached the backend
  const auto events = b.events();
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[events.size() - 2].rfind("stop: on_abort: eel.stop()", 0), 0u);
  EXPECT_EQ(events.back().rfind("stop: mission failed: mission.lua:6: boom", 0), 0u);
  EXPECT_EQ(b.count("quick_stop"), 0);
}

TEST(MissionEngine, WaitUntilPollsTheConditionBetweenWaits) {
  ScriptedBackend b;  // each wait of s seconds advances its time by s
  const MissionRun run = run_source(R"(
local calls = 0
local r = eel.wait_until(function() calls = calls + 1; return eel.state().t >= 0.45 end,
                         {poll = 0.1, timeout = 10})
assert(r.ok, "ok")
assert(calls == 6, "calls " .. calls)
local r2 = eel.wait_until(function() return false end, {timeout = 0.35, on_fail = "return"})
assert(not r2.ok and r2.reason:find("timeout"), r2.reason)
eel.wait_until(function() return false end, {timeout = 0.2})
)",
                                    b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:9");
  EXPECT_TRUE(contains(run.outcome.reason, "eel.wait_until failed: timeout")) << run.outcome.reason;
  const auto m = b.motions();
  ASSERT_GE(m.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(m[i].kind, MotionKind::kWait);
    EXPECT_DOUBLE_EQ(m[i].seconds, 0.1);
  }
  // Internal waits are not steps of their own.
  EXPECT_EQ(run.outcome.motions, 0);
}

TEST(MissionEngine, AWaitUntilConditionMayItselfMove) {
  ScriptedBackend b;
  const MissionRun run = run_source(R"(local n = 0
local r = eel.wait_until(function()
  eel.hold{seconds = 1}
  n = n + 1
  return n >= 3
end, {poll = 0.5})
assert(r.ok and n == 3, "n " .. n)
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  std::vector<std::string> kinds;
  for (const auto& m : b.motions()) kinds.push_back(to_string(m.kind));
  const std::vector<std::string> expected = {"hold", "wait", "hold", "wait", "hold"};
  EXPECT_EQ(kinds, expected);
  EXPECT_EQ(run.outcome.motions, 3);  // the polls' waits are not steps
}

TEST(MissionEngine, StateTableCarriesEveryField) {
  ScriptedBackend b;
  const MissionRun run = run_source(R"(
eel.forward{distance = 2}
local s = eel.state()
assert(s.t == 1 and s.x == 2 and s.y == 0 and s.theta == 0, "pose")
assert(s.p.px == 0 and s.p.py == 0 and s.p.ptheta == 0, "momentum")
assert(#s.shape == 4 and s.shape[2] == 0.2, "shape")
assert(#s.covariance == 100, "covariance")
)",
                                    b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
}

TEST(MissionEngine, CheckpointsAndLogsReachTheBackendAndTheOutcome) {
  ScriptedBackend b;
  const MissionRun run = run_source(R"(mission.checkpoint("start")
log.warn("careful", 3, true)
print("a", "b")
)",
                                    b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  EXPECT_EQ(run.outcome.checkpoints, std::vector<std::string>{"start"});
  EXPECT_EQ(b.count("checkpoint start mission.lua:1"), 1);
  const auto logs = b.logs();
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0], "warn|careful 3 true|mission.lua:2");
  EXPECT_EQ(logs[1], "info|a\tb|mission.lua:3");
}

TEST(MissionEngine, SyntaxErrorsFailBeforeAnythingMovesAndStillStop) {
  ScriptedBackend b;
  const MissionRun run = run_source("eel.forward{distance = 1}\nlocal x = = 2\n", b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
  EXPECT_TRUE(contains(run.outcome.reason, "syntax error: unexpected symbol"))
      << run.outcome.reason;
  EXPECT_TRUE(b.motions().empty());
  EXPECT_EQ(b.count("stop:"), 1);
}

TEST(MissionEngine, AMissingFileIsAClearError) {
  ScriptedBackend b;
  MissionOptions o;
  o.path = "/nonexistent/mission.lua";
  const MissionOutcome out = run_mission(o, b);
  EXPECT_EQ(out.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(contains(out.reason, "cannot open the mission file '/nonexistent/mission.lua'"));
}

TEST(MissionEngine, RunsOnce) {
  ScriptedBackend b;
  MissionEngine engine(testing::source_options("eel.stop()"), b);
  engine.run();
  EXPECT_THROW(engine.run(), std::logic_error);
}

TEST(MissionEngine, StatusListenerSeesStepsAndTheEnd) {
  ScriptedBackend b;
  MissionEngine engine(testing::source_options("eel.forward{distance=1}\neel.turn{angle=1}\n"), b);
  std::vector<std::string> seen;
  engine.set_status_listener([&](const EngineStatus& s) {
    seen.push_back(std::string(to_string(s.state)) + ":" + std::to_string(s.step) + ":" +
                   s.primitive);
  });
  engine.run();
  ASSERT_FALSE(seen.empty());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "running:0:forward"), seen.end());
  EXPECT_NE(std::find(seen.begin(), seen.end(), "running:1:turn"), seen.end());
  EXPECT_EQ(seen.back(), "succeeded:1:");
  EXPECT_EQ(engine.status().mission, "mission.lua");
}

}  // namespace
}  // namespace anguilla::mission
