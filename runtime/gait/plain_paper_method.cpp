#include "runtime/gait/plain_paper_method.h"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "runtime/model/angles.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"

namespace anguilla::gait {

namespace {

constexpr int kSteps = 128;
constexpr double kGamma = 1e4;

// z(T) and dz(T)/dalpha by RK4 with dense forward sensitivities.
class PlainFlow {
 public:
  PlainFlow(const model::EelParameters& params, const FourierBasis& basis)
      : params_(params), basis_(basis) {}

  /// z(T) alone when `jac` is null.
  void end_state_and_jacobian(const double* alpha, const Eigen::VectorXd& z0, Eigen::VectorXd* end,
                              Eigen::MatrixXd* jac) const {
    const int n = params_.state_dim();
    const int s = params_.shape_dim();
    const int m = basis_.per_joint();
    const int na = s * m;
    const double h = basis_.period() / kSteps;
    const double nodes[4] = {0.0, 0.5, 0.5, 1.0};
    const double weights[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
    // Work buffers sized once per evaluation; the sensitivity is the full n x na matrix.
    Eigen::VectorXd z = z0, zs(n), k[4];
    Eigen::MatrixXd sens = Eigen::MatrixXd::Zero(n, na), ss(n, na), dk[4], fz, fu;
    for (int i = 0; i < 4; ++i) {
      k[i].resize(n);
      dk[i].resize(n, na);
    }
    Eigen::RowVectorXd phi(m);
    std::vector<double> u(s);
    for (int step = 0; step < kSteps; ++step) {
      for (int i = 0; i < 4; ++i) {
        if (i == 0) {
          zs = z;
          if (jac) ss = sens;
        } else {
          zs = z + nodes[i] * h * k[i - 1];
          if (jac) ss = sens + nodes[i] * h * dk[i - 1];
        }
        basis_.values((step + nodes[i]) * h, phi.data());
        FourierBasis::combine(alpha, s, m, phi.data(), u.data());
        if (jac == nullptr) {
          model::state_derivative(params_, zs.data(), u.data(), k[i].data());
          continue;
        }
        model::state_derivative_and_jacobians(params_, zs.data(), u.data(), k[i].data(), &fz, &fu);
        // dK = F_z dz + F_u du/dalpha, du_j/dalpha = the basis row on joint j's block.
        dk[i].noalias() = fz * ss;
        for (int j = 0; j < s; ++j) dk[i].middleCols(j * m, m).noalias() += fu.col(j) * phi;
      }
      for (int i = 0; i < 4; ++i) {
        z += h * weights[i] * k[i];
        if (jac) sens += h * weights[i] * dk[i];
      }
    }
    *end = z;
    if (jac) *jac = sens;
  }

 private:
  model::EelParameters params_;
  FourierBasis basis_;
};

class PlainCost final : public ceres::CostFunction {
 public:
  PlainCost(const PlainFlow* flow, const Eigen::VectorXd& z0, const Eigen::VectorXd& target, int na)
      : flow_(flow), z0_(z0), target_(target), na_(na) {
    set_num_residuals(na + static_cast<int>(z0.size()));
    mutable_parameter_block_sizes()->push_back(na);
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int n = static_cast<int>(z0_.size());
    Eigen::VectorXd end;
    Eigen::MatrixXd jac;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    flow_->end_state_and_jacobian(parameters[0], z0_, &end, want_jacobian ? &jac : nullptr);
    if (!end.allFinite()) return false;
    Eigen::VectorXd e = end - target_;
    e[model::state_index::kTheta] = model::wrap_angle(e[model::state_index::kTheta]);
    const double w = std::sqrt(kGamma);
    for (int i = 0; i < na_; ++i) residuals[i] = parameters[0][i];
    for (int i = 0; i < n; ++i) residuals[na_ + i] = w * e[i];
    if (want_jacobian) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> j(
          jacobians[0], na_ + n, na_);
      j.topRows(na_).setIdentity();
      j.bottomRows(n) = w * jac;
    }
    return true;
  }

 private:
  const PlainFlow* flow_;
  Eigen::VectorXd z0_, target_;
  int na_;
};

}  // namespace

PlainResult solve_plain_paper_method(const model::EelParameters& params, const FourierBasis& basis,
                                     const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                                     const Eigen::VectorXd& alpha0) {
  const int na = params.shape_dim() * basis.per_joint();
  if (z0.size() != params.state_dim() || z_target.size() != params.state_dim() ||
      alpha0.size() != na)
    throw std::invalid_argument(fmt::format("plain paper method: z0 {}, z_target {}, alpha0 {}",
                                            z0.size(), z_target.size(), alpha0.size()));
  const auto start = std::chrono::steady_clock::now();
  const PlainFlow flow(params, basis);
  PlainResult result;
  result.alpha = alpha0;
  ceres::Problem problem;
  problem.AddResidualBlock(new PlainCost(&flow, z0, z_target, na), nullptr, result.alpha.data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.j = result.alpha.squaredNorm();
  // The terminal error from the cost: 2 cost = |alpha|^2 + gamma |e|^2.
  result.terminal_error = std::sqrt(std::max(0.0, 2.0 * summary.final_cost - result.j) / kGamma);
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace anguilla::gait
