#include "runtime/teleop/teleop_controller.h"

#include <vector>

#include <gtest/gtest.h>

namespace anguilla::teleop {
namespace {

struct FakeSink final : DriveSink {
  std::vector<control::DriveCommand> drives;
  std::vector<std::string> halts;
  std::string refuse;
  std::string drive(const control::DriveCommand& c) override {
    drives.push_back(c);
    return refuse;
  }
  void halt(const std::string& reason) override { halts.push_back(reason); }
};

TeleopOptions options() {
  TeleopOptions o;
  o.limits.reach = {2.0, 1.0, 0.5};
  o.limits.reach_fraction = 0.8;
  o.limits.period_s = 4.0;
  o.key_deadman_s = 1.0;
  o.dds_deadman_s = 0.5;
  return o;
}

TEST(TeleopController, ForwardKeyAtHalfSpeedAsksHalfTheReach) {
  FakeSink sink;
  TeleopController t(sink, options());
  ASSERT_TRUE(t.key(Key::kForward, 0.0));
  ASSERT_EQ(sink.drives.size(), 1u);
  EXPECT_DOUBLE_EQ(sink.drives[0].forward, 0.5 * 0.8 * 2.0);  // level 5 of 10
  EXPECT_EQ(sink.drives[0].turn, 0.0);
  t.key(Key::kTurnLeft, 0.1);
  EXPECT_EQ(sink.drives.back().forward, 0.0);  // a key sets the whole motion
  EXPECT_DOUBLE_EQ(sink.drives.back().turn, 0.5 * 0.8 * 0.5);
  t.key(Key::kParallelRight, 0.2);
  EXPECT_DOUBLE_EQ(sink.drives.back().sideways, 0.5 * 0.8 * 1.0);  // right = +y (step.h)
  t.key(Key::kBackward, 0.3);
  EXPECT_DOUBLE_EQ(sink.drives.back().forward, -0.8);
}

TEST(TeleopController, SpeedLevelsReapplyTheMotionAndStayIn1To10) {
  FakeSink sink;
  TeleopController t(sink, options());
  t.key(Key::kForward, 0.0);
  t.key(Key::kFaster, 0.1);
  EXPECT_DOUBLE_EQ(sink.drives.back().forward, 0.6 * 1.6);
  for (int k = 0; k < 10; ++k) t.key(Key::kFaster, 0.2);
  EXPECT_EQ(t.state().level, 10);
  EXPECT_DOUBLE_EQ(sink.drives.back().forward, 1.6);
  for (int k = 0; k < 20; ++k) t.key(Key::kSlower, 0.3);
  EXPECT_EQ(t.state().level, 1);
  EXPECT_DOUBLE_EQ(sink.drives.back().forward, 0.16);
}

TEST(TeleopController, SpaceHaltsAtOnce) {
  FakeSink sink;
  TeleopController t(sink, options());
  t.key(Key::kForward, 0.0);
  const auto e = t.key(Key::kStop, 0.2);
  ASSERT_TRUE(e && e->stop);
  ASSERT_EQ(sink.halts.size(), 1u);
  EXPECT_EQ(sink.halts[0], "space");
  EXPECT_TRUE(t.state().velocity.zero());
}

TEST(TeleopController, KeyDeadmanFiresOnlyAfterItsTime) {
  FakeSink sink;
  TeleopController t(sink, options());
  t.key(Key::kForward, 0.0);
  for (int k = 1; k <= 10; ++k) {  // the key repeats, the last at 2.5 s (exact in binary)
    const double now = 0.25 * k;
    t.key(Key::kForward, now);
    EXPECT_FALSE(t.tick(now + 0.05));
  }
  EXPECT_TRUE(sink.halts.empty());
  EXPECT_FALSE(t.tick(2.5 + 1.0));  // exactly the deadman time: not yet
  const auto e = t.tick(2.5 + 1.01);
  ASSERT_TRUE(e);
  EXPECT_EQ(e->what, "deadman");
  ASSERT_EQ(sink.halts.size(), 1u);
  EXPECT_NE(sink.halts[0].find("deadman: no keys command for 1 s"), std::string::npos);
  EXPECT_EQ(t.state().deadman_stops, 1u);
  EXPECT_FALSE(t.tick(10.0));  // stopped: nothing more to stop
}

TEST(TeleopController, DdsDeadmanIsItsOwnAndAZeroTwistNeedsNoDeadman) {
  FakeSink sink;
  TeleopController t(sink, options());
  t.velocity({0.1, 0.0, 0.0}, 0.0);
  EXPECT_FALSE(t.tick(0.45));
  EXPECT_TRUE(t.tick(0.55));
  t.velocity({0.0, 0.0, 0.0}, 1.0);  // a zero command: the playing period ends, no halt
  EXPECT_EQ(sink.halts.size(), 1u);
  EXPECT_TRUE(sink.drives.back().zero());
  EXPECT_FALSE(t.tick(5.0));
}

TEST(TeleopController, ClosedGateRefusesAndCountsAndStopsAMotion) {
  FakeSink sink;
  TeleopController t(sink, options());
  t.key(Key::kForward, 0.0);
  t.set_gate(false, "mission square.lua running", 0.1);
  EXPECT_EQ(sink.halts.size(), 1u);
  const std::size_t before = sink.drives.size();
  EXPECT_FALSE(t.key(Key::kForward, 0.2));
  EXPECT_FALSE(t.velocity({0.1, 0, 0}, 0.3));
  EXPECT_EQ(sink.drives.size(), before);
  EXPECT_EQ(t.state().refused, 2u);
  t.set_gate(true, "mission paused", 0.4);
  EXPECT_TRUE(t.key(Key::kForward, 0.5));
}

TEST(TeleopController, ARefusingSinkIsReportedNotAccepted) {
  FakeSink sink;
  sink.refuse = "the executor is stopped after a fault: x";
  TeleopController t(sink, options());
  EXPECT_FALSE(t.key(Key::kForward, 0.0));
  EXPECT_EQ(t.state().last_error, sink.refuse);
  EXPECT_EQ(t.state().refused, 1u);
  EXPECT_TRUE(t.state().velocity.zero());
}

TEST(TeleopController, EventsReachTheListener) {
  FakeSink sink;
  std::vector<CommandEvent> events;
  TeleopController t(sink, options(), [&](const CommandEvent& e) { events.push_back(e); });
  t.velocity({5.0, 0.0, 0.0}, 0.0);  // far beyond reach: clamped
  t.stop("the terminal hung up (SIGHUP)", CommandSource::kKeys, 0.1);
  ASSERT_EQ(events.size(), 2u);
  EXPECT_TRUE(events[0].clamped);
  EXPECT_DOUBLE_EQ(events[0].drive.forward, 1.6);
  EXPECT_EQ(events[0].what, "cmd_vel");
  EXPECT_TRUE(events[1].stop);
  EXPECT_EQ(events[1].reason, "the terminal hung up (SIGHUP)");
}

}  // namespace
}  // namespace anguilla::teleop
