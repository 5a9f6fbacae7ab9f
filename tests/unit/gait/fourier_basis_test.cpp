#include "runtime/gait/fourier_basis.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace anguilla::gait {
namespace {

// Trapezoid rule on a uniform grid over one period: exact for trigonometric polynomials of
// degree below the number of points.
template <typename F>
double integrate_period(double period, F&& f, int points = 512) {
  double sum = 0.0;
  for (int k = 0; k < points; ++k) sum += f(period * k / points);
  return sum * period / points;
}

TEST(FourierBasis, IsOrthonormalOnePeriodForAnyPeriod) {
  for (double period : {2.0 * std::numbers::pi, 1.3}) {
    const FourierBasis basis(4, period);
    const int m = basis.per_joint();
    for (int a = 0; a < m; ++a)
      for (int b = 0; b < m; ++b) {
        const double ip = integrate_period(period, [&](double t) {
          std::vector<double> v(m);
          basis.values(t, v.data());
          return v[a] * v[b];
        });
        EXPECT_NEAR(ip, a == b ? 1.0 : 0.0, 1e-12) << a << "," << b << " T=" << period;
      }
  }
}

TEST(FourierBasis, PapersBasisAtTwoPi) {
  const FourierBasis basis(5, 2.0 * std::numbers::pi);
  std::vector<double> v(10);
  basis.values(0.7, v.data());
  EXPECT_NEAR(v[2], std::sin(3 * 0.7) / std::sqrt(std::numbers::pi), 1e-15);
  EXPECT_NEAR(v[5 + 4], std::cos(5 * 0.7) / std::sqrt(std::numbers::pi), 1e-15);
}

TEST(FourierBasis, CostIsTheSquaredNormOfAlpha) {
  const FourierBasis basis(3, 2.5);
  Eigen::VectorXd alpha(4 * 6);
  for (int k = 0; k < alpha.size(); ++k) alpha[k] = std::sin(1.0 + 2.3 * k);
  const double energy =
      integrate_period(2.5, [&](double t) { return basis.velocity(alpha, 4, t).squaredNorm(); });
  EXPECT_NEAR(energy, alpha.squaredNorm(), 1e-12);
}

TEST(FourierBasis, DisplacementIsTheIntegralOfVelocityAndReturns) {
  const FourierBasis basis(3, 2.0);
  Eigen::VectorXd alpha(2 * 6);
  for (int k = 0; k < alpha.size(); ++k) alpha[k] = 0.3 * k - 1.0;
  const double t = 0.77, h = 1e-5;
  const Eigen::VectorXd numeric =
      (basis.displacement(alpha, 2, t + h) - basis.displacement(alpha, 2, t - h)) / (2 * h);
  EXPECT_LT((numeric - basis.velocity(alpha, 2, t)).norm(), 1e-8);
  EXPECT_LT(basis.displacement(alpha, 2, 2.0).norm(), 1e-13);
  EXPECT_GT(basis.displacement(alpha, 2, 1.0).norm(), 0.1);
}

TEST(FourierBasis, RejectsBadSizes) {
  EXPECT_THROW(FourierBasis(0, 1.0), std::invalid_argument);
  EXPECT_THROW(FourierBasis(2, -1.0), std::invalid_argument);
  EXPECT_THROW(FourierBasis(2, std::nan("")), std::invalid_argument);
  const FourierBasis basis(2, 1.0);
  EXPECT_THROW(basis.velocity(Eigen::VectorXd::Zero(5), 2, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace anguilla::gait
