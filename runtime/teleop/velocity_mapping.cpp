#include "runtime/teleop/velocity_mapping.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::teleop {

Velocity DriveLimits::max_velocity() const {
  const double k = reach_fraction / period_s;
  return {k * reach.forward, k * reach.sideways, k * reach.turn};
}

MappedCommand to_drive_command(const Velocity& v, const DriveLimits& limits) {
  for (const auto& [name, x] : {std::pair{"forward", v.forward}, std::pair{"left", v.left},
                                std::pair{"yaw_rate", v.yaw_rate}})
    if (!std::isfinite(x))
      throw std::invalid_argument(fmt::format("velocity {} = {} is not finite", name, x));
  const double T = limits.period_s;
  control::DriveCommand d{v.forward * T, -v.left * T, v.yaw_rate * T};
  const double f = limits.reach_fraction;
  const double n = std::abs(d.forward) / (f * limits.reach.forward) +
                   std::abs(d.sideways) / (f * limits.reach.sideways) +
                   std::abs(d.turn) / (f * limits.reach.turn);
  MappedCommand m;
  if (n > 1.0) {
    d.forward /= n;
    d.sideways /= n;
    d.turn /= n;
    m.clamped = true;
  }
  m.drive = d;
  m.velocity = {d.forward / T, -d.sideways / T, d.turn / T};
  return m;
}

}  // namespace anguilla::teleop
