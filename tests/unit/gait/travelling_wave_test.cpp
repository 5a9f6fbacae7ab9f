#include "runtime/gait/travelling_wave.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "runtime/gait/gait.h"
#include "runtime/model/link_kinematics.h"

namespace anguilla::gait {
namespace {

constexpr double kPi = std::numbers::pi;
const model::EelParameters kReel;

Eigen::VectorXd play(const TravellingWave& wave, int periods = 1) {
  SimulationOptions options;
  options.periods = periods;
  return simulate_gait(kReel, wave.gait, rest_state(kReel, wave.shape0), options);
}

TEST(TravellingWave, CostIsFourPiASquared) {
  for (Primitive p : {Primitive::kForward, Primitive::kTurn, Primitive::kParallel}) {
    const auto wave = travelling_wave(kReel, p, 5, 2 * kPi);
    EXPECT_NEAR(wave.gait.cost(), 4 * kPi * (kPi / 6) * (kPi / 6), 1e-12) << to_string(p);
    EXPECT_NEAR(wave.gait.cost(), 3.445, 5e-4);
  }
}

// The forward wave is psi_k(t) = a sin(t - (k-1) pi/2) in relative angles along the chain.
TEST(TravellingWave, ForwardWaveIsTheSpecifiedRelativeAngleWave) {
  const auto wave = travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi);
  for (double t : {0.0, 0.4, 2.0, 5.5}) {
    const Eigen::VectorXd r = wave.shape0 + wave.gait.basis.displacement(wave.gait.alpha, 4, t);
    double psi[4];
    model::relative_angles_from_joint(kReel, r.data(), psi);
    for (int k = 0; k < 4; ++k)
      EXPECT_NEAR(psi[k], kPi / 6 * std::sin(t - k * kPi / 2), 1e-14) << "t=" << t << " k=" << k;
  }
}

TEST(TravellingWave, ForwardSwimsHeadFirstAndReverseSwimsTailFirst) {
  const Eigen::VectorXd z = play(travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi), 2);
  EXPECT_LT(z[0], -3.0);  // head is at -x of the body frame
  const Eigen::VectorXd back =
      play(travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi, true), 2);
  EXPECT_GT(back[0], 3.0);
}

// Turn in place: much rotation, little translation (both ways).
TEST(TravellingWave, TurnRotatesWithLittleTranslation) {
  for (bool reverse : {false, true}) {
    const Eigen::VectorXd z = play(travelling_wave(kReel, Primitive::kTurn, 5, 2 * kPi, reverse));
    EXPECT_GT(std::abs(z[2]), 0.5);
    EXPECT_LT(std::hypot(z[0], z[1]), 0.06 * std::abs(z[2]));
    EXPECT_EQ(z[2] > 0, reverse);  // the base wave turns clockwise
  }
}

// Parallel: sideways with (by front-back symmetry) no rotation and no forward motion.
TEST(TravellingWave, ParallelTranslatesSidewaysWithoutRotating) {
  for (bool reverse : {false, true}) {
    const Eigen::VectorXd z =
        play(travelling_wave(kReel, Primitive::kParallel, 5, 2 * kPi, reverse), 2);
    EXPECT_GT(std::abs(z[1]), 1.5);
    EXPECT_LT(std::abs(z[0]), 1e-9);
    EXPECT_LT(std::abs(z[2]), 1e-9);
    EXPECT_EQ(z[1] > 0, reverse);
  }
}

TEST(TravellingWave, ParsesPrimitiveNames) {
  EXPECT_EQ(primitive_from_string("turn"), Primitive::kTurn);
  EXPECT_THROW(primitive_from_string("backflip"), std::invalid_argument);
}

}  // namespace
}  // namespace anguilla::gait
