#include "runtime/gait/fourier_basis.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

namespace anguilla::gait {

FourierBasis::FourierBasis(int harmonics, double period) : harmonics_(harmonics), period_(period) {
  if (harmonics < 1 || harmonics > 64)
    throw std::invalid_argument(fmt::format("harmonics = {}: must be in 1..64", harmonics));
  if (!std::isfinite(period) || period <= 0.0)
    throw std::invalid_argument(fmt::format("period = {}: must be finite and > 0", period));
  omega_ = 2.0 * std::numbers::pi / period;
  scale_ = std::sqrt(2.0 / period);
}

void FourierBasis::values(double t, double* out) const {
  for (int f = 1; f <= harmonics_; ++f) {
    out[f - 1] = scale_ * std::sin(f * omega_ * t);
    out[harmonics_ + f - 1] = scale_ * std::cos(f * omega_ * t);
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
Eigen::VectorXd combine_checked(const Eigen::VectorXd& alpha, int joints, int per_joint,
                                const std::vector<double>& phi) {
  if (alpha.size() != joints * per_joint)
    throw std::invalid_argument(fmt::format("alpha has {} entries, expected {} joints x {}",
                                            alpha.size(), joints, per_joint));
  Eigen::VectorXd out(joints);
  FourierBasis::combine(alpha.data(), joints, per_joint, phi.data(), out.data());
  return out;
}
}  // namespace

Eigen::VectorXd FourierBasis::velocity(const Eigen::VectorXd& alpha, int joints, double t) const {
  std::vector<double> phi(per_joint());
  values(t, phi.data());
  return combine_checked(alpha, joints, per_joint(), phi);
}

Eigen::VectorXd FourierBasis::displacement(const Eigen::VectorXd& alpha, int joints,
                                           double t) const {
  std::vector<double> phi(per_joint());
  integrals(t, phi.data());
  return combine_checked(alpha, joints, per_joint(), phi);
}

}  // namespace anguilla::gait
