#include "runtime/gait/shape_limits.h"

#include <cmath>
#include <numbers>

namespace anguilla::gait {

std::vector<LimitRow> limit_rows(const FourierBasis& basis, const Eigen::VectorXd& r0,
                                 const ShapeLimits& limits) {
  std::vector<LimitRow> rows;
  if (limits.empty()) return rows;
  const int nf = basis.harmonics(), per = basis.per_joint();
  const int joints = static_cast<int>(r0.size());
  const int samples = limits.samples_per_harmonic * nf;
  const double period = basis.period();
  const double w = 2.0 * std::numbers::pi / period;
  const double c = std::sqrt(2.0 / period);
  Eigen::VectorXd integral(per), value(per), derivative(per);
  const double v_max = limits.max_velocity * 0.99, a_max = limits.max_acceleration * 0.99;
  for (int k = 0; k < samples; ++k) {
    const double t = period * (k + 0.5) / samples;
    basis.integrals(t, integral.data());
    basis.values(t, value.data());
    for (int f = 1; f <= nf; ++f) {
      derivative[f - 1] = c * f * w * std::cos(f * w * t);
      derivative[nf + f - 1] = -c * f * w * std::sin(f * w * t);
    }
    for (int j = 0; j < joints; ++j) {
      rows.push_back({j, integral, r0[j], limits.min_angle[j] + limits.margin,
                      limits.max_angle[j] - limits.margin, limits.margin});
      if (std::isfinite(v_max))
        rows.push_back({j, value, 0.0, -v_max, v_max, limits.max_velocity - v_max});
      if (std::isfinite(a_max))
        rows.push_back({j, derivative, 0.0, -a_max, a_max, limits.max_acceleration - a_max});
    }
  }
  return rows;
}

}  // namespace anguilla::gait
