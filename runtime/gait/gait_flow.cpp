#include "runtime/gait/gait_flow.h"

#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_ranges.h"
#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"

namespace anguilla::gait {

namespace {
constexpr int kHalfSteps[4] = {0, 1, 1, 2};  // 2 kRk4Nodes: stage s's row in the basis table
constexpr int kDeadlineEvery = 32;           // RK4 steps between two looks at the clock
}  // namespace

GaitFlow::GaitFlow(const model::EelParameters& params, const FourierBasis& basis, int periods,
                   int steps_per_period)
    : params_(params),
      basis_(basis),
      joints_(params.shape_dim()),
      periods_(periods),
      steps_(steps_per_period) {
  params_.validate();
  check_integration(basis_.period(), periods, steps_per_period);
  h_ = basis_.period() / steps_;
  basis_table_.resize((2 * steps_ + 1) * basis_.per_joint());
  for (int k = 0; k <= 2 * steps_; ++k)
    basis_.values(0.5 * h_ * k, basis_table_.data() + k * basis_.per_joint());
}

void GaitFlow::check_deadline(int step) const {
  if (deadline_ && step % kDeadlineEvery == 0 && std::chrono::steady_clock::now() >= *deadline_)
    throw TimeLimitReached("gait flow: the time limit passed during an evaluation");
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
  double u[3][model::kMaxLinks];
  for (int period = 0; period < periods_; ++period) {
    for (int step = 0; step < steps_; ++step) {
      check_deadline(step);
      for (int q = 0; q < 3; ++q) joint_velocity(alpha, 2 * step + q, u[q]);
      model::rk4_step_staged(
          [&](int stage, const Vec& zs, Vec& k) {
            model::state_derivative(params_, zs.data(), u[kHalfSteps[stage]], k.data());
          },
          h_, z);
    }
  }
  return Eigen::VectorXd(z);
}

void GaitFlow::end_state_and_jacobian(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                                      Eigen::VectorXd* end, Eigen::MatrixXd* jacobian) {
  using Vec = model::StateVector<double>;
  const int n = state_dim();
  const int na = alpha_dim();
  const int m = basis_.per_joint();
  if (alpha.size() != na || z0.size() != n)
    throw std::invalid_argument(fmt::format(
        "gait flow: alpha {} (expected {}), z0 {} (expected {})", alpha.size(), na, z0.size(), n));
  // The sensitivity dz/dalpha is kept in two parts. Rows of g and p (kG of them): sens_g,
  // dense. Shape rows: r_j depends only on joint j's own coefficients, so row j is stored
  // compactly as sens_r(j, 0..2F) (the block-diagonal of dr/dalpha). Each RK4 stage of z
  // (rk4_step_staged) carries the stage's sensitivity dK = F_z dz_s + F_u du_s/dalpha.
  constexpr int kG = model::state_index::kR;
  const int s = joints_;
  Vec z = z0;
  static_assert(kG == 6);
  sens_g_.setZero(kG, na);
  sens_r_.setZero(s, m);
  for (auto& d : dk_g_) d.resize(kG, na);
  double u[3][model::kMaxLinks];
  for (int period = 0; period < periods_; ++period) {
    for (int step = 0; step < steps_; ++step) {
      check_deadline(step);
      for (int q = 0; q < 3; ++q) joint_velocity(alpha, 2 * step + q, u[q]);
      model::rk4_step_staged(
          [&](int stage, const Vec& zs, Vec& k) {
            const double c = model::kRk4Nodes[stage] * h_;
            const int half = 2 * step + kHalfSteps[stage];
            const Eigen::Map<const Eigen::RowVectorXd> phi(basis_at(half), m);
            if (stage == 0) {
              stage_g_ = sens_g_;
              stage_r_ = sens_r_;
            } else {
              stage_g_ = sens_g_ + c * dk_g_[stage - 1];
              // The previous stage's dr/dalpha rate is its basis row, for every joint.
              const Eigen::Map<const Eigen::RowVectorXd> phi_prev(
                  basis_at(2 * step + kHalfSteps[stage - 1]), m);
              stage_r_ = sens_r_ + c * Eigen::MatrixXd::Ones(s, 1) * phi_prev;
            }
            model::state_derivative_and_jacobians(params_, zs.data(), u[kHalfSteps[stage]],
                                                  k.data(), &jz_, &ju_);
            // dK_g = F_z dz + F_u du/dalpha. Columns x, y of F_z are zero; columns theta, p
            // meet the dense part, each shape column j meets only joint j's block.
            const Eigen::Matrix<double, kG, kG - 2> f_theta_p = jz_.block<kG, kG - 2>(0, 2);
            dk_g_[stage].noalias() = f_theta_p.lazyProduct(stage_g_.middleRows<kG - 2>(2));
            for (int j = 0; j < s; ++j) {
              const Eigen::Matrix<double, kG, 1> f_r = jz_.col(kG + j).head<kG>();
              const Eigen::Matrix<double, kG, 1> f_u = ju_.col(j).head<kG>();
              dk_g_[stage].middleCols(j * m, m).noalias() += f_r * stage_r_.row(j) + f_u * phi;
            }
          },
          h_, z);
      const double* w = model::kRk4Weights;
      sens_g_ += h_ * (w[0] * dk_g_[0] + w[1] * dk_g_[1] + w[2] * dk_g_[2] + w[3] * dk_g_[3]);
      const Eigen::Map<const Eigen::RowVectorXd> p0(basis_at(2 * step), m);
      const Eigen::Map<const Eigen::RowVectorXd> p1(basis_at(2 * step + 1), m);
      const Eigen::Map<const Eigen::RowVectorXd> p2(basis_at(2 * step + 2), m);
      sens_r_.rowwise() += h_ * (w[0] * p0 + (w[1] + w[2]) * p1 + w[3] * p2);
    }
  }
  *end = Eigen::VectorXd(z);
  jacobian->setZero(n, na);
  jacobian->topRows(kG) = sens_g_;
  for (int j = 0; j < s; ++j) jacobian->block(kG + j, j * m, 1, m) = sens_r_.row(j);
}

}  // namespace anguilla::gait
