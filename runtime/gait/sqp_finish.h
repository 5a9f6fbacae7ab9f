#pragma once
/// \file
/// The basis solver's exact finish: SQP on min |alpha|^2 s.t. c(alpha) = W (z(nT) - z_f) = 0
/// over the weighted pose and momentum rows (the shape rows vanish: the shape returns by
/// itself).
///
/// Joint limits (SqpProblem::limits) join as an active set of linear equality rows.
///
/// Each iteration solves the KKT system [H A^T; A 0] [d; lambda] = [-2 alpha; -c] with
/// A = dc/dalpha and H a damped BFGS model (Powell) of the Lagrangian's Hessian
/// 2I + sum lambda_i d2c_i, started at 2I: the curvature term the penalty's Gauss-Newton
/// steps leave out, so convergence is superlinear instead of linear. A step is accepted when
/// it is finite and lowers the constraint error, or lowers the cost while at most
/// `max_constraint_growth`-folding the constraint error or keeping it within the tolerance
/// (so that a start exactly on the constraint can move; halved down to `min_step_scale`
/// otherwise). Stricter merit-function tests (|alpha|^2 + rho |c|_1) cut steps short near the
/// solution (the Maratos effect) and took 2-3x more iterations on the paper problems. Done
/// when |c| <= `constraint_fraction` x tolerance and the KKT residual
/// |2 alpha + A^T lambda| <= `kkt_tolerance` |alpha|. Stationary but not feasible yet, it
/// projects onto c = 0 with the Jacobian at hand (`restoration_steps`): with a Jacobian from
/// a coarser model than the constraint's, feasibility converges at the Jacobian's relative
/// error per step while the cost, already stationary, stays put.
///
/// Example (inside BasisSolver::solve):
///   SqpResult r = sqp_finish(flow, flow, {z0, z_target, weights, tolerance}, {}, alpha,
///                            options.sqp,
///                            out_of_time, on_step);
///   if (r.converged) alpha = r.alpha;

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "runtime/gait/gait_flow.h"
#include "runtime/gait/shape_limits.h"

namespace anguilla::gait {

/// The SQP finish's constants (SolveOptions::sqp).
struct SqpOptions {
  int max_iterations = 100;
  /// Converged when |c| <= constraint_fraction x the solve's tolerance...
  double constraint_fraction = 0.1;
  /// ... and |2 alpha + A^T lambda| <= kkt_tolerance |alpha|. 1e-3 leaves J within ~1e-6 of
  /// the optimum's (the error in J is second order in the residual): 1e-4 took 20 % more
  /// iterations for digits of J nobody uses.
  double kkt_tolerance = 1e-3;
  /// A step is halved until its scale falls below this (then the finish stops).
  double min_step_scale = 0.003;
  /// A step that lowers the cost may raise |c| by at most this factor.
  double max_constraint_growth = 2.0;
  /// Powell's damping of the BFGS update: s.y is kept >= bfgs_damping s.H.s.
  double bfgs_damping = 0.2;
  /// Once stationary (the KKT test holds) but not yet feasible: up to this many minimum-norm
  /// projections d = -A^T (A A^T)^-1 c with the last A (no new Jacobian), each accepted if it
  /// halves |c|.
  int restoration_steps = 4;
  /// Pre-train the BFGS model with the penalty stages' steps (JacobianSample history):
  /// y = 2 s + (A_k+1 - A_k)^T lambda_0, lambda_0 the multipliers of the first KKT solve.
  bool warm_bfgs = true;
  /// Joint limits (SqpProblem::limits): rounds of the active set at most (each adds, moves or
  /// drops active samples, then the iteration goes on from where it stopped).
  int max_limit_rounds = 8;
};

/// The constrained problem: reach z_target from z0 with weights W to `tolerance`.
struct SqpProblem {
  const Eigen::VectorXd& z0;
  const Eigen::VectorXd& z_target;
  const Eigen::VectorXd& weights;
  double tolerance;
  /// The model's z(nT) at the start alpha when the caller has it (saves an integration).
  const Eigen::VectorXd* start_end = nullptr;
  /// Joint limits to keep (shape_limits.h; null: none), as an active set of peaks held at
  /// their aimed bound: once converged, the most violated sample (beyond the true limit) of
  /// each joint, quantity and side not yet near an active peak becomes one, active peaks
  /// whose multiplier has the wrong sign are dropped, and the iteration goes on. An active
  /// peak follows alpha: the extreme sample within an eighth of the top harmonic's period of
  /// where it was, refined by a parabola through it and its neighbours, gives the peak time
  /// t*, and the constraint is the limit's value at t* with gradient I, V or D(t*) (exact to
  /// first order at a maximum: the envelope theorem). Fixed samples instead leave the KKT
  /// residual at the jump of the gradient between samples (~10 % of the multiplier at 64 per
  /// harmonic), and the finish never converged on a tight acceleration limit.
  const std::vector<LimitRow>* limits = nullptr;
  const FourierBasis* basis = nullptr;  ///< with `limits`
  int per_joint = 0;                    ///< coefficients per joint (2F), with `limits`
  int samples = 0;                      ///< samples per period of `limits`
};

/// A Jacobian dz(nT)/dalpha (state_dim x alpha_dim, unweighted) the penalty stages computed
/// at alpha: their iterates' Jacobians differ by the constraint curvature along the steps, so
/// the finish can start its BFGS model from them instead of from 2I (SqpOptions::warm_bfgs).
struct JacobianSample {
  Eigen::VectorXd alpha;
  Eigen::MatrixXd jacobian;
};

struct SqpResult {
  bool converged = false;
  int steps = 0;          ///< accepted steps
  Eigen::VectorXd alpha;  ///< the last accepted iterate (the start if none)
  /// The model's z(nT) at `alpha` when the finish measured it there last (else empty).
  Eigen::VectorXd model_end;
};

/// Runs the finish from `alpha` until converged, stalled, max_iterations, or out_of_time()
/// (also when a flow's deadline interrupts an evaluation). The constraint values are
/// `flow`'s, the Jacobians A `jacobian_flow`'s (the same flow, or a cheaper model of it: the
/// iteration then converges linearly at a rate of the Jacobian's relative error, to a point
/// where `flow`'s constraint holds). `on_step(alpha, |c|)` sees every accepted step.
SqpResult sqp_finish(GaitFlow& flow, GaitFlow& jacobian_flow, const SqpProblem& problem,
                     const std::vector<JacobianSample>& history, const Eigen::VectorXd& alpha,
                     const SqpOptions& options, const std::function<bool()>& out_of_time,
                     const std::function<void(const Eigen::VectorXd&, double)>& on_step);

}  // namespace anguilla::gait
