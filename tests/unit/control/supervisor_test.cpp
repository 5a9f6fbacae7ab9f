// The supervisor's state machine: OK / DEGRADED / STOPPED, each with its reasons, and the
// rules that move between them (supervisor.h).
#include "runtime/control/supervisor.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace anguilla::control {
namespace {

bool mentions(const SafetyStatus& s, const std::string& text) {
  for (const std::string& r : s.reasons)
    if (r.find(text) != std::string::npos) return true;
  return false;
}

TEST(Supervisor, StartsOkAndReportsItOnce) {
  Supervisor sup;
  sup.start(0.0);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  EXPECT_TRUE(sup.status().reasons.empty());
  EXPECT_TRUE(sup.take_changed());
  EXPECT_FALSE(sup.take_changed());
  sup.cycle(0.005, false);
  EXPECT_FALSE(sup.take_changed());
}

TEST(Supervisor, StopKeepsEveryReasonOnceAndCountsStops) {
  Supervisor sup;
  sup.start(0.0);
  sup.take_changed();
  sup.stop(1.0, "drive fault: joint 2");
  sup.stop(1.005, "heartbeat lost: joint 3");
  sup.stop(1.01, "drive fault: joint 2");  // the same reason again is not listed twice
  const SafetyStatus& s = sup.status();
  EXPECT_EQ(s.state, SafetyState::kStopped);
  ASSERT_EQ(s.reasons.size(), 2u);
  EXPECT_EQ(s.reasons[0], "drive fault: joint 2");
  EXPECT_EQ(s.reasons[1], "heartbeat lost: joint 3");
  EXPECT_DOUBLE_EQ(s.since, 1.0);
  EXPECT_EQ(s.stops, 1u);
  EXPECT_TRUE(sup.take_changed());
}

TEST(Supervisor, OnlyAnExplicitRecoveryLeavesStopped) {
  Supervisor sup;
  sup.start(0.0);
  sup.stop(1.0, "EMCY");
  // Time passing, good periods and fixes do not clear a stop.
  for (int k = 0; k < 1000; ++k) sup.cycle(1.0 + 0.005 * k, false);
  sup.period_started(4.0, false);
  sup.fix_received(4.0);
  EXPECT_EQ(sup.status().state, SafetyState::kStopped);
  sup.recovery_started(6.0);
  EXPECT_TRUE(sup.status().recovering);
  EXPECT_EQ(sup.status().state, SafetyState::kStopped);
  sup.recovered(6.5);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  EXPECT_FALSE(sup.status().recovering);
  EXPECT_TRUE(sup.status().reasons.empty());
  EXPECT_EQ(sup.status().recoveries, 1u);
  // A recovery when nothing stopped is no recovery.
  sup.recovered(7.0);
  EXPECT_EQ(sup.status().recoveries, 1u);
  // A second stop counts.
  sup.stop(8.0, "bus-off");
  EXPECT_EQ(sup.status().stops, 2u);
}

TEST(Supervisor, AFailedRecoveryStaysStoppedWithItsReason) {
  Supervisor sup;
  sup.start(0.0);
  sup.stop(1.0, "drive fault");
  sup.recovery_started(2.0);
  sup.stop(7.0, "recovery failed: joint 2 fault");
  EXPECT_EQ(sup.status().state, SafetyState::kStopped);
  EXPECT_FALSE(sup.status().recovering);
  EXPECT_TRUE(mentions(sup.status(), "drive fault"));
  EXPECT_TRUE(mentions(sup.status(), "recovery failed"));
  EXPECT_EQ(sup.status().stops, 1u);  // still the same stop
}

TEST(Supervisor, FallbacksInARowDegradeAndAFreshSolveClears) {
  SupervisorOptions o;
  o.fallback_streak = 3;
  Supervisor sup(o);
  sup.start(0.0);
  sup.period_started(6.3, true);
  sup.period_started(12.6, true);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);  // two are not a streak of three
  sup.period_started(18.9, false);                  // a solve in between resets the count
  sup.period_started(25.2, true);
  sup.period_started(31.5, true);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  sup.take_changed();
  sup.period_started(37.8, true);
  EXPECT_EQ(sup.status().state, SafetyState::kDegraded);
  EXPECT_TRUE(mentions(sup.status(), "fell back 3 periods in a row"));
  EXPECT_DOUBLE_EQ(sup.status().since, 37.8);
  EXPECT_TRUE(sup.take_changed());
  sup.period_started(44.1, false);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  EXPECT_TRUE(sup.status().reasons.empty());
}

TEST(Supervisor, MissingFixesDegradeOnlyPastTheTimeout) {
  SupervisorOptions o;
  o.fix_timeout_s = 2.0;
  Supervisor sup(o);
  sup.start(0.0);
  // No fix ever and none expected: dead reckoning is this robot's normal mode.
  for (double t = 0; t < 10.0; t += 0.1) sup.cycle(t, false);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  sup.fix_received(10.0);
  sup.cycle(11.9, false);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  sup.cycle(12.1, false);
  EXPECT_EQ(sup.status().state, SafetyState::kDegraded);
  EXPECT_TRUE(mentions(sup.status(), "no pose fix for over 2 s"));
  sup.take_changed();
  sup.cycle(13.0, false);  // the reason does not change with time: no change to report
  EXPECT_FALSE(sup.take_changed());
  sup.fix_received(13.1);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
}

TEST(Supervisor, ExpectedFixesAreWatchedFromTheStart) {
  SupervisorOptions o;
  o.fix_timeout_s = 1.0;
  o.expect_fixes = true;
  Supervisor sup(o);
  sup.start(0.0);
  sup.cycle(0.9, false);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  sup.cycle(1.1, false);
  EXPECT_EQ(sup.status().state, SafetyState::kDegraded);
}

TEST(Supervisor, BothDegradationsAreListed) {
  SupervisorOptions o;
  o.fix_timeout_s = 1.0;
  o.fallback_streak = 1;
  o.expect_fixes = true;
  Supervisor sup(o);
  sup.start(0.0);
  sup.period_started(2.0, true);
  EXPECT_EQ(sup.status().state, SafetyState::kDegraded);
  EXPECT_EQ(sup.status().reasons.size(), 2u);
}

TEST(Supervisor, ADeadlineMissStreakAsksForAStopAndLateCyclesApartDoNot) {
  SupervisorOptions o;
  o.deadline_miss_streak = 4;
  Supervisor sup(o);
  sup.start(0.0);
  double t = 0.0;
  // Three late cycles, one on time, three late: never four in a row.
  for (int round = 0; round < 2; ++round) {
    for (int k = 0; k < 3; ++k) EXPECT_FALSE(sup.cycle(t += 0.005, true));
    EXPECT_FALSE(sup.cycle(t += 0.005, false));
  }
  for (int k = 0; k < 3; ++k) EXPECT_FALSE(sup.cycle(t += 0.005, true));
  const auto why = sup.cycle(t += 0.005, true);
  ASSERT_TRUE(why);
  EXPECT_NE(why->find("missed its deadline 4 cycles in a row"), std::string::npos) << *why;
  // The supervisor only asks: the caller stops (and a stopped robot is not asked again).
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
  sup.stop(t, *why);
  EXPECT_FALSE(sup.cycle(t += 0.005, true));
}

TEST(Supervisor, ZeroTurnsARuleOff) {
  SupervisorOptions o;
  o.deadline_miss_streak = 0;
  o.fallback_streak = 0;
  o.fix_timeout_s = 0.0;
  o.expect_fixes = true;
  Supervisor sup(o);
  sup.start(0.0);
  for (int k = 0; k < 100; ++k) {
    EXPECT_FALSE(sup.cycle(0.005 * k, true));
    sup.period_started(0.005 * k, true);
  }
  sup.cycle(1e4, false);
  EXPECT_EQ(sup.status().state, SafetyState::kOk);
}

TEST(Supervisor, BadOptionsAreRefusedNamingTheValue) {
  SupervisorOptions o;
  o.fallback_streak = -1;
  EXPECT_THROW(Supervisor{o}, std::invalid_argument);
  o = {};
  o.fix_timeout_s = -0.5;
  EXPECT_THROW(Supervisor{o}, std::invalid_argument);
  o = {};
  o.deadline_miss_streak = -2;
  try {
    Supervisor sup(o);
    FAIL() << "accepted deadline_miss_streak = -2";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace anguilla::control
