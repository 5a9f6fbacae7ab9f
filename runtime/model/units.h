#pragma once
/// \file
/// The physical scale of the nondimensional model, and the one place that converts between
/// model units and SI (m, rad, s, kg; ROS REP 103). Everything a user sees (missions, `--do`,
/// DDS topics, logs) is SI; the model, the solver and the estimator work in model units.
///
/// A model length unit is `metres_per_unit` m, a model time unit `seconds_per_unit` s, a model
/// mass unit `kilograms_per_unit` kg. The paper gives no physical scale; REEL II's file states
/// 1, 1, 1 (so its wave swims ~1.9 m per 6.3 s period). Angles are radians in both.
/// The state z = (x, y, theta, px, py, ptheta, r) scales as (L, L, 1, M L/T, M L/T, M L^2/T, 1).
///
/// Example:
///   Units u{0.1, 0.5, 2.0};                  // 10 cm links, ...
///   double x_m = u.length_to_si(z[0]);
///   Eigen::VectorXd z_si = u.state_to_si(z);

#include <Eigen/Core>

#include "runtime/model/inline_vectors.h"

namespace anguilla::model {

struct Units {
  double metres_per_unit = 1.0;
  double seconds_per_unit = 1.0;
  double kilograms_per_unit = 1.0;

  double length_to_si(double l) const { return l * metres_per_unit; }
  double length_from_si(double m) const { return m / metres_per_unit; }
  double time_to_si(double t) const { return t * seconds_per_unit; }
  double time_from_si(double s) const { return s / seconds_per_unit; }
  /// Linear speed [m/s] <-> [L/T].
  double speed_to_si(double v) const { return v * metres_per_unit / seconds_per_unit; }
  double speed_from_si(double v) const { return v * seconds_per_unit / metres_per_unit; }
  /// Angular rate (joint velocity, yaw rate) [rad/s] <-> [rad/T].
  double rate_to_si(double w) const { return w / seconds_per_unit; }
  double rate_from_si(double w) const { return w * seconds_per_unit; }

  /// Scale factor per state component (model -> SI), for z of dimension 6 + joints.
  StateVectorXd state_scale(int state_dim) const {
    StateVectorXd s = StateVectorXd::Ones(state_dim);
    const double linear_momentum = kilograms_per_unit * metres_per_unit / seconds_per_unit;
    s[0] = s[1] = metres_per_unit;
    s[3] = s[4] = linear_momentum;
    s[5] = linear_momentum * metres_per_unit;
    return s;
  }
  /// (Inline storage: the control cycle converts every sample without allocating.)
  StateVectorXd state_to_si(const Eigen::Ref<const Eigen::VectorXd>& z) const {
    return z.cwiseProduct(state_scale(static_cast<int>(z.size())));
  }
  StateVectorXd state_from_si(const Eigen::Ref<const Eigen::VectorXd>& z) const {
    return z.cwiseQuotient(state_scale(static_cast<int>(z.size())));
  }
  /// Covariance of z (model units) -> SI: S P S with S = diag(state_scale).
  StateMatrixXd covariance_to_si(const Eigen::Ref<const Eigen::MatrixXd>& p) const {
    const StateVectorXd s = state_scale(static_cast<int>(p.rows()));
    return s.asDiagonal() * p * s.asDiagonal();
  }
  /// Throws std::invalid_argument naming the field if a scale is not finite and > 0.
  void validate() const;
};

}  // namespace anguilla::model
