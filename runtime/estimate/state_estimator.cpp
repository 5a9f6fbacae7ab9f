#include "runtime/estimate/state_estimator.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "runtime/model/angles.h"
#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"

namespace anguilla::estimate {

namespace si = model::state_index;

namespace {

// Throws naming `what[index] = value` if a vector entry is not finite.
template <typename Derived>
void require_finite(const Eigen::MatrixBase<Derived>& v, const char* what) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (!std::isfinite(v(i)))
      throw std::invalid_argument(
          fmt::format("state estimator: {}[{}] = {} is not finite", what, i, v(i)));
}

void require_size(Eigen::Index size, int expected, const char* what) {
  if (size != expected)
    throw std::invalid_argument(fmt::format(
        "state estimator: {} has {} entries, the model needs {}", what, size, expected));
}

}  // namespace

const char* to_string(FixOutcome outcome) {
  switch (outcome) {
    case FixOutcome::kApplied:
      return "applied";
    case FixOutcome::kOutlier:
      return "outlier";
    case FixOutcome::kTooOld:
      return "too old";
    case FixOutcome::kFromFuture:
      return "from the future";
    case FixOutcome::kNotFinite:
      return "not finite";
  }
  return "unknown";
}

void EstimatorOptions::validate() const {
  auto fail = [](const char* field, double value, const char* why) {
    throw std::invalid_argument(fmt::format("estimator option {} = {}: {}", field, value, why));
  };
  auto nonnegative = [&](const char* field, double v) {
    if (!std::isfinite(v) || v < 0.0) fail(field, v, "must be finite and >= 0");
  };
  auto positive = [&](const char* field, double v) {
    if (!std::isfinite(v) || v <= 0.0) fail(field, v, "must be finite and > 0");
  };
  nonnegative("pose_process_noise", pose_process_noise);
  nonnegative("momentum_process_noise", momentum_process_noise);
  positive("fix_position_std", fix_position_std);
  positive("fix_heading_std", fix_heading_std);
  nonnegative("joint_angle_std", joint_angle_std);
  nonnegative("joint_velocity_std", joint_velocity_std);
  positive("outlier_gate", outlier_gate);
  positive("history", history);
  positive("divergence_trace", divergence_trace);
}

StateEstimator::StateEstimator(const model::EelParameters& params, const EstimatorOptions& options)
    : params_(params), options_(options) {
  params_.drag = options.drag;
  params_.validate();
  options_.validate();
  const double qp = options_.pose_process_noise, qm = options_.momentum_process_noise;
  q_.diagonal() << qp, qp, qp, qm, qm, qm;
  const double sx = options_.fix_position_std, sth = options_.fix_heading_std;
  r_fix_ = Eigen::Vector3d(sx * sx, sx * sx, sth * sth).asDiagonal();
  const int s = params_.shape_dim();
  joint_var_.resize(2 * s);
  joint_var_.head(s).setConstant(options_.joint_angle_std * options_.joint_angle_std);
  joint_var_.tail(s).setConstant(options_.joint_velocity_std * options_.joint_velocity_std);
  g_.setZero(6, 2 * s);
  f_z_.setZero(params_.state_dim(), params_.state_dim());
  f_u_.setZero(params_.state_dim(), params_.shape_dim());
  reset(0.0, Eigen::VectorXd::Zero(params_.state_dim()));
}

void StateEstimator::reset(double t, const Eigen::VectorXd& z0) {
  const double a = kInitialPoseStd * kInitialPoseStd;
  const double b = kInitialMomentumStd * kInitialMomentumStd;
  Vector6 d;
  d << a, a, a, b, b, b;
  reset(t, z0, Eigen::MatrixXd(d.asDiagonal()));
}

void StateEstimator::reset(double t, const Eigen::VectorXd& z0, const Eigen::MatrixXd& p0) {
  if (!std::isfinite(t))
    throw std::invalid_argument(fmt::format("state estimator: reset time {} is not finite", t));
  require_size(z0.size(), params_.state_dim(), "z0");
  require_finite(z0, "z0");
  if (p0.rows() != 6 || p0.cols() != 6)
    throw std::invalid_argument(fmt::format(
        "state estimator: p0 is {} x {}, the (g, p) covariance is 6 x 6", p0.rows(), p0.cols()));
  for (Eigen::Index i = 0; i < 6; ++i)
    for (Eigen::Index j = 0; j < 6; ++j)
      if (!std::isfinite(p0(i, j)))
        throw std::invalid_argument(
            fmt::format("state estimator: p0({}, {}) = {} is not finite", i, j, p0(i, j)));
  const double scale = std::max(1.0, p0.cwiseAbs().maxCoeff());
  if ((p0 - p0.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::invalid_argument("state estimator: p0 is not symmetric");
  const double min_eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(p0).eigenvalues()[0];
  if (min_eig < -1e-12 * scale)
    throw std::invalid_argument(fmt::format(
        "state estimator: p0 has eigenvalue {} < 0 (not positive semi-definite)", min_eig));

  const int s = params_.shape_dim();
  Step step;
  step.after.t = t;
  step.after.x = z0.head<6>();
  step.after.p = p0;
  step.after.r = z0.tail(s);
  step.u_hold = Shape::Zero(s);
  step.r_measured = step.after.r;
  step.u_measured = Shape::Zero(s);
  step.velocity_known = false;
  history_.clear();
  history_.push_back(step);
  accepted_.clear();
  counts_ = EstimatorCounts{};
  const std::lock_guard<std::mutex> lock(queue_mutex_);
  queue_.clear();
}

void StateEstimator::advance(Belief& b, const Shape& u, double h, double interval) {
  if (!(h > 0.0)) return;
  const int nz = params_.state_dim();
  const int s = params_.shape_dim();
  // 1e-9 of slack: an interval of exactly n kMaxStep (up to rounding) takes n steps.
  const int substeps = std::max(1, static_cast<int>(std::ceil(h / kMaxStep - 1e-9)));
  const double dt = h / substeps;
  model::StateVector<double> z(nz), zdot(nz);
  // RK4 whose first stage is the derivative the Jacobian call below already computed.
  const auto rhs = [&](int stage, const model::StateVector<double>& zs,
                       model::StateVector<double>& k) {
    if (stage == 0)
      k = zdot;
    else
      model::state_derivative(params_, zs.data(), u.data(), k.data());
  };
  for (int k = 0; k < substeps; ++k) {
    z.head<6>() = b.x;
    z.tail(s) = b.r;
    // Transition of (g, p) over the step from the Jacobian at its start (2nd order in A dt).
    model::state_derivative_and_jacobians(params_, z.data(), u.data(), zdot.data(), &f_z_, &f_u_);
    if (k == 0) {
      // The joints' measurement errors, held over the whole step: G = [F_r F_u] (g, p rows).
      g_.leftCols(s) = f_z_.block(0, si::kR, 6, s);
      g_.rightCols(s) = f_u_.topRows<6>();
    }
    const Matrix6 a = f_z_.topLeftCorner<6, 6>() * dt;
    const Matrix6 phi = Matrix6::Identity() + a + 0.5 * a * a;
    model::rk4_step_staged(rhs, dt, z);
    b.x = z.head<6>();
    b.r = z.tail(s);
    b.p = phi * b.p * phi.transpose() + q_ * dt;
    if (k == 0) {  // coefficient-wise (lazyProduct): a 6 x 6 result is no job for a GEMM
      const Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 2 * (model::kMaxLinks - 1)> gw =
          g_ * joint_var_.asDiagonal();
      b.p += (h * interval) * gw.lazyProduct(g_.transpose());
    }
    b.p = 0.5 * (b.p + b.p.transpose()).eval();
    b.t += dt;
  }
}

double StateEstimator::mahalanobis2(const Belief& b, const Eigen::Vector3d& pose) const {
  Eigen::Vector3d nu = pose - b.x.head<3>();
  nu[2] = model::wrap_angle(nu[2]);
  const Eigen::Matrix3d s = b.p.topLeftCorner<3, 3>() + r_fix_;
  const Eigen::LLT<Eigen::Matrix3d> llt(s);
  if (llt.info() != Eigen::Success) return std::numeric_limits<double>::infinity();
  return nu.dot(llt.solve(nu));
}

void StateEstimator::update(Belief& b, const Eigen::Vector3d& pose) const {
  Eigen::Vector3d nu = pose - b.x.head<3>();
  nu[2] = model::wrap_angle(nu[2]);
  const Eigen::Matrix3d s = b.p.topLeftCorner<3, 3>() + r_fix_;
  // K = P H^T S^-1 (S symmetric, so K^T = S^-1 H P).
  const Eigen::Matrix<double, 6, 3> k = s.llt().solve(b.p.topRows<3>()).transpose();
  b.x += k * nu;
  Matrix6 ikh = Matrix6::Identity();
  ikh.leftCols<3>() -= k;
  b.p = ikh * b.p * ikh.transpose() + k * r_fix_ * k.transpose();
  b.p = 0.5 * (b.p + b.p.transpose()).eval();
}

StateEstimator::Belief StateEstimator::belief_inside(std::size_t i, double t_fix) {
  Belief b = history_[i - 1].after;
  const Step& step = history_[i];
  auto fix = std::upper_bound(accepted_.begin(), accepted_.end(), b.t,
                              [](double t, const Fix& f) { return t < f.t; });
  for (; fix != accepted_.end() && fix->t <= t_fix; ++fix) {
    advance(b, step.u_hold, fix->t - b.t, step.after.t - history_[i - 1].after.t);
    update(b, fix->pose);
  }
  advance(b, step.u_hold, t_fix - b.t, step.after.t - history_[i - 1].after.t);
  b.t = t_fix;
  return b;
}

void StateEstimator::replay_from(std::size_t i) {
  if (i >= history_.size()) return;
  Belief b = history_[i - 1].after;
  auto fix = std::upper_bound(accepted_.begin(), accepted_.end(), b.t,
                              [](double t, const Fix& f) { return t < f.t; });
  for (; i < history_.size(); ++i) {
    Step& step = history_[i];
    const double interval = step.after.t - history_[i - 1].after.t;
    for (; fix != accepted_.end() && fix->t <= step.after.t; ++fix) {
      advance(b, step.u_hold, fix->t - b.t, interval);
      update(b, fix->pose);
    }
    advance(b, step.u_hold, step.after.t - b.t, interval);
    b.t = step.after.t;  // exact, whatever the rounding of the sub-steps
    b.r = step.r_measured;
    step.after = b;
  }
}

FixOutcome StateEstimator::apply_fix(double t_fix, const Eigen::Vector3d& pose) {
  if (!std::isfinite(t_fix) || !pose.allFinite()) {
    ++counts_.fixes_not_finite;
    return FixOutcome::kNotFinite;
  }
  const double now = time();
  if (t_fix > now) {
    ++counts_.fixes_from_future;
    return FixOutcome::kFromFuture;
  }
  if (t_fix < history_.front().after.t || t_fix < now - options_.history) {
    ++counts_.fixes_too_old;
    return FixOutcome::kTooOld;
  }
  // First step ending at or after the stamp: the fix lies in its interval or at its end.
  const auto it = std::lower_bound(history_.begin(), history_.end(), t_fix,
                                   [](const Step& s, double t) { return s.after.t < t; });
  const auto i = static_cast<std::size_t>(it - history_.begin());
  const bool at_step_end = it->after.t == t_fix;
  Belief b = at_step_end ? it->after : belief_inside(i, t_fix);
  if (!(mahalanobis2(b, pose) <= options_.outlier_gate)) {
    ++counts_.fixes_outlier;
    return FixOutcome::kOutlier;
  }
  const auto pos = std::upper_bound(accepted_.begin(), accepted_.end(), t_fix,
                                    [](double t, const Fix& f) { return t < f.t; });
  accepted_.insert(pos, Fix{t_fix, pose});
  if (at_step_end) {
    update(it->after, pose);
    replay_from(i + 1);
  } else {
    replay_from(i);
  }
  ++counts_.fixes_applied;
  if (t_fix < now) ++counts_.fixes_late;
  return FixOutcome::kApplied;
}

void StateEstimator::submit_fix(double t_fix, const Eigen::Vector3d& pose) {
  const std::lock_guard<std::mutex> lock(queue_mutex_);
  queue_.push_back(Fix{t_fix, pose});
}

void StateEstimator::drain_queue() {
  std::vector<Fix>& fixes = draining_;
  fixes.clear();
  {
    const std::lock_guard<std::mutex> lock(queue_mutex_);
    fixes.swap(queue_);  // both keep their capacity over time: no allocation per cycle
  }
  // Oldest first: each later fix then rewinds less. NaN stamps sort last (counted anyway).
  // Insertion sort: stable like std::stable_sort, without its temporary buffer (a handful of
  // fixes per cycle at most).
  const auto before = [](const Fix& a, const Fix& b) {
    return a.t < b.t || (std::isnan(b.t) && !std::isnan(a.t));
  };
  for (std::size_t i = 1; i < fixes.size(); ++i)
    for (std::size_t j = i; j > 0 && before(fixes[j], fixes[j - 1]); --j)
      std::swap(fixes[j], fixes[j - 1]);
  for (const Fix& f : fixes) apply_fix(f.t, f.pose);
}

void StateEstimator::propagate(double t, const Eigen::Ref<const Eigen::VectorXd>& r,
                               const Eigen::Ref<const Eigen::VectorXd>& u) {
  const int s = params_.shape_dim();
  if (!std::isfinite(t))
    throw std::invalid_argument(fmt::format("state estimator: propagate time {} is not finite", t));
  if (t < time())
    throw std::invalid_argument(fmt::format(
        "state estimator: propagate time {} is before the estimate's time {}", t, time()));
  require_size(r.size(), s, "joint angles r");
  require_size(u.size(), s, "joint velocities u");
  require_finite(r, "joint angle r");
  require_finite(u, "joint velocity u");

  drain_queue();
  ++counts_.propagations;
  Step& last = history_.back();
  if (t == last.after.t) {  // same instant: a fresher measurement of it
    last.r_measured = r;
    last.after.r = r;
    last.u_measured = u;
    last.velocity_known = true;
    return;
  }
  Step step;
  step.u_hold = last.velocity_known ? Shape(0.5 * (last.u_measured + u)) : Shape(u);
  step.after = last.after;
  advance(step.after, step.u_hold, t - last.after.t, t - last.after.t);
  step.after.t = t;
  step.after.r = r;
  step.r_measured = r;
  step.u_measured = u;
  step.velocity_known = true;
  history_.push_back(std::move(step));
  prune();
}

void StateEstimator::prune() {
  const double oldest_needed = time() - options_.history;
  while (history_.size() >= 2 && history_[1].after.t <= oldest_needed) history_.pop_front();
  const double base = history_.front().after.t;
  while (!accepted_.empty() && accepted_.front().t <= base) accepted_.pop_front();
}

void StateEstimator::reserve_history(double interval) {
  if (!(interval > 0.0) || !std::isfinite(interval))
    throw std::invalid_argument(
        fmt::format("state estimator: history interval {} must be finite and > 0", interval));
  // The history spans `history` plus the step before it; a quarter more for late cycles.
  const double steps = std::min(1e6, 1.25 * options_.history / interval + 16.0);
  history_.reserve(static_cast<std::size_t>(steps));
}

double StateEstimator::time() const { return history_.back().after.t; }

model::StateVectorXd StateEstimator::state() const {
  const Belief& b = history_.back().after;
  model::StateVectorXd z(params_.state_dim());
  z.head<6>() = b.x;
  z.tail(params_.shape_dim()) = b.r;
  return z;
}

model::StateMatrixXd StateEstimator::covariance() const {
  const int nz = params_.state_dim();
  model::StateMatrixXd c = model::StateMatrixXd::Zero(nz, nz);
  c.topLeftCorner<6, 6>() = history_.back().after.p;
  const double var = options_.joint_angle_std * options_.joint_angle_std;
  for (int j = si::kR; j < nz; ++j) c(j, j) = var;
  return c;
}

bool StateEstimator::diverged() const {
  const Belief& b = history_.back().after;
  if (!b.x.allFinite() || !b.p.allFinite()) return true;
  return b.p.trace() > options_.divergence_trace;
}

EstimatorCounts StateEstimator::counts() const { return counts_; }

}  // namespace anguilla::estimate
