#include "runtime/gait/gait_flow.h"

#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_ranges.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"

namespace anguilla::gait {

namespace {
constexpr int kDeadlineEvery = 8;  // steps between two looks at the clock
}  // namespace

GaitFlow::GaitFlow(const model::EelParameters& params, const FourierBasis& basis, int periods,
                   int steps_per_period, model::Integrator integrator)
    : params_(params),
      basis_(basis),
      method_(model::butcher_tableau(integrator)),
      joints_(params.shape_dim()),
      periods_(periods),
      steps_(steps_per_period) {
  params_.validate();
  check_integration(basis_.period(), periods, steps_per_period, integrator);
  h_ = basis_.period() / steps_;
  const int m = basis_.per_joint();
  basis_table_.resize(static_cast<std::size_t>(steps_) * method_.stages * m);
  for (int k = 0; k < steps_; ++k)
    for (int i = 0; i < method_.stages; ++i)
      basis_.values((k + method_.c[i]) * h_, basis_table_.data() + (k * method_.stages + i) * m);
}

void GaitFlow::check_deadline(int step) const {
  if (deadline_ && step % kDeadlineEvery == 0 && std::chrono::steady_clock::now() >= *deadline_)
    throw TimeLimitReached("gait flow: the time limit passed during an evaluation");
}

void GaitFlow::check_sizes(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0) const {
  if (alpha.size() != alpha_dim() || z0.size() != state_dim())
    throw std::invalid_argument(
        fmt::format("gait flow: alpha {} (expected {}), z0 {} (expected {})", alpha.size(),
                    alpha_dim(), z0.size(), state_dim()));
}

Eigen::VectorXd GaitFlow::end_state(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0) const {
  check_sizes(alpha, z0);
  end_states_.add();
  const int m = basis_.per_joint();
  Vec z = z0;
  std::array<Vec, model::kMaxRkStages> k;
  for (int i = 0; i < method_.stages; ++i) k[i].resize(z.size());
  Vec stage(z.size());
  double u[model::kMaxLinks];
  for (int period = 0; period < periods_; ++period) {
    for (int step = 0; step < steps_; ++step) {
      check_deadline(step);
      model::explicit_rk_step(
          method_,
          [&](int i, const Vec& zs, Vec& ki) {
            FourierBasis::combine(alpha.data(), joints_, m, basis_at(step, i), u);
            model::state_derivative(params_, zs.data(), u, ki.data());
          },
          h_, z, k, stage);
    }
  }
  return Eigen::VectorXd(z);
}

void GaitFlow::end_state_and_jacobian(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                                      Eigen::VectorXd* end, Eigen::MatrixXd* jacobian) {
  check_sizes(alpha, z0);
  jacobians_.add();
  const int n = state_dim();
  const int na = alpha_dim();
  const int m = basis_.per_joint();
  const int stages = method_.stages;
  // The sensitivity dz/dalpha is kept in two parts. Rows of g and p (kG of them): sens_g,
  // dense. Shape rows: r_j depends only on joint j's own coefficients, through the same basis
  // for every joint, so dr_j / dalpha_(j, .) is one row sens_r (m entries) shared by all joints
  // (the block-diagonal of dr/dalpha), and so is each stage's. Each stage of z
  // (explicit_rk_step) carries the stage's sensitivity dK = F_z dz_s + F_u du_s/dalpha.
  constexpr int kG = model::state_index::kR;
  static_assert(kG == 6);
  const int s = joints_;
  Vec z = z0;
  std::array<Vec, model::kMaxRkStages> k;
  for (int i = 0; i < stages; ++i) k[i].resize(n);
  Vec stage(n);
  sens_g_.setZero(kG, na);
  stage_g_.resize(kG, na);
  for (int i = 0; i < stages; ++i) dk_g_[i].resize(kG, na);
  sens_r_.setZero(m);
  stage_r_.resize(m);
  double u[model::kMaxLinks];
  const auto& a = method_.a;
  const auto& b = method_.b;
  for (int period = 0; period < periods_; ++period) {
    for (int step = 0; step < steps_; ++step) {
      check_deadline(step);
      model::explicit_rk_step(
          method_,
          [&](int i, const Vec& zs, Vec& ki) {
            stage_g_ = sens_g_;
            stage_r_ = sens_r_;
            for (int j = 0; j < i; ++j) {
              if (a[i][j] == 0.0) continue;
              stage_g_.noalias() += (h_ * a[i][j]) * dk_g_[j];
              // Stage j's dr/dalpha rate is its basis row, for every joint.
              stage_r_.noalias() +=
                  (h_ * a[i][j]) * Eigen::Map<const Eigen::RowVectorXd>(basis_at(step, j), m);
            }
            const Eigen::Map<const Eigen::RowVectorXd> phi(basis_at(step, i), m);
            FourierBasis::combine(alpha.data(), joints_, m, basis_at(step, i), u);
            model::state_derivative_and_jacobians(params_, zs.data(), u, ki.data(), &jz_, &ju_);
            // dK_g = F_z dz + F_u du/dalpha. Columns x, y of F_z are zero; columns theta, p
            // meet the dense part, each shape column j meets only joint j's block.
            const Eigen::Matrix<double, kG, kG - 2> f_theta_p = jz_.block<kG, kG - 2>(0, 2);
            dk_g_[i].noalias() = f_theta_p * stage_g_.middleRows<kG - 2>(2);
            for (int j = 0; j < s; ++j) {
              const Eigen::Matrix<double, kG, 1> f_r = jz_.col(kG + j).head<kG>();
              const Eigen::Matrix<double, kG, 1> f_u = ju_.col(j).head<kG>();
              dk_g_[i].middleCols(j * m, m).noalias() += f_r * stage_r_ + f_u * phi;
            }
          },
          h_, z, k, stage);
      for (int i = 0; i < stages; ++i) {
        if (b[i] == 0.0) continue;
        sens_g_.noalias() += (h_ * b[i]) * dk_g_[i];
        sens_r_.noalias() +=
            (h_ * b[i]) * Eigen::Map<const Eigen::RowVectorXd>(basis_at(step, i), m);
      }
    }
  }
  *end = Eigen::VectorXd(z);
  jacobian->setZero(n, na);
  jacobian->topRows(kG) = sens_g_;
  for (int j = 0; j < s; ++j) jacobian->block(kG + j, j * m, 1, m) = sens_r_;
}

}  // namespace anguilla::gait
