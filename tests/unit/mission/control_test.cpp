// Pause, resume, abort and quick stop, requested from another thread while the engine runs.
// Synchronisation is by events (the backend reports what it saw), never by sleeping; the
// 60 s waits are fail-safes only.
#include <thread>

#include <gtest/gtest.h>

#include "runtime/mission/engine.h"
#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

using testing::CollectedTranscript;
using testing::ScriptedBackend;

/// engine.run() on a thread of its own. If a test ends early (a failed ASSERT), the destructor
/// quick-stops the engine and joins, so a failure is reported instead of a crash.
struct Background {
  explicit Background(MissionEngine& e) : engine(e), thread([this] { outcome = engine.run(); }) {}
  ~Background() {
    if (thread.joinable()) {
      engine.quick_stop("the test ended early");
      thread.join();
    }
  }
  MissionOutcome join() {
    thread.join();
    return outcome;
  }
  MissionEngine& engine;
  MissionOutcome outcome;
  std::thread thread;
};

bool has_log(const ScriptedBackend& b, const std::string& text) {
  for (const auto& l : b.logs()) {
    if (l.find(text) != std::string::npos) return true;
  }
  return false;
}

const char* kTwoMotions = R"(mission.on_abort(function(reason) log.warn("cleanup: " .. reason) end)
eel.forward{distance = 1}
log.info("first done")
eel.forward{distance = 2}
log.info("second done")
)";

TEST(MissionControl, PauseHoldsTheMotionAndResumeContinuesIt) {
  ScriptedBackend b;
  b.hold(true);
  CollectedTranscript t;
  MissionEngine engine(testing::source_options(kTwoMotions), b, &t.transcript);
  Background run(engine);
  ASSERT_TRUE(b.wait_for_motions(1));
  engine.request_pause();
  ASSERT_TRUE(b.wait_for_event("pause"));
  b.release();  // the backend would end the motion, but the engine waits paused...
  engine.request_resume();
  ASSERT_TRUE(b.wait_for_event("resume"));
  ASSERT_TRUE(b.wait_for_motions(2));
  b.release();
  const MissionOutcome out = run.join();
  ASSERT_EQ(out.status, OutcomeStatus::kCompleted) << out.reason;
  const auto events = b.events();
  const std::vector<std::string> expected = {
      "start forward",          "pause", "resume", "end ok", "start forward", "end ok",
      "stop: mission completed"};
  EXPECT_EQ(events, expected);
  const auto control = t.of("control");
  ASSERT_GE(control.size(), 2u);
  EXPECT_EQ(control[0]["event"], "pause");
  EXPECT_EQ(control[1]["event"], "resume");
}

TEST(MissionControl, AbortDuringAMotionRunsHandlersThenStops) {
  ScriptedBackend b;
  b.hold(true);
  MissionEngine engine(testing::source_options(kTwoMotions), b);
  Background run(engine);
  ASSERT_TRUE(b.wait_for_motions(1));
  engine.request_abort("operator pressed abort");
  const MissionOutcome out = run.join();
  EXPECT_EQ(out.status, OutcomeStatus::kAborted);
  EXPECT_EQ(out.reason, "aborted: operator pressed abort");
  EXPECT_EQ(out.where, "mission.lua:2");
  EXPECT_TRUE(has_log(b, "cleanup: mission.lua:2: aborted: operator pressed abort"));
  EXPECT_FALSE(has_log(b, "first done"));
  EXPECT_EQ(b.motions().size(), 1u);
  ASSERT_FALSE(b.events().empty());
  EXPECT_EQ(b.events().back(),
            "stop: mission aborted: mission.lua:2: aborted: operator pressed abort");
  EXPECT_EQ(b.count("quick_stop"), 0);
  EXPECT_EQ(engine.status().state, EngineStatus::State::kAborted);
}

TEST(MissionControl, AbortWhilePausedEndsTheMission) {
  ScriptedBackend b;
  b.hold(true);
  MissionEngine engine(testing::source_options(kTwoMotions), b);
  Background run(engine);
  ASSERT_TRUE(b.wait_for_motions(1));
  engine.request_pause();
  ASSERT_TRUE(b.wait_for_event("pause"));
  engine.request_abort("while paused");
  const MissionOutcome out = run.join();
  EXPECT_EQ(out.status, OutcomeStatus::kAborted);
  EXPECT_EQ(out.reason, "aborted: while paused");
  EXPECT_EQ(b.count("resume"), 0);
  EXPECT_EQ(b.count("stop: mission aborted"), 1);
}

TEST(MissionControl, AbortReachesLuaCodeThatNeverCallsTheApi) {
  ScriptedBackend b;
  MissionOptions o =
      testing::source_options(R"(mission.on_abort(function(r) log.warn("cleanup: " .. r) end)
log.info("looping")
while true do pcall(function() while true do end end) end
)");
  o.budgets.instructions = 1'000'000'000'000;
  o.budgets.wall_s = 60;  // only if the abort were lost: then a failure, not a hang
  MissionEngine engine(o, b);
  Background run(engine);
  ASSERT_TRUE(b.wait_for_log("looping"));
  engine.request_abort("Ctrl-C");
  const MissionOutcome out = run.join();
  EXPECT_EQ(out.status, OutcomeStatus::kAborted);
  EXPECT_EQ(out.reason, "aborted: Ctrl-C");
  EXPECT_EQ(out.where, "mission.lua:3");
  EXPECT_TRUE(has_log(b, "cleanup: mission.lua:3: aborted: Ctrl-C"));
  EXPECT_EQ(b.count("stop: mission aborted"), 1);
}

TEST(MissionControl, QuickStopActsAtOnceAndSkipsHandlers) {
  ScriptedBackend b;
  b.hold(true);
  MissionEngine engine(testing::source_options(kTwoMotions), b);
  Background run(engine);
  ASSERT_TRUE(b.wait_for_motions(1));
  engine.quick_stop("Ctrl-C twice");
  EXPECT_EQ(b.count("quick_stop: Ctrl-C twice"), 1);  // on this thread, before run() returns
  const MissionOutcome out = run.join();
  EXPECT_EQ(out.status, OutcomeStatus::kAborted);
  EXPECT_EQ(out.reason, "quick stop: Ctrl-C twice");
  EXPECT_TRUE(out.quick_stopped);
  EXPECT_FALSE(out.stopped);
  EXPECT_FALSE(has_log(b, "cleanup"));
  EXPECT_EQ(b.count("stop:"), 0);
  EXPECT_EQ(b.count("quick_stop"), 1);
}

TEST(MissionControl, AnAbortBeforeTheRunEndsItBeforeAnythingMoves) {
  ScriptedBackend b;
  MissionEngine engine(testing::source_options(kTwoMotions), b);
  engine.request_abort("not today");
  const MissionOutcome out = engine.run();
  EXPECT_EQ(out.status, OutcomeStatus::kAborted);
  EXPECT_TRUE(b.motions().empty());
  EXPECT_EQ(b.count("stop: mission aborted"), 1);
}

TEST(MissionControl, RequestsFromManyThreadsAreSafe) {
  ScriptedBackend b;
  b.hold(true);
  MissionOptions o = testing::source_options("for i = 1, 1000 do eel.hold{seconds = 1} end");
  o.wait_slice_s = 0.001;
  MissionEngine engine(o, b);
  Background run(engine);
  ASSERT_TRUE(b.wait_for_motions(1));
  std::vector<std::thread> noisy;
  for (int k = 0; k < 4; ++k) {
    noisy.emplace_back([&] {
      for (int i = 0; i < 200; ++i) {
        engine.request_pause();
        engine.request_resume();
        b.release();
        (void)engine.status();
      }
    });
  }
  for (auto& th : noisy) th.join();
  engine.request_resume();
  engine.request_abort("enough");
  const MissionOutcome out = run.join();
  EXPECT_EQ(out.status, OutcomeStatus::kAborted);
  // Every pause of a motion is followed by its resume, or by the final stop.
  const auto events = b.events();
  for (std::size_t i = 0; i < events.size(); ++i) {
    if (events[i] != "pause") continue;
    std::size_t j = i + 1;
    while (j < events.size() && events[j] != "resume" && events[j].rfind("stop:", 0) != 0) {
      EXPECT_NE(events[j], "pause") << "paused twice at event " << j;
      ++j;
    }
    EXPECT_LT(j, events.size()) << "a pause at event " << i << " never ended";
  }
  EXPECT_EQ(b.count("stop: mission aborted"), 1);
}

}  // namespace
}  // namespace anguilla::mission
