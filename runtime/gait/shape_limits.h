#pragma once
/// \file
/// Joint limits as constraints of the basis problem. The joint angle, velocity and
/// acceleration of a gait are linear in alpha (fourier_basis.h):
///   r_j(t) = r_j(0) + I(t) . a_j,   u_j(t) = V(t) . a_j,   du_j/dt(t) = D(t) . a_j
/// with I the basis integrals, V its values and D their time derivatives, a_j joint j's
/// coefficients. Sampled at `samples` times per period, each limit becomes a set of linear
/// inequalities on alpha. The basis solver (basis_solver.h) adds them as hinge residuals
/// sqrt(weight) max(0, violation) to its penalty stages, and as active equality constraints
/// (the most violated sample per joint) to its SQP finish, aiming `margin` inside the limits
/// (1 % inside the rate limits). Between samples a peak can still go further (by up to
/// 1 - cos(pi / samples_per_harmonic) of the top harmonic's amplitude), so the solver also
/// checks at 64 samples per harmonic, as gait_limits.h does, and adds the samples found
/// outside the limits to its later penalty stages.
/// Units: the model's (angles rad, velocities rad per model time unit, ...).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "runtime/gait/fourier_basis.h"

namespace anguilla::gait {

struct ShapeLimits {
  Eigen::VectorXd min_angle, max_angle;                               ///< per joint [rad]
  double max_velocity = std::numeric_limits<double>::infinity();      ///< [rad/T]
  double max_acceleration = std::numeric_limits<double>::infinity();  ///< [rad/T^2]
  int samples_per_harmonic = 8;
  double margin = 0.01;  ///< [rad] (and 1 % of the rate limits)
  bool empty() const { return max_angle.size() == 0; }
};

/// One linear inequality lo <= g . a_j (+ offset) <= hi at one sample time. [lo, hi] is the
/// aimed range, `slack` inside the true limits (the margin, or 1 % of a rate limit).
struct LimitRow {
  int joint = 0;
  Eigen::VectorXd g;  ///< per-joint gradient (2F)
  double offset = 0.0;
  double lo = 0.0, hi = 0.0;
  double slack = 0.0;
  int kind = 0;    ///< 0 angle, 1 velocity, 2 acceleration
  int sample = 0;  ///< sample index within the period (of `samples` per period)
  double value(const Eigen::VectorXd& alpha, int per_joint) const {
    return offset + g.dot(alpha.segment(joint * per_joint, per_joint));
  }
  /// Distance outside [lo, hi] (signed: > 0 above hi, < 0 below lo, 0 inside).
  double excess(const Eigen::VectorXd& alpha, int per_joint) const {
    const double v = value(alpha, per_joint);
    return v > hi ? v - hi : (v < lo ? v - lo : 0.0);
  }
  /// Distance outside the true limits [lo - slack, hi + slack] (>= 0).
  double limit_excess(const Eigen::VectorXd& alpha, int per_joint) const {
    return std::max(0.0, std::abs(excess(alpha, per_joint)) - slack);
  }
};

/// The gradient g of a limit row of `kind` (LimitRow::kind) at model time t: I(t), V(t) or
/// D(t) of the header comment.
Eigen::VectorXd limit_gradient(const FourierBasis& basis, int kind, double t);

/// The time of sample `sample` of `samples` per period (mid-interval).
inline double limit_sample_time(double period, int sample, int samples) {
  return period * (sample + 0.5) / samples;
}

/// Every sampled inequality of `limits` for a gait starting at shape r0 (margins applied).
std::vector<LimitRow> limit_rows(const FourierBasis& basis, const Eigen::VectorXd& r0,
                                 const ShapeLimits& limits);

}  // namespace anguilla::gait
