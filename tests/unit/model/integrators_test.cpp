#include "runtime/model/integrators.h"

#include <cmath>

#include <gtest/gtest.h>

#include "runtime/model/reduced_dynamics.h"
#include "tests/unit/model/periodic_input.h"

namespace anguilla::model {
namespace {

using Vec = StateVector<double>;
constexpr double kTwoPi = 6.283185307179586;

// REEL II at rest in the input's initial shape, driven by a random periodic input.
struct EelUnderInput {
  EelParameters params;
  testing::PeriodicInput input;
  Vec z0 = Vec::Zero(10);
  EelUnderInput(int harmonics, unsigned seed) : input(4, harmonics, seed) {
    for (int j = 0; j < 4; ++j) z0[6 + j] = input.r0[j];
  }
  void operator()(double t, const Vec& z, Vec& zdot) const {
    double u[4];
    input.velocity(t, u);
    state_derivative(params, z.data(), u, zdot.data());
  }
};

// The adaptive integrator against a closed form: a damped rotation.
TEST(Integrators, AdaptiveMatchesAClosedForm) {
  auto rhs = [](double, const Eigen::Vector2d& z, Eigen::Vector2d& zdot) {
    zdot << -0.3 * z[0] - 2.0 * z[1], 2.0 * z[0] - 0.3 * z[1];
  };
  AdaptiveStats stats;
  const Eigen::Vector2d z =
      integrate_adaptive(rhs, Eigen::Vector2d(1.0, 0.0), 0.0, 5.0, {}, &stats);
  const double decay = std::exp(-0.3 * 5.0);
  EXPECT_NEAR(z[0], decay * std::cos(10.0), 1e-11);
  EXPECT_NEAR(z[1], decay * std::sin(10.0), 1e-11);
  EXPECT_GT(stats.accepted, 10);
}

// RK4 is fourth order on the eel: halving the step divides the error by ~16.
TEST(Integrators, Rk4ErrorFallsSixteenfoldWhenTheStepHalves) {
  const EelUnderInput eel(2, 3);
  const Vec& z0 = eel.z0;
  const auto& rhs = eel;
  const Vec reference = integrate_adaptive(rhs, z0, 0.0, kTwoPi);
  double previous = 0.0;
  for (int steps : {128, 256, 512}) {
    const Vec z = integrate_rk4(rhs, z0, 0.0, kTwoPi, steps);
    const double err = (z - reference).head<6>().norm();
    if (previous > 0.0) {
      const double ratio = previous / err;
      EXPECT_GT(ratio, 12.0) << "steps " << steps;
      EXPECT_LT(ratio, 21.0) << "steps " << steps;
    }
    previous = err;
  }
}

// Joint angles integrated by RK4 return exactly for periodic inputs (r(T) = r(0)).
TEST(Integrators, ShapeReturnsAfterOnePeriod) {
  const EelUnderInput eel(5, 9);
  const Vec& z0 = eel.z0;
  const auto& rhs = eel;
  const Vec z = integrate_rk4(rhs, z0, 0.0, kTwoPi, 128);
  EXPECT_LT((z.tail<4>() - z0.tail<4>()).norm(), 1e-13);
  // ...and half way through they have moved (the check is not vacuous).
  const Vec zh = integrate_rk4(rhs, z0, 0.0, kTwoPi / 2, 64);
  EXPECT_GT((zh.tail<4>() - z0.tail<4>()).norm(), 0.1);
}

// A non-finite step is rejected, never accepted into the result: the run fails loudly.
TEST(Integrators, AdaptiveRejectsNonFiniteSteps) {
  auto rhs = [](double t, const Eigen::Vector2d& z, Eigen::Vector2d& zdot) {
    zdot << (t > 0.5 ? std::nan("") : -z[0]), 0.0;
  };
  EXPECT_THROW(integrate_adaptive(rhs, Eigen::Vector2d(1, 0), 0.0, 1.0), std::runtime_error);
}

TEST(Integrators, RejectsZeroSteps) {
  auto rhs = [](double, const Eigen::Vector2d& z, Eigen::Vector2d& zdot) { zdot = z; };
  EXPECT_THROW(integrate_rk4(rhs, Eigen::Vector2d(1, 0), 0.0, 1.0, 0), std::invalid_argument);
}

}  // namespace
}  // namespace anguilla::model
