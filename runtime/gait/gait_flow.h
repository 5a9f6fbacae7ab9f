#pragma once
/// \file
/// The end-state map of the Basis Algorithm, g(alpha) = z(n T; alpha), and its Jacobian.
///
/// The flow is a fixed-step explicit Runge-Kutta discretisation (model/runge_kutta.h: rk8 by
/// default, rk4 for the solver's coarse model) of zdot = f(z) + B(z) u(t; alpha) over
/// `periods` periods of `steps_per_period` steps. The Jacobian is the exact derivative of that
/// discrete map, computed by forward sensitivities: each stage K_i = F(z_i, u_i) carries
/// dK_i = F_z(z_i) dz_i + F_u(z_i) du_i/dalpha with dz_i = dz + h sum_j a_ij dK_j, F_z and
/// F_u hand-derived (model/reduced_dynamics_jacobian.h). Differentiating the integrator with
/// Jets over alpha gives the same numbers (gait_flow_autodiff.h, used as the test of this one);
/// tests/benchmarks/gait_benchmark.cpp compares their speed.
///
/// The Jacobian's work buffers are sized on the first call: later evaluations allocate
/// nothing.

#include <array>
#include <atomic>
#include <chrono>
#include <optional>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "runtime/gait/fourier_basis.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/runge_kutta.h"

namespace anguilla::gait {

/// Thrown by an evaluation still running when the deadline (set_deadline) passed.
class TimeLimitReached : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GaitFlow {
 public:
  /// Throws model::FieldError for periods or steps outside gait_ranges.h (for `integrator`).
  GaitFlow(const model::EelParameters& params, const FourierBasis& basis, int periods,
           int steps_per_period, model::Integrator integrator = kDefaultIntegrator);

  /// While set, an evaluation that is still running at `deadline` throws TimeLimitReached
  /// (the clock is read every few steps): a solver's time limit holds inside one long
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
  model::Integrator integrator() const { return method_.integrator; }

  /// Evaluations since construction: end_state calls and end_state_and_jacobian calls (a
  /// solve's cost in units that a loaded machine does not blur; SolveReport reports them).
  struct Counts {
    long end_states = 0;
    long jacobians = 0;
  };
  Counts counts() const {
    return {end_states_.value.load(std::memory_order_relaxed),
            jacobians_.value.load(std::memory_order_relaxed)};
  }

  /// z(n T) from z0 under alpha.
  Eigen::VectorXd end_state(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0) const;

  /// z(n T) and d z(n T) / d alpha (state_dim x alpha_dim). Not thread-safe (work buffers).
  void end_state_and_jacobian(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                              Eigen::VectorXd* end, Eigen::MatrixXd* jacobian);

 private:
  using Vec = model::StateVector<double>;
  // Basis values at stage i of step k: the row k * stages + i of the table.
  const double* basis_at(int step, int stage) const {
    return basis_table_.data() + (step * method_.stages + stage) * basis_.per_joint();
  }
  void check_sizes(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0) const;
  void check_deadline(int step) const;

  model::EelParameters params_;
  FourierBasis basis_;
  const model::ButcherTableau& method_;
  int joints_;
  int periods_;
  int steps_;
  double h_;
  std::vector<double> basis_table_;
  std::optional<std::chrono::steady_clock::time_point> deadline_;
  // A counter that copies (end_state is const and may run on several threads at once).
  struct Counter {
    std::atomic<long> value{0};
    Counter() = default;
    Counter(const Counter& other) : value(other.value.load(std::memory_order_relaxed)) {}
    Counter& operator=(const Counter& other) {
      value.store(other.value.load(std::memory_order_relaxed), std::memory_order_relaxed);
      return *this;
    }
    void add() { value.fetch_add(1, std::memory_order_relaxed); }
  };
  mutable Counter end_states_, jacobians_;
  // Work buffers of end_state_and_jacobian (states are fixed-capacity: on the stack).
  using PoseMomentumRows = Eigen::Matrix<double, 6, Eigen::Dynamic>;  // rows of g and p
  Eigen::MatrixXd jz_, ju_;
  PoseMomentumRows sens_g_, stage_g_;
  std::array<PoseMomentumRows, model::kMaxRkStages> dk_g_;
  Eigen::RowVectorXd sens_r_, stage_r_;
};

}  // namespace anguilla::gait
