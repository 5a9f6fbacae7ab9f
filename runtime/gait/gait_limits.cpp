#include "runtime/gait/gait_limits.h"


namespace anguilla::gait {

JointMotion joint_motion(const Gait& gait, const Eigen::VectorXd& r0, double t) {
  const int per = gait.basis.per_joint();
  JointMotion m{gait.shape(r0, t), gait.velocity(t), Eigen::VectorXd::Zero(gait.joints)};
  // The acceleration's basis row, the same for every joint (shape_limits.h, kind 2).
  const Eigen::VectorXd d = limit_gradient(gait.basis, 2, t);
  for (int j = 0; j < gait.joints; ++j) m.acceleration[j] = d.dot(gait.alpha.segment(j * per, per));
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
