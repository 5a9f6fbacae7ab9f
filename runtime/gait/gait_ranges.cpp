#include "runtime/gait/gait_ranges.h"

#include <cmath>

#include <fmt/format.h>

#include "runtime/model/field_error.h"

namespace anguilla::gait {

using model::check_range;
using model::compact;
using model::FieldError;

void check_basis(int harmonics, double period) {
  check_range("harmonics", harmonics, kMinHarmonics, kMaxHarmonics);
  check_range("period", period, kMinPeriod, kMaxPeriod);
}

void check_integration(double period, int periods, int steps_per_period,
                       model::Integrator integrator) {
  check_range("periods", periods, kMinPeriods, kMaxPeriods);
  check_range("steps_per_period", steps_per_period, kMinStepsPerPeriod, kMaxStepsPerPeriod);
  const double step = period / steps_per_period;
  const double max_step = model::butcher_tableau(integrator).max_step;
  // A hair of slack: a step count at exactly the limit rounds to max_step.
  if (!(step <= max_step * (1.0 + 1e-9)))
    throw FieldError(
        "steps_per_period",
        fmt::format("`steps_per_period` = {} at `period` = {} is a step of {:.4g}, above {}'s "
                    "largest {:.4g} (the drag makes larger steps unstable): use at least {} "
                    "steps",
                    steps_per_period, period, step, model::to_string(integrator), max_step,
                    static_cast<long>(std::ceil(period / max_step - 1e-9))));
  const long total = static_cast<long>(periods) * steps_per_period;
  if (total > kMaxTotalSteps)
    throw FieldError("periods",
                     fmt::format("`periods` = {} x `steps_per_period` = {} is {} steps, more "
                                 "than {} for one simulation: fewer periods, fewer steps or a "
                                 "shorter period",
                                 periods, steps_per_period, total, compact(kMaxTotalSteps)));
}

void check_alpha(const Eigen::VectorXd& alpha, const std::string& field) {
  for (int k = 0; k < alpha.size(); ++k)
    check_range(field, alpha[k], -kMaxAlpha, kMaxAlpha, fmt::format("`{}`[{}]", field, k));
}

void check_state(const std::string& field, const Eigen::VectorXd& z,
                 const model::EelParameters& params) {
  namespace si = model::state_index;
  const int n = params.state_dim();
  if (z.size() != n)
    throw FieldError(field, fmt::format("`{}` has {} entries, expected {} (x, y, theta, px, py, "
                                        "ptheta and {} joint angles)",
                                        field, z.size(), n, params.shape_dim()));
  for (int i = 0; i < n; ++i) {
    const double limit = i < si::kTheta    ? kMaxPosition
                         : i == si::kTheta ? kMaxHeading
                         : i < si::kR      ? kMaxMomentum
                                           : kMaxJointAngle;
    check_range(field, z[i], -limit, limit, fmt::format("`{}`[{}]", field, i));
  }
}

}  // namespace anguilla::gait
