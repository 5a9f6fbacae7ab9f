#include "runtime/gait/gait_limits.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace anguilla::gait {

JointMotion joint_motion(const Gait& gait, const Eigen::VectorXd& r0, double t) {
  const FourierBasis& b = gait.basis;
  const int per = b.per_joint(), nf = b.harmonics();
  const double w = 2.0 * std::numbers::pi / b.period();
  const double c = std::sqrt(2.0 / b.period());
  JointMotion m{gait.shape(r0, t), gait.velocity(t), Eigen::VectorXd::Zero(gait.joints)};
  for (int j = 0; j < gait.joints; ++j) {
    double acc = 0.0;
    for (int f = 1; f <= nf; ++f) {
      const double fw = f * w;
      acc += gait.alpha[j * per + f - 1] * c * fw * std::cos(fw * t) -
             gait.alpha[j * per + nf + f - 1] * c * fw * std::sin(fw * t);
    }
    m.acceleration[j] = acc;
  }
  return m;
}

std::optional<std::string> gait_limit_violation(const Gait& gait, const Eigen::VectorXd& r0,
                                                const model::JointLimits& limits,
                                                const model::Units& units, int samples) {
  if (samples <= 0) samples = 64 * gait.basis.harmonics();
  const double period = gait.basis.period();
  const double rate = 1.0 / units.seconds_per_unit;  // model rate -> SI rate
  for (int k = 0; k < samples; ++k) {
    const double t = period * k / samples;
    const JointMotion m = joint_motion(gait, r0, t);
    for (int j = 0; j < gait.joints; ++j) {
      if (auto why = limits.violation(j, units.time_to_si(t), m.angle[j], m.velocity[j] * rate,
                                      m.acceleration[j] * rate * rate))
        return why;
    }
  }
  return std::nullopt;
}

ShapeLimits shape_limits_from(const model::JointLimits& limits, const model::Units& units) {
  ShapeLimits s;
  s.min_angle = Eigen::Map<const Eigen::VectorXd>(limits.min_angle.data(), limits.joints());
  s.max_angle = Eigen::Map<const Eigen::VectorXd>(limits.max_angle.data(), limits.joints());
  s.max_velocity = limits.max_velocity * units.seconds_per_unit;
  s.max_acceleration = limits.max_acceleration * units.seconds_per_unit * units.seconds_per_unit;
  return s;
}

}  // namespace anguilla::gait
