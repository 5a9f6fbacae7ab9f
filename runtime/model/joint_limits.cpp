#include "runtime/model/joint_limits.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::model {

JointLimits JointLimits::uniform(int joints, double max_angle, double max_velocity,
                                 double max_acceleration) {
  JointLimits l;
  l.min_angle.assign(static_cast<std::size_t>(joints), -max_angle);
  l.max_angle.assign(static_cast<std::size_t>(joints), max_angle);
  l.max_velocity = max_velocity;
  l.max_acceleration = max_acceleration;
  return l;
}

void JointLimits::validate() const {
  if (min_angle.size() != max_angle.size())
    throw std::invalid_argument(fmt::format("joint limits: {} minimum angles but {} maximum angles",
                                            min_angle.size(), max_angle.size()));
  for (std::size_t j = 0; j < max_angle.size(); ++j) {
    if (!std::isfinite(min_angle[j]) || !std::isfinite(max_angle[j]) ||
        min_angle[j] >= max_angle[j])
      throw std::invalid_argument(
          fmt::format("joint limits: joint {} angle range [{:g}, {:g}] rad is not an interval",
                      j + 1, min_angle[j], max_angle[j]));
  }
  if (!std::isfinite(max_velocity) || max_velocity <= 0.0)
    throw std::invalid_argument(
        fmt::format("joint limits: max_velocity = {:g} rad/s must be > 0", max_velocity));
  if (!std::isfinite(max_acceleration) || max_acceleration <= 0.0)
    throw std::invalid_argument(
        fmt::format("joint limits: max_acceleration = {:g} rad/s^2 must be > 0", max_acceleration));
}

std::optional<std::string> JointLimits::violation(int joint, double t_s, double angle,
                                                  double velocity, double acceleration) const {
  const auto j = static_cast<std::size_t>(joint);
  if (!std::isfinite(angle) || angle < min_angle.at(j) || angle > max_angle.at(j))
    return fmt::format("joint {} angle {:.4f} rad at t = {:.3f} s is outside [{:g}, {:g}]",
                       joint + 1, angle, t_s, min_angle[j], max_angle[j]);
  if (!std::isfinite(velocity) || std::abs(velocity) > max_velocity)
    return fmt::format("joint {} velocity {:.4f} rad/s at t = {:.3f} s exceeds {:g}", joint + 1,
                       velocity, t_s, max_velocity);
  if (!std::isfinite(acceleration) || std::abs(acceleration) > max_acceleration)
    return fmt::format("joint {} acceleration {:.4f} rad/s^2 at t = {:.3f} s exceeds {:g}",
                       joint + 1, acceleration, t_s, max_acceleration);
  return std::nullopt;
}

}  // namespace anguilla::model
