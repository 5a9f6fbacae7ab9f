#include "runtime/teleop/velocity_mapping.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace anguilla::teleop {
namespace {

DriveLimits limits() {
  DriveLimits l;
  l.reach = {2.0, 1.0, 0.5};  // m, m, rad per period
  l.reach_fraction = 0.8;
  l.period_s = 4.0;
  return l;
}

TEST(VelocityMapping, SpeedTimesPeriodWithinReach) {
  const MappedCommand m = to_drive_command({0.1, 0.0, 0.0}, limits());
  EXPECT_DOUBLE_EQ(m.drive.forward, 0.4);
  EXPECT_EQ(m.drive.sideways, 0.0);
  EXPECT_EQ(m.drive.turn, 0.0);
  EXPECT_FALSE(m.clamped);
  EXPECT_DOUBLE_EQ(m.velocity.forward, 0.1);
}

TEST(VelocityMapping, LeftIsMinusSidewaysAndTurnIsCounterClockwise) {
  // ROS: linear.y to the left; the middle link's +y is the eel's right (step.h).
  const MappedCommand m = to_drive_command({0.0, 0.05, 0.02}, limits());
  EXPECT_DOUBLE_EQ(m.drive.sideways, -0.2);
  EXPECT_DOUBLE_EQ(m.drive.turn, 0.08);
  EXPECT_DOUBLE_EQ(m.velocity.left, 0.05);
}

TEST(VelocityMapping, BeyondReachIsScaledDownKeepingTheDirection) {
  // 1 m/s forward for 4 s = 4 m, reach 0.8 * 2 = 1.6 m; turn 0.1 rad/s = 0.4 rad, reach 0.4.
  const MappedCommand m = to_drive_command({1.0, 0.0, 0.1}, limits());
  EXPECT_TRUE(m.clamped);
  const double n = 4.0 / 1.6 + 0.4 / 0.4;  // the sum of the reach fractions asked
  EXPECT_NEAR(m.drive.forward, 4.0 / n, 1e-12);
  EXPECT_NEAR(m.drive.turn, 0.4 / n, 1e-12);
  EXPECT_NEAR(std::abs(m.drive.forward) / 1.6 + std::abs(m.drive.turn) / 0.4, 1.0, 1e-12);
  EXPECT_NEAR(m.drive.turn / m.drive.forward, 0.1, 1e-12);  // same direction as asked
}

TEST(VelocityMapping, MaxVelocityIsReachFractionOverPeriod) {
  const Velocity v = limits().max_velocity();
  EXPECT_DOUBLE_EQ(v.forward, 0.8 * 2.0 / 4.0);
  EXPECT_DOUBLE_EQ(v.left, 0.8 * 1.0 / 4.0);
  EXPECT_DOUBLE_EQ(v.yaw_rate, 0.8 * 0.5 / 4.0);
  // Each axis alone at its top speed is within reach; all three at once are not.
  EXPECT_FALSE(to_drive_command({v.forward, 0, 0}, limits()).clamped);
  EXPECT_FALSE(to_drive_command({0, v.left, 0}, limits()).clamped);
  EXPECT_FALSE(to_drive_command({0, 0, v.yaw_rate}, limits()).clamped);
  EXPECT_TRUE(to_drive_command(v, limits()).clamped);
}

TEST(VelocityMapping, NonFiniteIsRefusedNamingTheComponent) {
  try {
    to_drive_command({0.0, NAN, 0.0}, limits());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("left = nan"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace anguilla::teleop
