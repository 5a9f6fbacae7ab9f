#include "drivers/sim/servo_axis.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace anguilla::sim {
namespace {

TEST(ServoAxis, ConvergesToAStepWithoutOvershootAtCriticalDamping) {
  ServoAxis axis(ServoParameters{});
  double peak = 0.0;
  for (int k = 0; k < 2000; ++k) {
    axis.step(1e-3, 0.1, 0.0);
    peak = std::max(peak, axis.position());
  }
  EXPECT_NEAR(axis.position(), 0.1, 1e-6);
  EXPECT_LT(peak, 0.1 * 1.01);
}

TEST(ServoAxis, RespectsVelocityAndTorqueLimits) {
  ServoParameters p;
  p.max_velocity = 1.0;
  p.max_torque = 0.5;
  ServoAxis axis(p);
  double fastest = 0.0, strongest = 0.0;
  for (int k = 0; k < 3000; ++k) {
    axis.step(1e-3, 2.0, 0.0);
    fastest = std::max(fastest, std::abs(axis.velocity()));
    strongest = std::max(strongest, std::abs(axis.torque()));
  }
  EXPECT_LE(fastest, 1.0);
  EXPECT_LE(strongest, 0.5);
  EXPECT_NEAR(fastest, 1.0, 1e-9);  // the limit is reached on a 2 rad step
  EXPECT_NEAR(axis.position(), 2.0, 1e-3);
}

TEST(ServoAxis, StuckJointDoesNotMove) {
  ServoAxis axis(ServoParameters{}, 0.2);
  axis.set_stuck(true);
  for (int k = 0; k < 100; ++k) axis.step(1e-3, 1.0, 1.0);
  EXPECT_EQ(axis.position(), 0.2);
  EXPECT_EQ(axis.velocity(), 0.0);
}

TEST(ServoAxis, InvalidParametersNameTheField) {
  ServoParameters p;
  p.max_torque = -1.0;
  try {
    ServoAxis axis(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_torque = -1"), std::string::npos);
  }
}

}  // namespace
}  // namespace anguilla::sim
