#pragma once
/// \file
/// The reference gait of the CAN integration tests and benchmarks: REEL II's forward
/// travelling wave (runtime/gait/travelling_wave.h),
///   psi_k(t) = (pi / 6) sin(omega t - (k - 1) pi / 2),   k = 1..4 (relative angles),
/// as joint angles r (phi1, phi2, phi4, phi5) at time t.

#include <numbers>
#include <vector>

#include "runtime/gait/travelling_wave.h"

namespace anguilla::testing {

inline std::vector<double> travelling_wave_joint_angles(double t, double omega = 1.0) {
  // Built once per thread and frequency: loops call this every control period.
  thread_local double cached_omega = 0.0;
  thread_local gait::TravellingWave wave;
  if (omega != cached_omega) {
    wave = gait::travelling_wave(model::EelParameters{}, gait::Primitive::kForward, 1,
                                 2.0 * std::numbers::pi / omega);
    cached_omega = omega;
  }
  const Eigen::VectorXd r = wave.gait.shape(wave.shape0, t);
  return std::vector<double>(r.data(), r.data() + r.size());
}

}  // namespace anguilla::testing
