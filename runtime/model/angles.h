#pragma once
/// \file
/// Angle helpers shared by the solver, the estimator and the simulated tracker.
///
/// Headings in the state z are continuous (an eel that turns twice has theta = 4 pi); a
/// difference of headings, or a heading as a camera reports it, is wrapped to (-pi, pi].
///
/// Example:
///   double e = wrap_angle(theta_fix - theta_est);   // in (-pi, pi]
///   double s, c; sin_cos(theta, &s, &c);            // one call for both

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

/// sin x and cos x. Generic scalars (ceres::Jet) take the two functions; doubles one
/// sincos call, which the compiler does not make of sin and cos by itself (they may set
/// errno): the model's link trigonometry was a quarter of a solve's time.
template <typename T>
void sin_cos(const T& x, T* s, T* c) {
  using std::cos;
  using std::sin;
  *s = sin(x);
  *c = cos(x);
}
inline void sin_cos(double x, double* s, double* c) { __builtin_sincos(x, s, c); }

}  // namespace anguilla::model
