#pragma once
/// \file
/// Limits of the joint motion a gait may command, in the model's joint convention
/// (eel_parameters.h: the paper's phi1, phi2, phi4, phi5 for REEL II) and SI units: angles
/// [rad], velocities [rad/s], accelerations [rad/s^2]. runtime/config reads them from the
/// robot's YAML file; the control loop checks every setpoint against them and the gait
/// service rejects a gait that would leave them.
///
/// Example (REEL II's defaults):
///   JointLimits limits = JointLimits::uniform(4, 1.4, 2.5, 20.0);
///   if (auto v = limits.violation(joint, t, angle, velocity, accel)) throw ...;

#include <optional>
#include <string>
#include <vector>

namespace anguilla::model {

struct JointLimits {
  std::vector<double> min_angle;   ///< per joint [rad]
  std::vector<double> max_angle;   ///< per joint [rad]
  double max_velocity = 2.5;       ///< |u_j| [rad/s], every joint
  double max_acceleration = 20.0;  ///< |du_j/dt| [rad/s^2], every joint

  /// Every joint in [-max_angle, max_angle].
  static JointLimits uniform(int joints, double max_angle, double max_velocity,
                             double max_acceleration);
  int joints() const { return static_cast<int>(max_angle.size()); }
  /// Throws std::invalid_argument naming the field and value (sizes differ, min >= max,
  /// non-finite, a velocity or acceleration limit <= 0).
  void validate() const;
  /// A message naming the joint, the time, the quantity and its value if (angle, velocity,
  /// acceleration) of joint `joint` at time `t_s` is outside the limits; nullopt otherwise.
  std::optional<std::string> violation(int joint, double t_s, double angle, double velocity,
                                       double acceleration) const;
};

}  // namespace anguilla::model
