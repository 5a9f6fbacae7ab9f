#pragma once
/// \file
/// The reference gait of the integration tests and benchmarks: the forward travelling wave
///   psi_k(t) = (pi / 6) sin(omega t - (k - 1) pi / 2),   k = 1..4 (relative angles)
/// converted to the model's joint angles r (phi1, phi2, phi4, phi5).

#include <cmath>
#include <vector>

#include "runtime/model/eel_parameters.h"
#include "runtime/model/link_kinematics.h"

namespace anguilla::testing {

inline std::vector<double> travelling_wave_joint_angles(double t, double omega = 1.0) {
  const model::EelParameters params;
  std::vector<double> psi(4), r(4);
  for (int k = 0; k < 4; ++k) psi[k] = (M_PI / 6.0) * std::sin(omega * t - k * M_PI / 2.0);
  model::joint_angles_from_relative(params, psi.data(), r.data());
  return r;
}

}  // namespace anguilla::testing
