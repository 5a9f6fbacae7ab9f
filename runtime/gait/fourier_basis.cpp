#include "runtime/gait/fourier_basis.h"

#include <array>

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "runtime/gait/gait_ranges.h"

namespace anguilla::gait {

FourierBasis::FourierBasis(int harmonics, double period) : harmonics_(harmonics), period_(period) {
  check_basis(harmonics, period);
  omega_ = 2.0 * std::numbers::pi / period;
  scale_ = std::sqrt(2.0 / period);
}

void FourierBasis::values(double t, double* out) const {
  // sin(f x), cos(f x) by rotating (sin x, cos x) f - 1 times: one sin and one cos per call
  // (the flow tabulates 2F values per stage of every step, once); the rounding grows like f eps,
  // 1e-14 at F = 64.
  const double s1 = std::sin(omega_ * t), c1 = std::cos(omega_ * t);
  double s = s1, c = c1;
  for (int f = 1; f <= harmonics_; ++f) {
    out[f - 1] = scale_ * s;
    out[harmonics_ + f - 1] = scale_ * c;
    const double next_s = s * c1 + c * s1;
    c = c * c1 - s * s1;
    s = next_s;
  }
}

void FourierBasis::integrals(double t, double* out) const {
  for (int f = 1; f <= harmonics_; ++f) {
    const double fw = f * omega_;
    out[f - 1] = scale_ * (1.0 - std::cos(fw * t)) / fw;
    out[harmonics_ + f - 1] = scale_ * std::sin(fw * t) / fw;
  }
}

void FourierBasis::combine(const double* alpha, int joints, int per_joint, const double* phi,
                           double* out) {
  for (int j = 0; j < joints; ++j) {
    double sum = 0.0;
    for (int k = 0; k < per_joint; ++k) sum += alpha[j * per_joint + k] * phi[k];
    out[j] = sum;
  }
}

namespace {
model::JointVector combine_checked(const Eigen::VectorXd& alpha, int joints, int per_joint,
                                   const double* phi) {
  if (alpha.size() != joints * per_joint)
    throw std::invalid_argument(fmt::format("alpha has {} entries, expected {} joints x {}",
                                            alpha.size(), joints, per_joint));
  if (joints < 0 || joints > model::kMaxLinks - 1)
    throw std::invalid_argument(
        fmt::format("{} joints: a chain has at most {}", joints, model::kMaxLinks - 1));
  model::JointVector out(joints);
  FourierBasis::combine(alpha.data(), joints, per_joint, phi, out.data());
  return out;
}
}  // namespace

model::JointVector FourierBasis::velocity(const Eigen::VectorXd& alpha, int joints,
                                          double t) const {
  std::array<double, 2 * kMaxHarmonics> phi;
  values(t, phi.data());
  return combine_checked(alpha, joints, per_joint(), phi.data());
}

model::JointVector FourierBasis::displacement(const Eigen::VectorXd& alpha, int joints,
                                              double t) const {
  std::array<double, 2 * kMaxHarmonics> phi;
  integrals(t, phi.data());
  return combine_checked(alpha, joints, per_joint(), phi.data());
}

}  // namespace anguilla::gait
