#pragma once
/// \file
/// Angle helpers shared by the solver, the estimator and the simulated tracker.
///
/// Headings in the state z are continuous (an eel that turns twice has theta = 4 pi); a
/// difference of headings, or a heading as a camera reports it, is wrapped to (-pi, pi].
///
/// Example:
///   double e = wrap_angle(theta_fix - theta_est);   // in (-pi, pi]

#include <cmath>
#include <numbers>

namespace anguilla::model {

/// `a` [rad] wrapped to (-pi, pi]: the representative of a + 2 pi k in that interval.
inline double wrap_angle(double a) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  a = std::fmod(a, kTwoPi);
  if (a <= -std::numbers::pi) a += kTwoPi;
  if (a > std::numbers::pi) a -= kTwoPi;
  return a;
}

}  // namespace anguilla::model
