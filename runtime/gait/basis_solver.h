#pragma once
/// \file
/// The Basis Algorithm (Cortés, Martínez, Ostrowski, McIsaac): near-optimal gaits as truncated
/// Fourier series, by penalised least squares on the end state.
///
/// Problem P(N, gamma): minimise over alpha in R^N
///   J_gamma(alpha) = |alpha|^2 + gamma |W (z(n T; alpha) - z_f)|^2
/// with Ceres (Levenberg-Marquardt, dense QR) on the residual vector
///   [alpha; sqrt(gamma) W (z(nT) - z_f)]   (heading error wrapped to (-pi, pi]).
/// gamma rises by `gamma_factor` from `gamma_initial`, each stage warm-started from the last,
/// until the terminal error |W (z(nT) - z_f)| is at most `tolerance`. The finish replaces
/// the later penalty stages by the exact terminal constraint (sqp_finish.h): SQP on
/// min |alpha|^2 s.t. W (z(nT) - z_f) = 0 with a damped BFGS Lagrangian Hessian, which
/// converges superlinearly where the penalty's Gauss-Newton steps converge only linearly
/// (they ignore the end state's curvature times the multipliers). If the SQP stalls, the
/// penalty stages continue from where they were. The time limit holds inside evaluations too
/// (GaitFlow::set_deadline): a solve returns within a fraction of a second of it.
///
/// Example:
///   BasisSolver solver(params, FourierBasis(5, 2 * pi), {});
///   SolveReport r = solver.solve(z0, z_target, wave.gait.alpha);
///   if (!r.success) std::cerr << r.message;   // r.alpha is still the best gait found

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "runtime/gait/fourier_basis.h"
#include "runtime/gait/gait_flow.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/gait/shape_limits.h"
#include "runtime/gait/sqp_finish.h"
#include "runtime/model/angles.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::gait {

struct SolveOptions {
  int periods = 1;
  /// The model: `integrator` at `steps_per_period` steps per period (0 =
  /// default_steps_per_period(T, integrator): rk8 at 96 per 2 pi, within ~1e-8 of the exact
  /// solution). The terminal error, the reported end state and the success test are this
  /// model's.
  model::Integrator integrator = kDefaultIntegrator;
  int steps_per_period = 0;
  /// The coarse model of the penalty stages before the SQP finish: rk4 at
  /// `coarse_steps_per_period` steps (0: default_steps_per_period(T, rk4, 0.5), 64 at
  /// T = 2 pi, ~4e-4 from the exact solution). Those stages only steer the finish into its
  /// basin, so they need no more; any later stage runs on the model itself.
  int coarse_steps_per_period = 0;
  /// Where the SQP finish takes its constraint Jacobians from: the coarse model (true) or
  /// the model itself. The constraint values are always the model's, so the finish converges
  /// to the model's target either way; the coarse Jacobian is ~1e-3 off in relative terms,
  /// which slows the finish's convergence from superlinear to a linear rate of ~1e-3 per step
  /// (one extra step at most) and moves the optimum by ~1e-6 relative in J, at a third of
  /// the cost per step (tests/benchmarks/gait_benchmark.cpp).
  bool sqp_coarse_jacobian = true;
  /// One penalty stage at 1e3 (coarse model) steers into a basin, then the SQP finish.
  double gamma_initial = 1e3;
  double gamma_factor = 100.0;
  double gamma_max = 1e10;
  /// Terminal error |W (z(nT) - z_f)| to reach.
  double tolerance = 1e-6;
  /// Try the SQP finish after the stage at this gamma (0: penalty only).
  double sqp_finish_gamma = 1e3;
  /// The SQP finish's constants (sqp_finish.h).
  SqpOptions sqp;
  int max_iterations_per_stage = 100;
  /// The first (steering) stage on the coarse model before the SQP finish stops earlier:
  /// at a relative cost change of `steer_function_tolerance` or after `steer_max_iterations`.
  /// Gauss-Newton's last digits there are wasted: the finish converges from anywhere in the
  /// basin, and the coarse model is ~4e-4 off anyway.
  /// If the stage then ends further than `steer_error` from the target (on the coarse model)
  /// or outside the joint limits, a full stage follows (max_iterations_per_stage,
  /// function_tolerance) before the finish.
  double steer_function_tolerance = 1e-3;
  int steer_max_iterations = 15;
  double steer_error = 1e-2;
  /// In that steering stage, the end state's Jacobian is integrated afresh only every
  /// `steer_jacobian_refresh`-th Levenberg-Marquardt step and after a rejected one; the steps
  /// in between update it by Broyden's rank-one formula from the step and the end state's
  /// change (one integration, not a Jacobian's). 1: every Jacobian integrated. A stage that
  /// ends further than `steer_error` from the target or outside the joint limits did not
  /// steer, and runs again from its start with integrated Jacobians (so the solve then goes
  /// the way it went without Broyden: the hard, path-dependent ones, such as the limited
  /// solves of tests/unit/gait/basis_solver_limits_test, lost their way otherwise). Measured
  /// (tests/benchmarks/gait_benchmark.cpp, docs/design.md "Speed"): the paper forward solve
  /// needs 12 Jacobians instead of 19.
  int steer_jacobian_refresh = 4;
  /// Ceres' relative cost-change stop per stage. Gauss-Newton converges only linearly here
  /// (it ignores the end state's curvature times the multipliers), so a tight value costs many
  /// iterations for J digits nobody uses; 1e-6 leaves J within ~2e-6 relative of 1e-12's.
  double function_tolerance = 1e-6;
  /// Wall-clock cap for the whole solve [s]; past it the best gait so far is returned with
  /// success = false.
  double time_limit_s = 30.0;
  /// Where time_limit_s counts from (default: the call to solve()). A command sets its own
  /// start, so that setting up the problem counts against the limit too.
  std::optional<std::chrono::steady_clock::time_point> clock_start;
  /// Work cap for the whole solve: end-state Jacobians of the model and the coarse model
  /// together (SolveReport::model_work + coarse_work; 0 = none, else [1, kMaxJacobians]).
  /// Checked where the time limit is (after every Ceres iteration and every SQP step, so a
  /// solve may end a few Jacobians past it), and past it the best gait so far is returned with
  /// success = false, like the time limit. Unlike the time limit it gives the same gait on
  /// any host, loaded or not: stepped runs (`--fast`, `check`, `test`) cap solves by work
  /// only, real-time runs by both.
  long max_jacobians = 0;
  /// Per-component weights W (state_dim entries in [0, kMaxWeight]; empty = all ones). A
  /// zero leaves that component of the end state free; at least one pose or momentum weight
  /// must be > 0.
  Eigen::VectorXd weights;
  /// Joint limits the gait must keep (shape_limits.h; empty = none): hinge residuals of weight
  /// `limit_weight` in the penalty stages (at limits.samples_per_harmonic samples), active
  /// constraints in the SQP finish (chosen among 64 samples per harmonic, the density of
  /// gait_limits.h's check). A gait that leaves the limits themselves at any of those 64
  /// samples per harmonic is not a success.
  ShapeLimits limits;
  double limit_weight = 1e4;
};

/// One line of progress: after every Ceres iteration and every exact-finish step.
struct SolveProgress {
  std::string phase;  ///< "penalty" or "sqp"
  double gamma;
  int iteration;  ///< overall
  double cost_j;  ///< |alpha|^2
  double terminal_error;
  double elapsed_s;
};

struct SolveStage {
  double gamma;  ///< 0 for the SQP finish
  double j;
  double terminal_error;
  int iterations;
};

struct SolveReport {
  bool success = false;
  std::string message;
  Eigen::VectorXd alpha;
  double j = 0.0;               ///< |alpha|^2
  double terminal_error = 0.0;  ///< |W (z(nT) - z_f)| on the model
  /// The model's integration error at the gait, |W (z_N/2 - z_N)| / (2^order - 1) from the
  /// same method at half the steps (or |W (z_2N - z_N)| where half is too coarse). Success
  /// needs terminal_error + model_error <= tolerance, so the target is met on the exact
  /// dynamics, not only on the discretisation (a gait fast enough to outrun the steps, which
  /// a solver will exploit, fails with a message saying to raise `steps_per_period`).
  double model_error = 0.0;
  Eigen::VectorXd component_error;  ///< z(nT) - z_f per component (heading wrapped)
  Eigen::VectorXd end_state;        ///< z(nT)
  int iterations = 0;
  double gamma = 0.0;  ///< last penalty weight used
  double time_s = 0.0;
  /// Largest excess over the joint limits at 64 samples per harmonic (0: within; rad, rad/T or
  /// rad/T^2; only with SolveOptions::limits).
  double limit_excess = 0.0;
  std::vector<SolveStage> stages;
  /// The work done, in integrations and Jacobians of the model and of the coarse model
  /// (SolveOptions::coarse_steps_per_period): a solve's cost that a loaded machine does not
  /// blur. model_error's one integration at half (or twice) the steps is not counted.
  GaitFlow::Counts model_work, coarse_work;
};

class BasisSolver {
 public:
  /// Throws model::FieldError naming the option field (`weights`, `tolerance`,
  /// `time_limit_s`, `periods`, `steps_per_period`, ...) outside its range (gait_ranges.h).
  BasisSolver(const model::EelParameters& params, const FourierBasis& basis,
              const SolveOptions& options);

  /// Solves P(N, gamma) from z0 towards z_target, starting from alpha0 (empty: zeros).
  /// Throws model::FieldError for malformed input: sizes, values out of range, a target shape
  /// different from z0's (basis inputs always return the shape), a start or target so large
  /// that doubles there are too coarse for the tolerance (the error would round to zero), a
  /// start gait that diverges on the model. Unreachable targets are not thrown: they come back
  /// with success = false and the best gait found.
  SolveReport solve(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                    const Eigen::VectorXd& alpha0,
                    const std::function<void(const SolveProgress&)>& progress = {});

  GaitFlow& flow() { return flow_; }
  using Clock = std::chrono::steady_clock;
  using ProgressFn = std::function<void(const SolveProgress&)>;

  /// z - z_target with the heading wrapped to (-pi, pi].
  static Eigen::VectorXd state_error(const Eigen::VectorXd& z, const Eigen::VectorXd& z_target);

 private:
  /// `jacobian_refresh`: PenaltyCost's (1: every Jacobian integrated).
  /// `exhausted`: the solve's time limit or work budget is reached (solve()'s budget check).
  void run_penalty_stage(GaitFlow& flow, double gamma, bool steer, int jacobian_refresh,
                         const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                         Clock::time_point start, const std::function<bool()>& exhausted,
                         const ProgressFn& progress, SolveReport* report);
  bool sqp_finish(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                  Clock::time_point start, const std::function<bool()>& exhausted,
                  const ProgressFn& progress, SolveReport* report);
  /// Sets report's alpha-dependent fields (end state, errors, J) for alpha on the fine model
  /// (to the end, whatever the deadline). False (and report unchanged) if not finite.
  /// `known_end`: the model's end state at alpha, when already integrated.
  bool evaluate(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                const Eigen::VectorXd& z_target, SolveReport* report,
                const Eigen::VectorXd* known_end = nullptr);
  /// Throws model::FieldError if a weighted component of z0 or z_target is so large that
  /// neighbouring doubles are too far apart for the tolerance.
  void check_resolution(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target) const;

  model::EelParameters params_;
  FourierBasis basis_;
  SolveOptions options_;
  double limit_excess(const Eigen::VectorXd& alpha) const;
  /// The model's integration error at alpha (SolveReport::model_error); `end` is the model's
  /// end state there.
  double model_error(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                     const Eigen::VectorXd& end) const;

  GaitFlow flow_;
  GaitFlow coarse_flow_;
  std::vector<LimitRow> limit_rows_;  ///< of the current solve's start shape (penalty stages)
  std::vector<LimitRow> dense_rows_;  ///< the same at 64 samples per harmonic (SQP, success)
  int dense_samples_per_harmonic_ = 64;
  std::vector<JacobianSample> history_;  ///< the coarse stages' Jacobians (the finish's BFGS)
};

/// Wraps an angle to (-pi, pi] (the one definition is runtime/model/angles.h).
using model::wrap_angle;

}  // namespace anguilla::gait
