#include "drivers/sim/servo_axis.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::sim {

void ServoParameters::validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v))
      throw std::invalid_argument(fmt::format("servo parameters: {} = {} must be > 0", name, v));
  };
  positive(inertia, "inertia");
  positive(bandwidth_hz, "bandwidth_hz");
  positive(damping_ratio, "damping_ratio");
  positive(max_velocity, "max_velocity");
  positive(max_torque, "max_torque");
}

ServoAxis::ServoAxis(const ServoParameters& p, double initial_position)
    : p_(p), q_(initial_position) {
  p_.validate();
}

void ServoAxis::step(double dt, double q_target, double v_target) {
  if (stuck_) {
    v_ = 0.0;
    tau_ = 0.0;
    return;
  }
  const double w = 2.0 * M_PI * p_.bandwidth_hz;
  const double accel = w * w * (q_target - q_) + 2.0 * p_.damping_ratio * w * (v_target - v_);
  tau_ = std::clamp(p_.inertia * accel, -p_.max_torque, p_.max_torque);
  v_ = std::clamp(v_ + tau_ / p_.inertia * dt, -p_.max_velocity, p_.max_velocity);
  q_ += v_ * dt;
}

}  // namespace anguilla::sim
