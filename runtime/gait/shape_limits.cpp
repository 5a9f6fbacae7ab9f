#include "runtime/gait/shape_limits.h"

#include <cmath>
#include <numbers>

namespace anguilla::gait {

Eigen::VectorXd limit_gradient(const FourierBasis& basis, int kind, double t) {
  const int nf = basis.harmonics();
  Eigen::VectorXd g(basis.per_joint());
  switch (kind) {
    case 0:
      basis.integrals(t, g.data());
      break;
    case 1:
      basis.values(t, g.data());
      break;
    default: {
      const double w = 2.0 * std::numbers::pi / basis.period();
      const double c = std::sqrt(2.0 / basis.period());
      for (int f = 1; f <= nf; ++f) {
        g[f - 1] = c * f * w * std::cos(f * w * t);
        g[nf + f - 1] = -c * f * w * std::sin(f * w * t);
      }
    }
  }
  return g;
}

std::vector<LimitRow> limit_rows(const FourierBasis& basis, const Eigen::VectorXd& r0,
                                 const ShapeLimits& limits) {
  std::vector<LimitRow> rows;
  if (limits.empty()) return rows;
  const int nf = basis.harmonics();
  const int joints = static_cast<int>(r0.size());
  const int samples = limits.samples_per_harmonic * nf;
  const double period = basis.period();
  const double v_max = limits.max_velocity * 0.99, a_max = limits.max_acceleration * 0.99;
  for (int k = 0; k < samples; ++k) {
    const double t = limit_sample_time(period, k, samples);
    const Eigen::VectorXd integral = limit_gradient(basis, 0, t);
    const Eigen::VectorXd value = limit_gradient(basis, 1, t);
    const Eigen::VectorXd derivative = limit_gradient(basis, 2, t);
    for (int j = 0; j < joints; ++j) {
      rows.push_back({j, integral, r0[j], limits.min_angle[j] + limits.margin,
                      limits.max_angle[j] - limits.margin, limits.margin, 0, k});
      if (std::isfinite(v_max))
        rows.push_back({j, value, 0.0, -v_max, v_max, limits.max_velocity - v_max, 1, k});
      if (std::isfinite(a_max))
        rows.push_back({j, derivative, 0.0, -a_max, a_max, limits.max_acceleration - a_max, 2, k});
    }
  }
  return rows;
}

}  // namespace anguilla::gait
