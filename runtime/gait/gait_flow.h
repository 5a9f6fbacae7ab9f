#pragma once
/// \file
/// The end-state map of the Basis Algorithm, g(alpha) = z(n T; alpha), and its Jacobian.
///
/// The flow is the fixed-step RK4 discretisation of zdot = f(z) + B(z) u(t; alpha) over
/// `periods` periods (SimulationOptions::steps_per_period steps each). The Jacobian is the
/// exact derivative of that discrete map, computed by forward sensitivities: each RK4 stage
/// K = F(z_s, u_s) carries dK = F_z(z_s) dz_s + F_u(z_s) du_s/dalpha, with F_z and F_u
/// hand-derived (model/reduced_dynamics_jacobian.h). Differentiating the
/// integrator with Jets over alpha gives the same numbers (gait_flow_autodiff.h, used as
/// the test of this one); tests/benchmarks/gait_benchmark.cpp compares their speed.

#include <chrono>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "runtime/gait/fourier_basis.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::gait {

/// Thrown by an evaluation still running when the deadline (set_deadline) passed.
class TimeLimitReached : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GaitFlow {
 public:
  /// Throws model::FieldError for periods or steps outside gait_ranges.h.
  GaitFlow(const model::EelParameters& params, const FourierBasis& basis, int periods,
           int steps_per_period);

  /// While set, an evaluation that is still running at `deadline` throws TimeLimitReached
  /// (the clock is read every 32 RK4 steps): a solver's time limit holds inside one long
  /// evaluation too. std::nullopt (the default) evaluates to the end.
  void set_deadline(std::optional<std::chrono::steady_clock::time_point> deadline) {
    deadline_ = deadline;
  }

  int state_dim() const { return params_.state_dim(); }
  int alpha_dim() const { return joints_ * basis_.per_joint(); }
  const model::EelParameters& params() const { return params_; }
  const FourierBasis& basis() const { return basis_; }
  int periods() const { return periods_; }
  int steps_per_period() const { return steps_; }

  /// z(n T) from z0 under alpha.
  Eigen::VectorXd end_state(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0) const;

  /// z(n T) and d z(n T) / d alpha (state_dim x alpha_dim). Not thread-safe (work buffers).
  void end_state_and_jacobian(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                              Eigen::VectorXd* end, Eigen::MatrixXd* jacobian);

 private:
  // Basis values at the RK4 stage times of one period: row 2k is t_k, 2k+1 is t_k + h/2.
  const double* basis_at(int half_step) const {
    return basis_table_.data() + half_step * basis_.per_joint();
  }
  void joint_velocity(const Eigen::VectorXd& alpha, int half_step, double* u) const;
  void check_deadline(int step) const;

  model::EelParameters params_;
  FourierBasis basis_;
  int joints_;
  int periods_;
  int steps_;
  double h_;
  std::vector<double> basis_table_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  // Work buffers for end_state_and_jacobian.
  using PoseMomentumRows = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows of g and p
  Eigen::MatrixXd jz_, ju_, sens_r_, stage_r_;
  PoseMomentumRows sens_g_, stage_g_, dk_g_[4];
};

}  // namespace anguilla::gait
