#include "drivers/sim/simulated_eel.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/gait_reference.h"

namespace anguilla::sim {
namespace {

TEST(SimulatedEel, StillJointsLeaveTheBodyAtRest) {
  const std::vector<double> r{0.1, -0.2, 0.3, 0.0};
  SimulatedEel eel(default_plant_parameters(), r);
  for (int k = 0; k < 1000; ++k) eel.step(1e-3, r);
  EXPECT_EQ(eel.pose().x, 0.0);
  EXPECT_EQ(eel.pose().y, 0.0);
  EXPECT_EQ(eel.pose().theta, 0.0);
}

TEST(SimulatedEel, TravellingWaveSwimsTowardsMinusXWithQuadraticDrag) {
  EXPECT_EQ(default_plant_parameters().drag, model::DragLaw::kQuadratic);
  SimulatedEel eel(default_plant_parameters(), testing::travelling_wave_joint_angles(0.0));
  const double dt = 1e-3;
  const int steps = static_cast<int>(2.0 * 2.0 * M_PI / dt);
  for (int k = 1; k <= steps; ++k) eel.step(dt, testing::travelling_wave_joint_angles(k * dt));
  EXPECT_LT(eel.pose().x, -0.5);
  for (int j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(eel.state()[model::state_index::kR + j],
                     testing::travelling_wave_joint_angles(steps * dt)[j]);
}

TEST(SimulatedEel, DragLawChangesThePlant) {
  model::EelParameters linear = default_plant_parameters();
  linear.drag = model::DragLaw::kLinear;
  SimulatedEel a(default_plant_parameters(), testing::travelling_wave_joint_angles(0.0));
  SimulatedEel b(linear, testing::travelling_wave_joint_angles(0.0));
  for (int k = 1; k <= 3000; ++k) {
    a.step(1e-3, testing::travelling_wave_joint_angles(k * 1e-3));
    b.step(1e-3, testing::travelling_wave_joint_angles(k * 1e-3));
  }
  EXPECT_GT(std::abs(a.pose().x - b.pose().x), 1e-3);
}

TEST(SimulatedEel, WrongJointCountIsRefused) {
  EXPECT_THROW(SimulatedEel(default_plant_parameters(), std::vector<double>{0.0}),
               std::invalid_argument);
}

}  // namespace
}  // namespace anguilla::sim
