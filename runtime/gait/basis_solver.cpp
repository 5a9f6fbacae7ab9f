#include "runtime/gait/basis_solver.h"

#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <ceres/ceres.h>
#include <fmt/format.h>

#include "runtime/gait/gait.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/field_error.h"

namespace anguilla::gait {

using Clock = BasisSolver::Clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Residuals [alpha; sqrt(gamma) W (z(nT) - z_f)], one parameter block alpha.
//
// With refresh_every > 1 the end state's Jacobian is integrated only every refresh_every-th
// time Ceres asks for it, and after a rejected step (two or more trial evaluations since the
// last request: the model predicted badly); in between it is Broyden's rank-one update
// J += (dz - J s) s^T / s^T s from the accepted step s and the end state's change dz, which
// the trial evaluation has already integrated (SolveOptions::steer_jacobian_refresh).
class PenaltyCost final : public ceres::CostFunction {
 public:
  /// `history` (optional) receives every Jacobian integrated (the SQP finish's BFGS warm
  /// start; Broyden's updates carry no curvature across the step, so they are left out).
  PenaltyCost(GaitFlow* flow, const Eigen::VectorXd& z0, const Eigen::VectorXd& target,
              const Eigen::VectorXd& weights, double gamma, std::vector<JacobianSample>* history,
              int refresh_every)
      : flow_(flow),
        z0_(z0),
        target_(target),
        scaled_weights_(std::sqrt(gamma) * weights),
        history_(history),
        refresh_every_(refresh_every) {
    set_num_residuals(flow->alpha_dim() + flow->state_dim());
    mutable_parameter_block_sizes()->push_back(flow->alpha_dim());
  }

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int na = flow_->alpha_dim();
    const int n = flow_->state_dim();
    const Eigen::Map<const Eigen::VectorXd> alpha(parameters[0], na);
    Eigen::VectorXd end;
    const bool want_jacobian = jacobians != nullptr && jacobians[0] != nullptr;
    try {
      if (want_jacobian) {
        const bool fresh = refresh_every_ <= 1 || last_alpha_.size() == 0 ||
                           since_fresh_ + 1 >= refresh_every_ || candidates_ > 1;
        candidates_ = 0;
        if (fresh) {
          flow_->end_state_and_jacobian(alpha, z0_, &end, &jacobian_);
          if (history_ && end.allFinite()) history_->push_back({alpha, jacobian_});
          since_fresh_ = 0;
        } else {
          end = candidate_alpha_.size() == na && candidate_alpha_ == alpha
                    ? candidate_end_
                    : flow_->end_state(alpha, z0_);
          const Eigen::VectorXd s = alpha - last_alpha_;
          const double ss = s.squaredNorm();
          if (ss > 0.0 && end.allFinite())
            jacobian_ += ((end - last_end_) - jacobian_ * s) * (s.transpose() / ss);
          ++since_fresh_;
        }
        last_alpha_ = alpha;
        last_end_ = end;
      } else {
        end = flow_->end_state(alpha, z0_);
        ++candidates_;
        candidate_alpha_ = alpha;
        candidate_end_ = end;
      }
    } catch (const TimeLimitReached&) {
      return false;  // the iteration callback ends the stage
    }
    if (!end.allFinite()) return false;  // Ceres shrinks the step
    const Eigen::VectorXd error = BasisSolver::state_error(end, target_);
    Eigen::Map<Eigen::VectorXd> res(residuals, na + n);
    res.head(na) = alpha;
    res.tail(n) = scaled_weights_.cwiseProduct(error);
    if (want_jacobian) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> jac(
          jacobians[0], na + n, na);
      jac.topRows(na).setIdentity();
      jac.bottomRows(n) = scaled_weights_.asDiagonal() * jacobian_;
    }
    return true;
  }

 private:
  GaitFlow* flow_;
  Eigen::VectorXd z0_, target_, scaled_weights_;
  std::vector<JacobianSample>* history_;
  mutable Eigen::MatrixXd jacobian_;
  mutable Eigen::VectorXd last_alpha_, last_end_;
  mutable Eigen::VectorXd candidate_alpha_, candidate_end_;
  mutable int since_fresh_ = 0, candidates_ = 0;
  int refresh_every_;
};

// Hinge residuals sqrt(w) max(0, excess) of the sampled joint limits (shape_limits.h): linear
// in alpha where active, so their Jacobian rows are the limits' gradients.
class LimitCost final : public ceres::CostFunction {
 public:
  LimitCost(const std::vector<LimitRow>* rows, int per_joint, int na, double weight)
      : rows_(rows), per_joint_(per_joint), scale_(std::sqrt(weight)) {
    set_num_residuals(static_cast<int>(rows->size()));
    mutable_parameter_block_sizes()->push_back(na);
  }
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const int na = parameter_block_sizes()[0];
    const Eigen::Map<const Eigen::VectorXd> alpha(parameters[0], na);
    const Eigen::VectorXd a = alpha;
    const bool want = jacobians != nullptr && jacobians[0] != nullptr;
    for (std::size_t i = 0; i < rows_->size(); ++i) {
      const LimitRow& row = (*rows_)[i];
      const double e = row.excess(a, per_joint_);
      residuals[i] = scale_ * e;
      if (want) {
        Eigen::Map<Eigen::VectorXd> jrow(jacobians[0] + i * na, na);
        jrow.setZero();
        if (e != 0.0) jrow.segment(row.joint * per_joint_, per_joint_) = scale_ * row.g;
      }
    }
    return true;
  }

 private:
  const std::vector<LimitRow>* rows_;
  int per_joint_;
  double scale_;
};

class ProgressCallback final : public ceres::IterationCallback {
 public:
  ProgressCallback(const double* alpha, int na, double gamma, int* iterations,
                   Clock::time_point start, const std::function<bool()>& exhausted,
                   const std::function<void(const SolveProgress&)>& progress)
      : alpha_(alpha),
        na_(na),
        gamma_(gamma),
        iterations_(iterations),
        start_(start),
        exhausted_(exhausted),
        progress_(progress) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0) ++*iterations_;
    // The state after this iteration (update_state_every_iteration): kept, because a stage
    // that ends in a failed evaluation (the deadline passed inside one) makes Ceres hand back
    // the stage's starting point.
    last_iterate_ = Eigen::Map<const Eigen::VectorXd>(alpha_, na_);
    if (progress_) {
      const double j = Eigen::Map<const Eigen::VectorXd>(alpha_, na_).squaredNorm();
      const double e = std::sqrt(std::max(0.0, 2.0 * summary.cost - j) / gamma_);
      progress_({"penalty", gamma_, *iterations_, j, e, seconds_since(start_)});
    }
    // Keeps the last accepted iterate (update_state_every_iteration) and stops.
    if (exhausted_()) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    return ceres::SOLVER_CONTINUE;
  }

  /// The last state an iteration reached (empty before the first).
  const Eigen::VectorXd& last_iterate() const { return last_iterate_; }

 private:
  Eigen::VectorXd last_iterate_;
  const double* alpha_;
  int na_;
  double gamma_;
  int* iterations_;
  Clock::time_point start_;
  const std::function<bool()>& exhausted_;
  const std::function<void(const SolveProgress&)>& progress_;
};

// Sets a flow's deadline for the scope (solver stages), clears it after.
class DeadlineScope {
 public:
  DeadlineScope(GaitFlow& flow, Clock::time_point deadline) : flow_(flow) {
    flow_.set_deadline(deadline);
  }
  ~DeadlineScope() { flow_.set_deadline(std::nullopt); }
  DeadlineScope(const DeadlineScope&) = delete;
  DeadlineScope& operator=(const DeadlineScope&) = delete;

 private:
  GaitFlow& flow_;
};

Clock::time_point deadline_of(Clock::time_point start, double time_limit_s) {
  return start +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(time_limit_s));
}

}  // namespace

Eigen::VectorXd BasisSolver::state_error(const Eigen::VectorXd& z,
                                         const Eigen::VectorXd& z_target) {
  Eigen::VectorXd e = z - z_target;
  e[model::state_index::kTheta] = wrap_angle(e[model::state_index::kTheta]);
  return e;
}

BasisSolver::BasisSolver(const model::EelParameters& params, const FourierBasis& basis,
                         const SolveOptions& options)
    : params_(params),
      basis_(basis),
      options_(options),
      flow_(params, basis, options.periods,
            options.steps_per_period > 0
                ? options.steps_per_period
                : default_steps_per_period(basis.period(), options.integrator),
            options.integrator),
      coarse_flow_(params, basis, options.periods,
                   options.coarse_steps_per_period > 0
                       ? options.coarse_steps_per_period
                       : default_steps_per_period(basis.period(), model::Integrator::kRk4, 0.5),
                   model::Integrator::kRk4) {
  using model::check_range;
  using model::FieldError;
  const int n = params_.state_dim();
  if (options_.weights.size() == 0) options_.weights = Eigen::VectorXd::Ones(n);
  if (options_.weights.size() != n)
    throw FieldError("weights", fmt::format("`weights` has {} entries, expected {}",
                                            options_.weights.size(), n));
  for (int i = 0; i < n; ++i)
    check_range("weights", options_.weights[i], 0.0, kMaxWeight, fmt::format("`weights`[{}]", i));
  if (options_.weights.head(model::state_index::kR).maxCoeff() <= 0.0)
    throw FieldError("weights",
                     "every pose and momentum weight (`weights`[0..5]) is 0: any gait would meet "
                     "the target");
  check_range("tolerance", options_.tolerance, kMinTolerance, kMaxTolerance);
  check_range("time_limit_s", options_.time_limit_s, kMinTimeLimit, kMaxTimeLimit);
  if (options_.max_jacobians != 0)
    check_range("max_jacobians", options_.max_jacobians, 1L, kMaxJacobians,
                "`max_jacobians` (0 = no work budget)");
  check_range("gamma_initial", options_.gamma_initial, 1e-12, 1e12);
  check_range("gamma_max", options_.gamma_max, options_.gamma_initial, 1e20);
  check_range("gamma_factor", options_.gamma_factor, 1.0 + 1e-9, 1e6);
  check_range("steer_function_tolerance", options_.steer_function_tolerance, 1e-16, 1.0);
  check_range("steer_max_iterations", options_.steer_max_iterations, 0, 10'000);
  check_range("steer_jacobian_refresh", options_.steer_jacobian_refresh, 1, 1'000);
  check_range("steer_error", options_.steer_error, 0.0, 1e6);
  if (options_.sqp_finish_gamma > options_.gamma_max)
    throw FieldError("sqp_finish_gamma",
                     fmt::format("`sqp_finish_gamma` = {} is above `gamma_max` = {}",
                                 options_.sqp_finish_gamma, options_.gamma_max));
}

void BasisSolver::run_penalty_stage(GaitFlow& flow, double gamma, bool steer, int jacobian_refresh,
                                    const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                                    Clock::time_point start,
                                    const std::function<bool()>& exhausted,
                                    const ProgressFn& progress, SolveReport* report) {
  const int na = flow_.alpha_dim();
  Eigen::VectorXd alpha = report->alpha;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new PenaltyCost(&flow, z0, z_target, options_.weights, gamma,
                                           &flow == &coarse_flow_ ? &history_ : nullptr,
                                           jacobian_refresh),
                           nullptr, alpha.data());
  if (!limit_rows_.empty())
    problem.AddResidualBlock(
        new LimitCost(&limit_rows_, basis_.per_joint(), na, options_.limit_weight), nullptr,
        alpha.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = steer ? options_.steer_max_iterations : options_.max_iterations_per_stage;
  so.function_tolerance = steer ? options_.steer_function_tolerance : options_.function_tolerance;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.max_solver_time_in_seconds = std::max(0.0, options_.time_limit_s - seconds_since(start));
  so.logging_type = ceres::SILENT;
  so.update_state_every_iteration = true;
  int stage_iterations = 0;
  ProgressCallback callback(alpha.data(), na, gamma, &stage_iterations, start, exhausted,
                            progress);
  so.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  {
    const DeadlineScope deadline(flow, deadline_of(start, options_.time_limit_s));
    ceres::Solve(so, &problem, &summary);
  }
  report->iterations += stage_iterations;
  report->gamma = gamma;
  if (summary.termination_type == ceres::FAILURE && callback.last_iterate().size() == na)
    alpha = callback.last_iterate();
  if (alpha.allFinite()) evaluate(alpha, z0, z_target, report);  // kept only if finite
  report->stages.push_back({gamma, report->j, report->terminal_error, stage_iterations});
}

bool BasisSolver::sqp_finish(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                             Clock::time_point start, const std::function<bool()>& exhausted,
                             const ProgressFn& progress, SolveReport* report) {
  // On failure the starting point is restored and the caller goes on with penalty stages.
  const SolveReport before = *report;
  SqpResult result;
  {
    const DeadlineScope deadline(flow_, deadline_of(start, options_.time_limit_s));
    const DeadlineScope coarse_deadline(coarse_flow_, deadline_of(start, options_.time_limit_s));
    result = gait::sqp_finish(
        flow_, options_.sqp_coarse_jacobian ? coarse_flow_ : flow_,
        {z0, z_target, options_.weights, options_.tolerance, &report->end_state,
         dense_rows_.empty() ? nullptr : &dense_rows_, &basis_, basis_.per_joint(),
         dense_samples_per_harmonic_ * basis_.harmonics()},
        history_, report->alpha, options_.sqp, exhausted,
        [&](const Eigen::VectorXd& alpha, double constraint_error) {
          ++report->iterations;
          if (progress)
            progress({"sqp", 0.0, report->iterations, alpha.squaredNorm(), constraint_error,
                      seconds_since(start)});
        });
  }
  if (result.converged || result.steps > 0)
    evaluate(result.alpha, z0, z_target, report,
             result.model_end.size() > 0 ? &result.model_end : nullptr);
  // The SQP keeps the joint limits as an active set of the dense samples; a result still
  // outside them (out of rounds or iterations) is not accepted, and the penalty stages (with
  // their hinge rows) go on from the start point.
  const bool reached = result.converged && report->terminal_error <= options_.tolerance &&
                       report->limit_excess <= 0.0;
  if (!reached) {
    const int iterations = report->iterations;
    *report = before;
    report->iterations = iterations;
  }
  report->stages.push_back({0.0, report->j, report->terminal_error, result.steps});
  return reached;
}

bool BasisSolver::evaluate(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                           const Eigen::VectorXd& z_target, SolveReport* report,
                           const Eigen::VectorXd* known_end) {
  const Eigen::VectorXd end = known_end ? *known_end : flow_.end_state(alpha, z0);
  if (!end.allFinite()) return false;
  report->alpha = alpha;
  report->end_state = end;
  report->component_error = state_error(report->end_state, z_target);
  report->terminal_error = options_.weights.cwiseProduct(report->component_error).norm();
  report->j = alpha.squaredNorm();
  report->limit_excess = limit_excess(alpha);
  return true;
}

double BasisSolver::model_error(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                                const Eigen::VectorXd& end) const {
  const int n = flow_.steps_per_period();
  const long total = static_cast<long>(options_.periods) * n;
  const model::ButcherTableau& method = model::butcher_tableau(flow_.integrator());
  // Half the steps, whose error is 2^order times N's: |z_N/2 - z_N| / (2^order - 1) (a
  // quarter of the cost of doubling). Where half the steps are too coarse for the method,
  // twice the steps: their error is negligible against N's.
  int other = n / 2;
  double scale = 1.0 / (std::pow(2.0, method.order) - 1.0);
  if (n % 2 != 0 || other < kMinStepsPerPeriod || basis_.period() / other > method.max_step) {
    other = 2 * n;
    scale = 1.0;
    if (2 * total > kMaxTotalSteps) return 0.0;  // not estimated (never at the defaults)
  }
  const GaitFlow reference(params_, basis_, options_.periods, other, flow_.integrator());
  const Eigen::VectorXd other_end = reference.end_state(alpha, z0);
  if (!other_end.allFinite()) return std::numeric_limits<double>::infinity();
  return scale * options_.weights.cwiseProduct(state_error(other_end, end)).norm();
}

double BasisSolver::limit_excess(const Eigen::VectorXd& alpha) const {
  double worst = 0.0;
  for (const LimitRow& row : dense_rows_)
    worst = std::max(worst, row.limit_excess(alpha, basis_.per_joint()));
  return worst;
}

void BasisSolver::check_resolution(const Eigen::VectorXd& z0,
                                   const Eigen::VectorXd& z_target) const {
  // The terminal error of component i cannot be resolved below the spacing of the doubles
  // near z0[i] and z_target[i]: there z - z_f rounds, and a target 1 away from x = 1e308 is
  // x itself (a "success" with J = 0). Demand 16 representable steps inside the tolerance.
  const Eigen::VectorXd& w = options_.weights;
  for (int i = 0; i < z0.size(); ++i) {
    if (w[i] <= 0.0) continue;
    auto spacing = [](double x) {
      return std::nextafter(std::abs(x), std::numeric_limits<double>::infinity()) - std::abs(x);
    };
    const double step = std::max(spacing(z0[i]), spacing(z_target[i]));
    if (16.0 * w[i] * step > options_.tolerance) {
      const bool start = spacing(z0[i]) >= spacing(z_target[i]);
      throw model::FieldError(
          start ? "z0" : "z_target",
          fmt::format("`{}`[{}] = {}: doubles there are {:.3g} apart, too coarse for `tolerance` "
                      "= {:g} (weight {:g}), so the terminal error would round away; move the "
                      "origin closer",
                      start ? "z0" : "z_target", i, start ? z0[i] : z_target[i], step,
                      options_.tolerance, w[i]));
    }
  }
}

SolveReport BasisSolver::solve(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                               const Eigen::VectorXd& alpha0,
                               const std::function<void(const SolveProgress&)>& progress) {
  const auto start = options_.clock_start.value_or(Clock::now());
  const GaitFlow::Counts model_before = flow_.counts(), coarse_before = coarse_flow_.counts();
  const int n = params_.state_dim();
  const int na = flow_.alpha_dim();
  const int s = params_.shape_dim();
  check_state("z0", z0, params_);
  if (z_target.size() != n)
    throw model::FieldError(
        "z_target", fmt::format("`z_target` has {} entries, expected {}", z_target.size(), n));
  for (int i = 0; i < n; ++i)
    model::check_range("z_target", z_target[i], -2.0 * kMaxPosition, 2.0 * kMaxPosition,
                       fmt::format("`z_target`[{}]", i));
  if (alpha0.size() != 0) {
    if (alpha0.size() != na)
      throw model::FieldError(
          "alpha0", fmt::format("`alpha0` has {} entries, expected {}", alpha0.size(), na));
    check_alpha(alpha0, "alpha0");
  }
  const Eigen::VectorXd& w = options_.weights;
  for (int j = 0; j < s; ++j) {
    const int i = model::state_index::kR + j;
    const double gap = z_target[i] - z0[i];
    if (w[i] > 0.0 && std::abs(gap) > 1e-9)
      throw model::FieldError(
          "z_target",
          fmt::format("target joint angle `z_target`[{}] = {} differs from the start {} by {}: "
                      "periodic basis inputs return the shape after every period, so no gait "
                      "reaches it",
                      i, z_target[i], z0[i], gap));
  }
  check_resolution(z0, z_target);

  limit_rows_.clear();
  dense_rows_.clear();
  history_.clear();
  if (!options_.limits.empty()) {
    if (options_.limits.max_angle.size() != s || options_.limits.min_angle.size() != s)
      throw std::invalid_argument(fmt::format("limits list {} joints, the model has {}",
                                              options_.limits.max_angle.size(), s));
    limit_rows_ = limit_rows(basis_, z0.tail(s), options_.limits);
    // The peaks between the penalty's samples can leave the limits by more than the margin
    // (by up to 1 - cos(pi / 8) = 8 % of the top harmonic's amplitude at 8 samples per
    // harmonic): the SQP's active rows and the success test use 64 (0.1 %).
    ShapeLimits dense = options_.limits;
    dense.samples_per_harmonic = std::max(64, options_.limits.samples_per_harmonic);
    dense_samples_per_harmonic_ = dense.samples_per_harmonic;
    dense_rows_ = limit_rows(basis_, z0.tail(s), dense);
  }
  SolveReport report;
  const Eigen::VectorXd start_alpha = alpha0.size() == 0 ? Eigen::VectorXd::Zero(na) : alpha0;
  if (!evaluate(start_alpha, z0, z_target, &report))
    throw divergence_error(params_, Gait{basis_, s, start_alpha}, options_.periods,
                           flow_.steps_per_period(), flow_.integrator());
  auto out_of_time = [&] { return seconds_since(start) >= options_.time_limit_s; };
  auto jacobians_used = [&] {
    return (flow_.counts().jacobians - model_before.jacobians) +
           (coarse_flow_.counts().jacobians - coarse_before.jacobians);
  };
  auto out_of_work = [&] {
    return options_.max_jacobians > 0 && jacobians_used() >= options_.max_jacobians;
  };
  const std::function<bool()> exhausted = [&] { return out_of_work() || out_of_time(); };

  // Penalty stages with warm starts; from sqp_finish_gamma on, one attempt at the SQP
  // finish. The first stage always runs: a warm start that already meets the target (the
  // paper's setting) is feasible but not optimal, and the finish's first KKT step from there
  // overshoots (measured: no step accepted). Stages before the finish only steer it into a
  // basin, so they run on the coarse model.
  const bool sqp = options_.sqp_finish_gamma > 0.0;
  bool tried_sqp = false;
  // Cutting planes: before each later stage, the dense samples the gait leaves join the
  // penalty's hinge rows (the peaks between the coarse samples get rows of their own).
  std::vector<bool> in_penalty(dense_rows_.size(), false);
  auto add_violated_rows = [&] {
    for (std::size_t i = 0; i < dense_rows_.size(); ++i)
      if (!in_penalty[i] && dense_rows_[i].limit_excess(report.alpha, basis_.per_joint()) > 0.0) {
        limit_rows_.push_back(dense_rows_[i]);
        in_penalty[i] = true;
      }
  };
  for (double gamma = options_.gamma_initial; gamma <= options_.gamma_max;
       gamma *= options_.gamma_factor) {
    if (gamma > options_.gamma_initial) add_violated_rows();
    const bool coarse = sqp && !tried_sqp;
    // The steering stage did not steer: it ended far from the target or outside the joint
    // limits.
    auto did_not_steer = [&] {
      return !exhausted() &&
             (report.terminal_error > options_.steer_error || report.limit_excess > 0.0);
    };
    const bool broyden = coarse && options_.steer_jacobian_refresh > 1;
    std::optional<SolveReport> before_steering;
    if (broyden) before_steering = report;
    run_penalty_stage(coarse ? coarse_flow_ : flow_, gamma, coarse,
                      broyden ? options_.steer_jacobian_refresh : 1, z0, z_target, start,
                      exhausted, progress, &report);
    // On Broyden's Jacobians: again from the start with integrated ones, as if Broyden had
    // never been tried (SolveOptions::steer_jacobian_refresh); the set-aside stage stays in
    // the report's stages and iterations.
    if (broyden && did_not_steer()) {
      before_steering->iterations = report.iterations;
      before_steering->stages = std::move(report.stages);
      report = std::move(*before_steering);
      history_.clear();
      run_penalty_stage(coarse_flow_, gamma, true, 1, z0, z_target, start, exhausted, progress,
                        &report);
    }
    // A short steering stage that did not steer (the SQP finish may then fall into a poor
    // basin: turns from a moving start did; and it keeps no rows for limits the gait already
    // leaves) goes on to a full stage.
    if (coarse && did_not_steer())
      run_penalty_stage(coarse_flow_, gamma, false, 1, z0, z_target, start, exhausted, progress,
                        &report);
    if ((report.terminal_error <= options_.tolerance && report.limit_excess <= 0.0) ||
        exhausted())
      break;
    if (sqp && !tried_sqp && gamma >= options_.sqp_finish_gamma) {
      tried_sqp = true;
      if (sqp_finish(z0, z_target, start, exhausted, progress, &report)) break;
    }
  }
  report.time_s = seconds_since(start);
  auto work_since = [](const GaitFlow::Counts& now, const GaitFlow::Counts& before) {
    return GaitFlow::Counts{now.end_states - before.end_states, now.jacobians - before.jacobians};
  };
  report.model_work = work_since(flow_.counts(), model_before);
  report.coarse_work = work_since(coarse_flow_.counts(), coarse_before);
  // The model's own error at the gait (SolveReport::model_error): a gait fast enough to outrun
  // the steps (the integration then leaves the exact solution, and a solver may exploit
  // that) is caught here, not reported as reached.
  report.model_error = model_error(report.alpha, z0, report.end_state);
  const bool model_ok = report.terminal_error + report.model_error <= options_.tolerance;
  report.success =
      model_ok && report.terminal_error <= options_.tolerance && report.limit_excess <= 0.0;
  if (report.success) {
    report.message = fmt::format("reached the target: terminal error {:.3g} <= {:.3g}, J = {:.6g}",
                                 report.terminal_error, options_.tolerance, report.j);
  } else {
    if (report.terminal_error <= options_.tolerance && !model_ok) {
      report.message = fmt::format(
          "target not reached on the exact dynamics: the model's integration error at the gait "
          "is {:.3g} ({} at `steps_per_period` = {}; terminal error {:.3g}, tolerance {:.3g}): "
          "the gait is too fast for the steps (J = {:.6g}); raise `steps_per_period`",
          report.model_error, model::to_string(flow_.integrator()), flow_.steps_per_period(),
          report.terminal_error, options_.tolerance, report.j);
    } else if (report.terminal_error <= options_.tolerance) {
      report.message = fmt::format(
          "the joint limits are not kept: {:.3g} (rad, rad/T or rad/T^2) beyond them after "
          "{:.2f} s and {} iterations (returning the best gait found, J = {:.6g})",
          report.limit_excess, report.time_s, report.iterations, report.j);
    } else {
      report.message = fmt::format(
          "target not reached: terminal error {:.3g} > tolerance {:.3g} after {:.2f} s and {} "
          "iterations{} (returning the best gait found, J = {:.6g})",
          report.terminal_error, options_.tolerance, report.time_s, report.iterations,
          out_of_work()   ? fmt::format(", work budget of {} Jacobians hit ({} used)",
                                        options_.max_jacobians, jacobians_used())
          : out_of_time() ? fmt::format(", time limit {} s hit", options_.time_limit_s)
                          : "",
          report.j);
    }
  }
  return report;
}

}  // namespace anguilla::gait
