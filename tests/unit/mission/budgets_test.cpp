// Budgets: instructions and wall time per slice (between two motion calls), the memory cap,
// and the on_abort handlers' own budget. None of them can be caught by pcall.
#include "runtime/mission/budgets.h"

#include <cstdlib>

#include <gtest/gtest.h>

#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

using testing::MissionRun;
using testing::ScriptedBackend;

MissionRun run_budgeted(const std::string& source, const Budgets& budgets, ScriptedBackend& b) {
  MissionOptions o = testing::source_options(source);
  o.budgets = budgets;
  return testing::run_options(o, b);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

TEST(MemoryBudget, CountsBlocksAndRefusesGrowthOverTheCap) {
  MemoryBudget m(1000);
  void* a = MemoryBudget::allocate(&m, nullptr, 5 /* a type tag, not a size */, 600);
  ASSERT_NE(a, nullptr);
  EXPECT_EQ(m.used(), 600u);
  EXPECT_EQ(MemoryBudget::allocate(&m, nullptr, 0, 500), nullptr);  // 1100 > 1000
  EXPECT_TRUE(m.refused());
  EXPECT_EQ(m.refused_request(), 500u);
  void* b = MemoryBudget::allocate(&m, a, 600, 300);  // shrinking always works
  ASSERT_NE(b, nullptr);
  EXPECT_EQ(m.used(), 300u);
  void* c = MemoryBudget::allocate(&m, nullptr, 0, 700);  // exactly the cap
  ASSERT_NE(c, nullptr);
  EXPECT_EQ(m.used(), 1000u);
  EXPECT_EQ(m.peak(), 1000u);
  EXPECT_EQ(MemoryBudget::allocate(&m, b, 300, 0), nullptr);  // free
  EXPECT_EQ(MemoryBudget::allocate(&m, c, 700, 0), nullptr);
  EXPECT_EQ(m.used(), 0u);
}

TEST(Budgets, ValidateNamesTheBadField) {
  Budgets b;
  b.wall_s = -1;
  try {
    b.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_TRUE(contains(e.what(), "budgets.wall_s must be a finite number > 0 (got -1)"));
  }
  Budgets m;
  m.memory_bytes = 1000;
  EXPECT_THROW(m.validate(), std::invalid_argument);
}

TEST(InstructionBudget, StopsALoopThatPcallTriesToHoldOn) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.instructions = 1'000'000;
  const MissionRun run = run_budgeted(R"(eel.forward{distance = 1}
for i = 1, 100 do
  pcall(function() while true do end end)
  xpcall(function() while true do end end, function() while true do end end)
end
log.info("escaped")
eel.forward{distance = 1}
)",
                                      budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(contains(run.outcome.reason,
                       "instruction budget exceeded: more than 1000000 Lua instructions since "
                       "the last motion call (budgets.instructions)"))
      << run.outcome.reason;
  EXPECT_EQ(run.outcome.where, "mission.lua:3");
  EXPECT_TRUE(b.logs().empty() || !contains(b.logs()[0], "escaped"));
  EXPECT_EQ(b.motions().size(), 1u);
  EXPECT_EQ(b.count("stop: mission failed"), 1);
}

TEST(InstructionBudget, IsPerSliceBetweenMotions) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.instructions = 1'000'000;
  // ~400k instructions before each of 4 motions: 1.6 M in all, but never 1 M in one slice.
  const MissionRun run = run_budgeted(R"(for leg = 1, 4 do
  local x = 0
  for i = 1, 200000 do x = x + i end
  eel.forward{distance = 1}
end
)",
                                      budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  EXPECT_EQ(b.motions().size(), 4u);
}

TEST(WallClockBudget, StopsLuaThatRunsTooLongBetweenMotions) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.instructions = 2'000'000'000;  // ~10 s: reached only if the wall clock were not checked
  budgets.wall_s = 0.2;
  const MissionRun run = run_budgeted("eel.hold{seconds = 1}\nwhile true do end\n", budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(contains(run.outcome.reason, "wall-clock budget exceeded")) << run.outcome.reason;
  EXPECT_TRUE(
      contains(run.outcome.reason, "since the last motion call (limit 0.2 s, budgets.wall_s)"));
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
}

TEST(MemoryBudget, AMissionCannotCatchItsWayPastTheCap) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.memory_bytes = 4 << 20;
  const MissionRun run = run_budgeted(R"(local ok, err = pcall(string.rep, "x", 1 << 30)
log.info("caught", ok, err)
eel.forward{distance = 1}
)",
                                      budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(
      contains(run.outcome.reason, "memory budget exceeded: the Lua heap reached its cap of 4 MiB"))
      << run.outcome.reason;
  EXPECT_TRUE(b.motions().empty());
}

TEST(MemoryBudget, TablesGrowingWithoutBoundHitTheCap) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.memory_bytes = 8 << 20;
  const MissionRun run =
      run_budgeted("local t = {}\nwhile true do t[#t + 1] = {#t} end\n", budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(contains(run.outcome.reason, "memory budget exceeded")) << run.outcome.reason;
  EXPECT_EQ(run.outcome.where, "mission.lua:2");
}

TEST(AbortBudget, AHandlerThatLoopsEndsInAQuickStop) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.abort_instructions = 100'000;
  const MissionRun run =
      run_budgeted(R"(mission.on_abort(function() log.warn("handler starts") while true do end end)
mission.on_abort(function() log.warn("second handler") end)
eel.forward{distance = 1}
error("give up")
)",
                   budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(run.outcome.reason, "give up");
  ASSERT_EQ(run.outcome.abort_handler_errors.size(), 1u);
  EXPECT_TRUE(contains(run.outcome.abort_handler_errors[0],
                       "instruction budget exceeded: more than 100000 Lua instructions in the "
                       "on_abort handlers (budgets.abort_instructions)"))
      << run.outcome.abort_handler_errors[0];
  EXPECT_TRUE(run.outcome.quick_stopped);
  EXPECT_FALSE(run.outcome.stopped);
  EXPECT_EQ(b.count("quick_stop: on_abort: instruction budget exceeded"), 1);
  EXPECT_EQ(b.count("stop:"), 0);
  bool second = false;
  for (const auto& l : b.logs()) second = second || contains(l, "second handler");
  EXPECT_FALSE(second);
}

TEST(AbortBudget, HandlersGetMemoryEvenAfterTheMissionExhaustedIt) {
  ScriptedBackend b;
  Budgets budgets;
  budgets.memory_bytes = 4 << 20;
  const MissionRun run = run_budgeted(R"(mission.on_abort(function(reason)
  local t = {}
  for i = 1, 1000 do t[i] = tostring(i) end
  log.warn("handler ran: " .. #t)
end)
local hog = {}
while true do hog[#hog + 1] = string.rep("y", 1000) end
)",
                                      budgets, b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kFailed);
  EXPECT_TRUE(contains(run.outcome.reason, "memory budget exceeded"));
  bool ran = false;
  for (const auto& l : b.logs()) ran = ran || contains(l, "handler ran: 1000");
  EXPECT_TRUE(ran);
  EXPECT_TRUE(run.outcome.stopped);
  EXPECT_FALSE(run.outcome.quick_stopped);
}

TEST(Budgets, FormatBytes) {
  EXPECT_EQ(format_bytes(64u << 20), "64 MiB");
  EXPECT_EQ(format_bytes(512u << 10), "512 KiB");
  EXPECT_EQ(format_bytes(300), "300 B");
  EXPECT_EQ(format_bytes(1000000000), "953.7 MiB");
  EXPECT_EQ(format_bytes(1536), "1.5 KiB");
}

}  // namespace
}  // namespace anguilla::mission
