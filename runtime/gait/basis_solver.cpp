#include "runtime/gait/basis_solver.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <ceres/ceres.h>
#include <fmt/format.h>
#include <Eigen/SVD>

#include "runtime/gait/gait.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::gait {

using Clock = BasisSolver::Clock;

namespace {

double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

// Residuals [alpha; sqrt(gamma) W (z(nT) - z_f)], one parameter block alpha.
class PenaltyCost final : public ceres::CostFunction {
 public:
  PenaltyCost(GaitFlow* flow, const Eigen::VectorXd& z0, const Eigen::VectorXd& target,
              const Eigen::VectorXd& weights, double gamma)
      : flow_(flow), z0_(z0), target_(target), scaled_weights_(std::sqrt(gamma) * weights) {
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
    if (want_jacobian) {
      flow_->end_state_and_jacobian(alpha, z0_, &end, &jacobian_);
    } else {
      end = flow_->end_state(alpha, z0_);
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
  mutable Eigen::MatrixXd jacobian_;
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
                   Clock::time_point start,
                   const std::function<void(const SolveProgress&)>& progress)
      : alpha_(alpha),
        na_(na),
        gamma_(gamma),
        iterations_(iterations),
        start_(start),
        progress_(progress) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& summary) override {
    if (summary.iteration > 0) ++*iterations_;
    if (progress_) {
      const double j = Eigen::Map<const Eigen::VectorXd>(alpha_, na_).squaredNorm();
      const double e = std::sqrt(std::max(0.0, 2.0 * summary.cost - j) / gamma_);
      progress_({"penalty", gamma_, *iterations_, j, e, seconds_since(start_)});
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const double* alpha_;
  int na_;
  double gamma_;
  int* iterations_;
  Clock::time_point start_;
  const std::function<void(const SolveProgress&)>& progress_;
};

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
            options.steps_per_period > 0 ? options.steps_per_period
                                         : default_steps_per_period(basis.period())),
      coarse_flow_(params, basis, options.periods,
                   options.coarse_steps_per_period > 0
                       ? options.coarse_steps_per_period
                       : default_steps_per_period(basis.period(), 0.5)) {
  const int n = params_.state_dim();
  if (options_.weights.size() == 0) options_.weights = Eigen::VectorXd::Ones(n);
  if (options_.weights.size() != n)
    throw std::invalid_argument(
        fmt::format("weights have {} entries, expected {}", options_.weights.size(), n));
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(options_.weights[i]) || options_.weights[i] < 0.0)
      throw std::invalid_argument(
          fmt::format("weight[{}] = {} must be finite and >= 0", i, options_.weights[i]));
  auto positive = [](const char* name, double v) {
    if (!std::isfinite(v) || v <= 0.0)
      throw std::invalid_argument(fmt::format("{} = {} must be finite and > 0", name, v));
  };
  positive("tolerance", options_.tolerance);
  positive("gamma_initial", options_.gamma_initial);
  positive("time_limit_s", options_.time_limit_s);
  if (options_.sqp_finish_gamma > options_.gamma_max)
    throw std::invalid_argument(fmt::format("sqp_finish_gamma = {} is above gamma_max = {}",
                                            options_.sqp_finish_gamma, options_.gamma_max));
  if (!(options_.gamma_factor > 1.0))
    throw std::invalid_argument(
        fmt::format("gamma_factor = {} must be > 1", options_.gamma_factor));
}

void BasisSolver::run_penalty_stage(GaitFlow& flow, double gamma, const Eigen::VectorXd& z0,
                                    const Eigen::VectorXd& z_target, Clock::time_point start,
                                    const ProgressFn& progress, SolveReport* report) {
  const int na = flow_.alpha_dim();
  Eigen::VectorXd alpha = report->alpha;
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  problem.AddResidualBlock(new PenaltyCost(&flow, z0, z_target, options_.weights, gamma), nullptr,
                           alpha.data());
  if (!limit_rows_.empty())
    problem.AddResidualBlock(
        new LimitCost(&limit_rows_, basis_.per_joint(), na, options_.limit_weight), nullptr,
        alpha.data());
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = options_.max_iterations_per_stage;
  so.function_tolerance = options_.function_tolerance;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.max_solver_time_in_seconds = std::max(0.0, options_.time_limit_s - seconds_since(start));
  so.logging_type = ceres::SILENT;
  so.update_state_every_iteration = true;
  int stage_iterations = 0;
  ProgressCallback callback(alpha.data(), na, gamma, &stage_iterations, start, progress);
  so.callbacks.push_back(&callback);
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  report->iterations += stage_iterations;
  report->gamma = gamma;
  if (alpha.allFinite()) {
    report->alpha = alpha;
    evaluate(report->alpha, z0, z_target, report);
  }
  report->stages.push_back({gamma, report->j, report->terminal_error, stage_iterations});
}

bool BasisSolver::sqp_finish(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                             Clock::time_point start, const ProgressFn& progress,
                             SolveReport* report) {
  // SQP on min |alpha|^2 s.t. c(alpha) = W (z(nT) - z_f) = 0 over the weighted pose and
  // momentum rows (the shape rows vanish: the shape returns by itself). Each iteration solves
  // the KKT system [H A^T; A 0] [d; lambda] = [-2 alpha; -c] with A = dc/dalpha and H a damped
  // BFGS model (Powell) of the Lagrangian's Hessian 2I + sum lambda_i d2c_i, started at 2I:
  // the curvature term Gauss-Newton leaves out, so convergence is superlinear instead of
  // linear. A step is accepted when it is finite and lowers the constraint error, or lowers
  // the cost while at most doubling the constraint error (halved up to eight times otherwise).
  // Stricter merit-function tests (|alpha|^2 + rho |c|_1) cut steps short near the solution
  // (the Maratos effect) and took 2-3x more iterations on the paper problems. Done when |c| <=
  // tolerance / 10 and the KKT residual |2 alpha + A^T lambda| <= 1e-4 |alpha|. On failure the
  // starting point is restored and the caller goes on with penalty stages.
  const int n = params_.state_dim();
  const int na = flow_.alpha_dim();
  const Eigen::VectorXd& w = options_.weights;
  std::vector<int> rows;
  for (int i = 0; i < model::state_index::kR && i < n; ++i)
    if (w[i] > 0.0) rows.push_back(i);
  const int k_state = static_cast<int>(rows.size());
  int k = k_state;
  // Joint limits: sampled inequalities that became active, held as equalities at their bound.
  const int per = basis_.per_joint();
  std::vector<std::pair<const LimitRow*, double>> active;
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  auto constraints = [&](const Eigen::VectorXd& alpha, Eigen::VectorXd* c, Eigen::MatrixXd* a) {
    if (a) {
      flow_.end_state_and_jacobian(alpha, z0, &end, &jac);
    } else {
      end = flow_.end_state(alpha, z0);
    }
    const Eigen::VectorXd e = state_error(end, z_target);
    c->resize(k);
    if (a) a->setZero(k, na);
    for (int r = 0; r < k_state; ++r) {
      (*c)[r] = w[rows[r]] * e[rows[r]];
      if (a) a->row(r) = w[rows[r]] * jac.row(rows[r]);
    }
    for (int r = 0; r < static_cast<int>(active.size()); ++r) {
      const LimitRow& row = *active[r].first;
      (*c)[k_state + r] = row.value(alpha, per) - active[r].second;
      if (a) a->row(k_state + r).segment(row.joint * per, per) = row.g.transpose();
    }
    return c->allFinite() && (!a || a->allFinite());
  };
  // Adds the most violated sample of each joint (if any) to the active set; true if it grew.
  auto activate = [&](const Eigen::VectorXd& alpha) {
    bool grew = false;
    const int joints = params_.shape_dim();
    for (int j = 0; j < joints; ++j) {
      const LimitRow* worst = nullptr;
      double worst_excess = 1e-9;
      for (const LimitRow& row : dense_rows_) {
        if (row.joint != j) continue;
        const double e = std::abs(row.excess(alpha, per));
        bool already = false;
        for (const auto& act : active) already = already || act.first == &row;
        if (!already && e > worst_excess) {
          worst_excess = e;
          worst = &row;
        }
      }
      if (worst) {
        active.emplace_back(worst, worst->excess(alpha, per) > 0.0 ? worst->hi : worst->lo);
        grew = true;
      }
    }
    k = k_state + static_cast<int>(active.size());
    return grew;
  };

  const SolveReport before = *report;
  Eigen::VectorXd alpha = report->alpha, c, c_next, d, lambda;
  Eigen::MatrixXd a, a_next;
  Eigen::MatrixXd h = 2.0 * Eigen::MatrixXd::Identity(na, na);
  Eigen::MatrixXd kkt;
  Eigen::VectorXd rhs;
  bool converged = false;
  int steps = 0;
  activate(alpha);
  if (constraints(alpha, &c, &a)) {
    for (int it = 0; it < 80; ++it) {
      if (seconds_since(start) >= options_.time_limit_s) break;
      kkt.setZero(na + k, na + k);
      rhs.resize(na + k);
      kkt.topLeftCorner(na, na) = h;
      kkt.topRightCorner(na, k) = a.transpose();
      kkt.bottomLeftCorner(k, na) = a;
      rhs << -2.0 * alpha, -c;
      const Eigen::VectorXd sol = kkt.partialPivLu().solve(rhs);
      if (!sol.allFinite()) break;
      d = sol.head(na);
      lambda = sol.tail(k);
      const double kkt_residual = (2.0 * alpha + a.transpose() * lambda).norm();
      if (c.norm() <= 0.1 * options_.tolerance && kkt_residual <= 1e-4 * alpha.norm()) {
        // Optimal for the active set; go on if another limit sample is now violated.
        if (static_cast<int>(active.size()) < 4 * params_.shape_dim() && activate(alpha) &&
            constraints(alpha, &c, &a))
          continue;
        converged = true;
        break;
      }
      // Never jump further than the gait's own size (keeps the integration in range).
      const double cap = std::max(1.0, alpha.norm());
      if (d.norm() > cap) d *= cap / d.norm();
      Eigen::VectorXd next;
      bool accepted = false;
      for (double scale = 1.0; scale > 0.003; scale *= 0.5) {
        next = alpha + scale * d;
        if (constraints(next, &c_next, nullptr) &&
            (c_next.norm() <= c.norm() ||
             (next.squaredNorm() < alpha.squaredNorm() && c_next.norm() <= 2.0 * c.norm()))) {
          accepted = true;
          break;
        }
      }
      if (!accepted || !constraints(next, &c_next, &a_next)) break;
      // Damped BFGS update of H with the Lagrangian's gradient change at the new multipliers.
      const Eigen::VectorXd step = next - alpha;
      Eigen::VectorXd y = 2.0 * step + (a_next - a).transpose() * lambda;
      const Eigen::VectorXd hs = h * step;
      const double shs = step.dot(hs);
      double sy = step.dot(y);
      if (sy < 0.2 * shs) {
        const double theta = 0.8 * shs / (shs - sy);
        y = theta * y + (1.0 - theta) * hs;
        sy = step.dot(y);
      }
      if (shs > 1e-300 && sy > 1e-300) h += y * y.transpose() / sy - hs * hs.transpose() / shs;
      alpha = next;
      c = c_next;
      a = a_next;
      ++steps;
      ++report->iterations;
      if (progress)
        progress(
            {"sqp", 0.0, report->iterations, alpha.squaredNorm(), c.norm(), seconds_since(start)});
    }
  }
  if (converged || (steps > 0 && c.allFinite())) {
    report->alpha = alpha;
    evaluate(report->alpha, z0, z_target, report);
  }
  const bool reached = converged && report->terminal_error <= options_.tolerance &&
                       report->limit_excess <= 0.0;
  if (!reached) {
    const int iterations = report->iterations;
    *report = before;
    report->iterations = iterations;
  }
  report->stages.push_back({0.0, report->j, report->terminal_error, steps});
  return reached;
}

void BasisSolver::evaluate(const Eigen::VectorXd& alpha, const Eigen::VectorXd& z0,
                           const Eigen::VectorXd& z_target, SolveReport* report) {
  report->end_state = flow_.end_state(alpha, z0);
  report->component_error = state_error(report->end_state, z_target);
  report->terminal_error = options_.weights.cwiseProduct(report->component_error).norm();
  report->j = alpha.squaredNorm();
  report->limit_excess = limit_excess(alpha);
}

double BasisSolver::limit_excess(const Eigen::VectorXd& alpha) const {
  double worst = 0.0;
  for (const LimitRow& row : dense_rows_)
    worst = std::max(worst, row.limit_excess(alpha, basis_.per_joint()));
  return worst;
}

SolveReport BasisSolver::solve(const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                               const Eigen::VectorXd& alpha0,
                               const std::function<void(const SolveProgress&)>& progress) {
  const auto start = Clock::now();
  const int n = params_.state_dim();
  const int na = flow_.alpha_dim();
  const int s = params_.shape_dim();
  auto check = [&](const char* name, const Eigen::VectorXd& v, int size) {
    if (v.size() != size)
      throw std::invalid_argument(
          fmt::format("{} has {} entries, expected {}", name, v.size(), size));
    for (int i = 0; i < size; ++i)
      if (!std::isfinite(v[i]))
        throw std::invalid_argument(fmt::format("{}[{}] = {} is not finite", name, i, v[i]));
  };
  check("z0", z0, n);
  check("z_target", z_target, n);
  if (alpha0.size() != 0) check("alpha0", alpha0, na);
  const Eigen::VectorXd& w = options_.weights;
  for (int j = 0; j < s; ++j) {
    const int i = model::state_index::kR + j;
    const double gap = z_target[i] - z0[i];
    if (w[i] > 0.0 && std::abs(gap) > 1e-9)
      throw std::invalid_argument(fmt::format(
          "target joint angle r[{}] = {} differs from the start {} by {}: periodic basis inputs "
          "return the shape after every period, so no gait reaches it",
          j, z_target[i], z0[i], gap));
  }

  limit_rows_.clear();
  dense_rows_.clear();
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
    dense_rows_ = limit_rows(basis_, z0.tail(s), dense);
  }
  SolveReport report;
  report.alpha = alpha0.size() == 0 ? Eigen::VectorXd::Zero(na) : alpha0;
  evaluate(report.alpha, z0, z_target, &report);
  auto out_of_time = [&] { return seconds_since(start) >= options_.time_limit_s; };

  // Penalty stages with warm starts; from sqp_finish_gamma on, one attempt at the SQP
  // finish. The first stage always runs: a warm start that already meets the target (the
  // paper's setting) is feasible but not optimal. Stages before the finish only steer it
  // into a basin, so they run on the coarse model.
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
    run_penalty_stage(coarse ? coarse_flow_ : flow_, gamma, z0, z_target, start, progress, &report);
    if ((report.terminal_error <= options_.tolerance && report.limit_excess <= 0.0) ||
        out_of_time())
      break;
    if (sqp && !tried_sqp && gamma >= options_.sqp_finish_gamma) {
      tried_sqp = true;
      if (sqp_finish(z0, z_target, start, progress, &report)) break;
    }
  }
  report.time_s = seconds_since(start);
  report.success = report.terminal_error <= options_.tolerance && report.limit_excess <= 0.0;
  if (report.success) {
    report.message = fmt::format("reached the target: terminal error {:.3g} <= {:.3g}, J = {:.6g}",
                                 report.terminal_error, options_.tolerance, report.j);
  } else {
    if (report.terminal_error <= options_.tolerance) {
      report.message = fmt::format(
          "the joint limits are not kept: {:.3g} (rad, rad/T or rad/T^2) beyond them after "
          "{:.2f} s and {} iterations (returning the best gait found, J = {:.6g})",
          report.limit_excess, report.time_s, report.iterations,
          report.j);
    } else {
      report.message = fmt::format(
          "target not reached: terminal error {:.3g} > tolerance {:.3g} after {:.2f} s and {} "
          "iterations{} (returning the best gait found, J = {:.6g})",
          report.terminal_error, options_.tolerance, report.time_s, report.iterations,
          out_of_time() ? fmt::format(", time limit {} s hit", options_.time_limit_s) : "",
          report.j);
    }
  }
  return report;
}

}  // namespace anguilla::gait
