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

// The forward wave is psi_k(t) = a sin(t - (k-1) beta) in relative angles along the chain,
// beta = pi/3 by default (the paper's, docs/design.md), pi/2 (the earlier wave) on request.
TEST(TravellingWave, ForwardWaveIsTheSpecifiedRelativeAngleWave) {
  for (double beta : {kPi / 3, kPi / 2}) {
    const auto wave = beta == kPi / 3
                          ? travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi)
                          : travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi, false, beta);
    EXPECT_NEAR(wave.gait.cost(), 4 * kPi * (kPi / 6) * (kPi / 6), 1e-12);
    for (double t : {0.0, 0.4, 2.0, 5.5}) {
      const Eigen::VectorXd r = wave.shape0 + wave.gait.basis.displacement(wave.gait.alpha, 4, t);
      double psi[4];
      model::relative_angles_from_joint(kReel, r.data(), psi);
      for (int k = 0; k < 4; ++k)
        EXPECT_NEAR(psi[k], kPi / 6 * std::sin(t - k * beta), 1e-14)
            << "beta=" << beta << " t=" << t << " k=" << k;
    }
  }
  EXPECT_THROW(travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi, false, 0.0),
               model::FieldError);
  EXPECT_THROW(travelling_wave(kReel, Primitive::kForward, 5, 2 * kPi, false, 4.0),
               model::FieldError);
}

// The paper's turning wave as reconstructed: phi_j = c_j + a sin(t + ph_j) in the joint angles
// themselves, J = 4 pi a^2 = 3.443 (the paper's J_wave).
TEST(TravellingWave, PaperTurnReconstructionIsTheStatedWave) {
  const auto wave = paper_turn_reconstruction(kReel, 5, 2 * kPi);
  const double a = 0.52343;
  const double ph[4] = {kPi, 2 * kPi / 3, kPi, 1.5 * kPi};
  const double c[4] = {kPi / 4, kPi / 4, -kPi / 4, -kPi / 4};
  EXPECT_NEAR(wave.gait.cost(), 4 * kPi * a * a, 1e-12);
  EXPECT_NEAR(wave.gait.cost(), 3.443, 5e-4);
  for (double t : {0.0, 1.0, 3.3}) {
    const Eigen::VectorXd r = wave.shape0 + wave.gait.basis.displacement(wave.gait.alpha, 4, t);
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(r[j], c[j] + a * std::sin(t + ph[j]), 1e-14);
  }
  // It turns (0.97 rad per period, the reconstruction's figure).
  EXPECT_NEAR(std::abs(play(wave)[2]), 0.97, 0.01);
  model::EelParameters seven;
  seven.n_links = 7;
  EXPECT_THROW(paper_turn_reconstruction(seven, 5, 2 * kPi), model::FieldError);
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
