#include "runtime/gait/gait_flow.h"

#include <algorithm>
#include <array>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"

namespace anguilla::gait {

GaitFlow::GaitFlow(const model::EelParameters& params, const FourierBasis& basis, int periods,
                   int steps_per_period)
    : params_(params),
      basis_(basis),
      joints_(params.shape_dim()),
      periods_(periods),
      steps_(steps_per_period) {
  params_.validate();
  if (periods < 1) throw std::invalid_argument(fmt::format("periods = {} must be >= 1", periods));
  if (steps_per_period < 8)
    throw std::invalid_argument(
        fmt::format("steps_per_period = {} must be >= 8", steps_per_period));
  h_ = basis_.period() / steps_;
  basis_table_.resize((2 * steps_ + 1) * basis_.per_joint());
  for (int k = 0; k <= 2 * steps_; ++k)
    basis_.values(0.5 * h_ * k, basis_table_.data() + k * basis_.per_joint());
}

void GaitFlow::joint_velocity(const Eigen::VectorXd& alpha, int half_step, double* u) const {
  FourierBasis::combine(alpha.data(), joints_, basis_.per_joint(), basis_at(half_step), u);
}

Eigen::VectorXd GaitFlow::end_state(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0) const {
  using Vec = model::StateVector<double>;
  const int n = state_dim();
  if (alpha.size() != alpha_dim() || z0.size() != n)
    throw std::invalid_argument(
        fmt::format("gait flow: alpha {} (expected {}), z0 {} (expected {})", alpha.size(),
                    alpha_dim(), z0.size(), n));
  Vec z = z0;
  Vec k[4], tmp(n);
  for (auto& v : k) v.resize(n);
  double u[3][model::kMaxLinks];
  for (int period = 0; period < periods_; ++period) {
    for (int step = 0; step < steps_; ++step) {
      joint_velocity(alpha, 2 * step, u[0]);
      joint_velocity(alpha, 2 * step + 1, u[1]);
      joint_velocity(alpha, 2 * step + 2, u[2]);
      model::state_derivative(params_, z.data(), u[0], k[0].data());
      tmp = z + 0.5 * h_ * k[0];
      model::state_derivative(params_, tmp.data(), u[1], k[1].data());
      tmp = z + 0.5 * h_ * k[1];
      model::state_derivative(params_, tmp.data(), u[1], k[2].data());
      tmp = z + h_ * k[2];
      model::state_derivative(params_, tmp.data(), u[2], k[3].data());
      z += (h_ / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
    }
  }
  return Eigen::VectorXd(z);
}

void GaitFlow::end_state_and_jacobian(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                                      Eigen::VectorXd* end, Eigen::MatrixXd* jacobian) {
  const int n = state_dim();
  const int na = alpha_dim();
  const int m = basis_.per_joint();
  if (alpha.size() != na || z0.size() != n)
    throw std::invalid_argument(fmt::format(
        "gait flow: alpha {} (expected {}), z0 {} (expected {})", alpha.size(), na, z0.size(), n));
  // The sensitivity dz/dalpha is kept in two parts. Rows of g and p (kG of them): sens_g,
  // dense. Shape rows: r_j depends only on joint j's own coefficients, so row j is stored
  // compactly as sens_r(j, 0..2F) (the block-diagonal of dr/dalpha).
  constexpr int kG = model::state_index::kR;
  const int s = joints_;
  Eigen::VectorXd z = z0, zs(n), k[4];
  for (auto& v : k) v.resize(n);
  static_assert(kG == 6);
  sens_g_.setZero(kG, na);
  sens_r_.setZero(s, m);
  for (auto& d : dk_g_) d.resize(kG, na);
  double u[3][model::kMaxLinks];
  static constexpr double kStageShift[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr int kStageHalfStep[4] = {0, 1, 1, 2};
  for (int period = 0; period < periods_; ++period) {
    for (int step = 0; step < steps_; ++step) {
      for (int q = 0; q < 3; ++q) joint_velocity(alpha, 2 * step + q, u[q]);
      for (int stage = 0; stage < 4; ++stage) {
        const double c = kStageShift[stage] * h_;
        const int half = 2 * step + kStageHalfStep[stage];
        const Eigen::Map<const Eigen::RowVectorXd> phi(basis_at(half), m);
        if (stage == 0) {
          zs = z;
          stage_g_ = sens_g_;
          stage_r_ = sens_r_;
        } else {
          zs = z + c * k[stage - 1];
          stage_g_ = sens_g_ + c * dk_g_[stage - 1];
          // The previous stage's dr/dalpha rate is its basis row, for every joint.
          const Eigen::Map<const Eigen::RowVectorXd> phi_prev(
              basis_at(2 * step + kStageHalfStep[stage - 1]), m);
          stage_r_ = sens_r_ + c * Eigen::MatrixXd::Ones(s, 1) * phi_prev;
        }
        model::state_derivative_and_jacobians(params_, zs.data(), u[kStageHalfStep[stage]],
                                              k[stage].data(), &jz_, &ju_);
        // dK_g = F_z dz + F_u du/dalpha. Columns x, y of F_z are zero; columns theta, p meet
        // the dense part, each shape column j meets only joint j's block.
        const Eigen::Matrix<double, kG, kG - 2> f_theta_p = jz_.block<kG, kG - 2>(0, 2);
        dk_g_[stage].noalias() = f_theta_p.lazyProduct(stage_g_.middleRows<kG - 2>(2));
        for (int j = 0; j < s; ++j) {
          const Eigen::Matrix<double, kG, 1> f_r = jz_.col(kG + j).head<kG>();
          const Eigen::Matrix<double, kG, 1> f_u = ju_.col(j).head<kG>();
          dk_g_[stage].middleCols(j * m, m).noalias() += f_r * stage_r_.row(j) + f_u * phi;
        }
      }
      z += (h_ / 6.0) * (k[0] + 2.0 * k[1] + 2.0 * k[2] + k[3]);
      sens_g_ += (h_ / 6.0) * (dk_g_[0] + 2.0 * dk_g_[1] + 2.0 * dk_g_[2] + dk_g_[3]);
      const Eigen::Map<const Eigen::RowVectorXd> p0(basis_at(2 * step), m);
      const Eigen::Map<const Eigen::RowVectorXd> p1(basis_at(2 * step + 1), m);
      const Eigen::Map<const Eigen::RowVectorXd> p2(basis_at(2 * step + 2), m);
      sens_r_.rowwise() += (h_ / 6.0) * (p0 + 4.0 * p1 + p2);
    }
  }
  *end = z;
  jacobian->setZero(n, na);
  jacobian->topRows(kG) = sens_g_;
  for (int j = 0; j < s; ++j) jacobian->block(kG + j, j * m, 1, m) = sens_r_.row(j);
}

}  // namespace anguilla::gait
