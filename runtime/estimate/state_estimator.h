#pragma once
/// \file
/// StateEstimator: the eel's pose g = (x, y, theta) and body momentum p = (px, py, ptheta),
/// with a covariance, from the measured joints and external pose fixes (an EKF).
///
/// Everything here is in the model's units (runtime/model/units.h; the caller converts SI at
/// the edge) and the state layout of eel_parameters.h: z = (x, y, theta, px, py, ptheta, r).
///
/// Propagation: between two propagate() calls the joints' measured angles r and velocities u
/// drive the reduced dynamics (reduced_dynamics.h, with the estimator's own drag law) for the
/// estimated (g, p); one RK4 step per call, u held over the interval. The 6 x 6 covariance
/// of (g, p) follows P <- Phi P Phi^T + Q dt with Phi the step's transition matrix
/// (F_z's (g, p) block) and Q = diag(q_pose, q_pose, q_pose, q_mom, q_mom, q_mom): the
/// process noise stands for the model's error (the plant's drag law, the joints' noise).
/// The shape r is not estimated: it is the measurement itself, and its covariance block is
/// the joint measurement variance.
///
/// Pose fixes (x, y, theta in the world frame, like the paper's video tracking): a fix
/// stamped in the past (camera latency) is applied at its stamp: the estimator keeps a short
/// history of its states, covariances and inputs, rewinds to the stamp, applies the EKF update
/// (heading innovation wrapped to (-pi, pi]) and re-propagates to now through the stored
/// inputs. A fix whose Mahalanobis distance d^2 = nu^T S^-1 nu exceeds `outlier_gate` is
/// rejected as an outlier; one older than the history or newer than now is rejected too.
/// Rejected fixes never touch the estimate; every outcome is counted.
///
/// Threads: propagate(), apply_fix() and the getters belong to one thread (the control
/// loop); submit_fix() may be called from any thread (the DDS listener) and queues the fix
/// for the next propagate().
///
/// Example:
///   StateEstimator est(params, EstimatorOptions{});
///   est.reset(0.0, z0);
///   every control period: est.propagate(t, r_measured, u_measured);
///   on a camera fix:      est.submit_fix(t_stamp, Eigen::Vector3d(x, y, theta));

#include <cstdint>
#include <deque>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "runtime/model/eel_parameters.h"

namespace anguilla::estimate {

struct EstimatorOptions {
  /// The estimator's model of the water (the plant may differ: that is what Q is for).
  model::DragLaw drag = model::DragLaw::kQuadratic;
  double pose_process_noise = 1e-4;      ///< q_pose [L^2/T or rad^2/T]
  double momentum_process_noise = 1e-2;  ///< q_mom [(momentum)^2/T]
  double fix_position_std = 0.02;        ///< pose fix noise, x and y [L]
  double fix_heading_std = 0.02;         ///< pose fix noise, theta [rad]
  double joint_angle_std = 1e-3;         ///< measured joint angle noise [rad] (shape block)
  double outlier_gate = 16.27;           ///< chi-square 3 dof, p = 0.001
  double history = 2.0;                  ///< how far back a fix may be applied [T]
  /// Trace of the (g, p) covariance above which diverged() is true.
  double divergence_trace = 1e6;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

enum class FixOutcome { kApplied, kOutlier, kTooOld, kFromFuture, kNotFinite };
const char* to_string(FixOutcome outcome);

struct EstimatorCounts {
  std::uint64_t propagations = 0;
  std::uint64_t fixes_applied = 0;
  std::uint64_t fixes_late = 0;  ///< applied ones whose stamp was before the latest propagate()
  std::uint64_t fixes_outlier = 0;
  std::uint64_t fixes_too_old = 0;
  std::uint64_t fixes_from_future = 0;
  std::uint64_t fixes_not_finite = 0;
  std::uint64_t fixes_rejected() const {
    return fixes_outlier + fixes_too_old + fixes_from_future + fixes_not_finite;
  }
};

class StateEstimator {
 public:
  /// `params` is the robot's model; its drag law is replaced by options.drag.
  /// Throws std::invalid_argument for invalid parameters or options.
  StateEstimator(const model::EelParameters& params, const EstimatorOptions& options);

  /// Starts at time t with state z0 (state_dim entries) and (g, p) covariance p0 (6 x 6;
  /// default: a small diagonal, the eel known to be at rest where it was put). Clears the
  /// history and any queued fix.
  void reset(double t, const Eigen::VectorXd& z0);
  void reset(double t, const Eigen::VectorXd& z0, const Eigen::MatrixXd& p0);

  /// Applies queued fixes, then advances to time t >= time() with the measured joint angles r
  /// and velocities u (shape_dim each). Throws std::invalid_argument for wrong sizes, a
  /// non-finite value (naming it) or t < time().
  void propagate(double t, const Eigen::VectorXd& r, const Eigen::VectorXd& u);

  /// Applies a fix now (this thread); see the file comment.
  FixOutcome apply_fix(double t_fix, const Eigen::Vector3d& pose);
  /// Queues a fix for the next propagate(); any thread.
  void submit_fix(double t_fix, const Eigen::Vector3d& pose);

  double time() const;
  /// z = (g, p, r) at time().
  Eigen::VectorXd state() const;
  /// state_dim x state_dim: the (g, p) block from the filter, the shape block diagonal.
  Eigen::MatrixXd covariance() const;
  /// A NaN in the state or covariance, or the covariance trace above divergence_trace.
  bool diverged() const;
  EstimatorCounts counts() const;
  const model::EelParameters& parameters() const { return params_; }

 private:
  struct Impl;
  model::EelParameters params_;
  EstimatorOptions options_;
  // Implementation state is the helper's choice; keep it in this class or a pimpl.
};

}  // namespace anguilla::estimate
