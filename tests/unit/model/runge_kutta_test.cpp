#include "runtime/model/runge_kutta.h"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Core>

#include "runtime/model/field_error.h"

namespace anguilla::model {
namespace {

using Vec = Eigen::Matrix<double, 2, 1>;

// y'' = -y (a rotation), exact solution known: the global error of a method of order p falls
// 2^p-fold when the step halves.
double rotation_error(const ButcherTableau& m, int steps) {
  const double t1 = 2.0;
  const double h = t1 / steps;
  Vec z(1.0, 0.0);
  std::array<Vec, kMaxRkStages> k;
  Vec stage;
  for (int s = 0; s < steps; ++s)
    explicit_rk_step(
        m, [](int, const Vec& y, Vec& dy) { dy = Vec(y[1], -y[0]); }, h, z, k, stage);
  return (z - Vec(std::cos(t1), -std::sin(t1))).norm();
}

TEST(RungeKutta, EachTableauHasItsOrder) {
  for (Integrator i : {Integrator::kRk4, Integrator::kRk6, Integrator::kRk8}) {
    const ButcherTableau& m = butcher_tableau(i);
    const int steps = i == Integrator::kRk8 ? 4 : 8;  // away from rounding
    const double ratio = rotation_error(m, steps) / rotation_error(m, 2 * steps);
    EXPECT_NEAR(std::log2(ratio), m.order, 0.35) << to_string(i);
  }
}

TEST(RungeKutta, TableauxAreConsistent) {
  for (Integrator i : {Integrator::kRk4, Integrator::kRk6, Integrator::kRk8}) {
    const ButcherTableau& m = butcher_tableau(i);
    double b = 0.0;
    for (int s = 0; s < m.stages; ++s) {
      b += m.b[s];
      double row = 0.0;
      for (int j = 0; j < s; ++j) row += m.a[s][j];
      EXPECT_NEAR(row, m.c[s], 1e-14) << to_string(i) << " stage " << s;  // c_i = sum_j a_ij
      for (int j = s; j < kMaxRkStages; ++j) EXPECT_EQ(m.a[s][j], 0.0);   // explicit
    }
    EXPECT_NEAR(b, 1.0, 1e-14) << to_string(i);
  }
}

TEST(RungeKutta, NamesRoundTripAndBadNamesAreRefused) {
  for (Integrator i : {Integrator::kRk4, Integrator::kRk6, Integrator::kRk8})
    EXPECT_EQ(integrator_from_string(to_string(i)), i);
  try {
    integrator_from_string("euler");
    FAIL();
  } catch (const FieldError& e) {
    EXPECT_EQ(e.field(), "integrator");
    EXPECT_NE(std::string(e.what()).find("euler"), std::string::npos);
  }
}

}  // namespace
}  // namespace anguilla::model
