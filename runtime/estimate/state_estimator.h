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
/// Precisely: the step over (t_prev, t] starts from the shape measured at t_prev and holds
/// u_hold = (u(t_prev) + u(t)) / 2, the mean joint velocity over the interval to O(dt^2)
/// (u(t) alone would lag the joints by dt/2); the first step after reset() holds u(t).
/// At the end of the step the shape is set to the measured r(t). The joints' own noise is
/// propagated too: P += G diag(joint_angle_std^2, joint_velocity_std^2) G^T with
/// G = [F_r F_u] h (the (g, p) rows), the first-order effect of a measurement error held over
/// the step (the velocity error is counted at its full variance, not halved by the
/// average of two samples: consecutive steps share a sample, so its low-frequency part is
/// not averaged out). Q then only needs to cover the model's error.
/// Phi = I + A h + (A h)^2 / 2 with A the (g, p) block of model::state_derivative_and_jacobians at
/// the step's start (hand-derived, exact for both drag laws). An interval longer than kMaxStep (a
/// stalled loop) is split into equal RK4 steps of at most kMaxStep, keeping RK4 inside its
/// stability region (the drag makes the momentum equation stiff near h ~ 0.1-0.2).
///
/// Pose fixes (x, y, theta in the world frame, like the paper's video tracking): a fix
/// stamped in the past (camera latency) is applied at its stamp: the estimator keeps a short
/// history of its states, covariances and inputs, rewinds to the stamp, applies the EKF update
/// (heading innovation wrapped to (-pi, pi]) and re-propagates to now through the stored
/// inputs. A fix whose Mahalanobis distance d^2 = nu^T S^-1 nu exceeds `outlier_gate` is
/// rejected as an outlier; one older than the history or newer than now is rejected too.
/// Rejected fixes never touch the estimate; every outcome is counted.
/// The update is the Joseph form with H selecting (x, y, theta) and
/// R = diag(fix_position_std^2, fix_position_std^2, fix_heading_std^2); the heading state
/// stays continuous (it counts whole turns), only the innovation is wrapped. A fix stamped
/// inside a control period is applied exactly at its stamp (the period's held input is
/// integrated up to the stamp and on from it). Accepted fixes are kept with the history:
/// a later, older fix rewinds past them and the replay applies them again, in stamp order,
/// without gating them a second time. The result is what the filter would have computed had
/// every fix arrived on time.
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

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <vector>

#include <Eigen/Core>

#include "runtime/clock/ring_buffer.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/inline_vectors.h"

namespace anguilla::estimate {

struct EstimatorOptions {
  /// The estimator's model of the water (the plant may differ: that is what Q is for).
  model::DragLaw drag = model::DragLaw::kQuadratic;
  double pose_process_noise = 1e-4;      ///< q_pose [L^2/T or rad^2/T]
  double momentum_process_noise = 1e-2;  ///< q_mom [(momentum)^2/T]
  double fix_position_std = 0.02;        ///< pose fix noise, x and y [L]
  double fix_heading_std = 0.02;         ///< pose fix noise, theta [rad]
  double joint_angle_std = 1e-3;         ///< measured joint angle noise [rad] (shape block)
  double joint_velocity_std = 0.0;       ///< measured joint velocity noise [rad/T]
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
  /// default: a small diagonal, the eel known to be at rest where it was put:
  /// standard deviations kInitialPoseStd on x, y, theta and kInitialMomentumStd on p). Clears
  /// the history, the counts and any queued fix. Throws std::invalid_argument for a wrong
  /// size, a non-finite t or entry (naming it), or a p0 that is not symmetric positive
  /// semi-definite.
  void reset(double t, const Eigen::VectorXd& z0);
  void reset(double t, const Eigen::VectorXd& z0, const Eigen::MatrixXd& p0);

  /// Applies queued fixes, then advances to time t >= time() with the measured joint angles r
  /// and velocities u (shape_dim each). Throws std::invalid_argument for wrong sizes, a
  /// non-finite value (naming it) or t < time().
  /// Allocates nothing once its history has filled (the control cycle calls it).
  void propagate(double t, const Eigen::Ref<const Eigen::VectorXd>& r,
                 const Eigen::Ref<const Eigen::VectorXd>& u);

  /// Applies a fix now (this thread); see the file comment. `pose` = (x [L], y [L],
  /// theta [rad], any branch) in the world frame, stamped t_fix [T]. A non-finite stamp or
  /// pose is counted kNotFinite, never thrown.
  FixOutcome apply_fix(double t_fix, const Eigen::Vector3d& pose);
  /// Queues a fix for the next propagate(); any thread. propagate() applies the queue
  /// oldest stamp first.
  void submit_fix(double t_fix, const Eigen::Vector3d& pose);

  /// Makes room for the history of propagate() calls `interval` [T] apart, so that the
  /// history never grows (and moves) while the control loop runs. Throws for interval <= 0.
  void reserve_history(double interval);

  double time() const;
  /// z = (g, p, r) at time().
  model::StateVectorXd state() const;
  /// state_dim x state_dim: the (g, p) block from the filter, the shape block diagonal.
  model::StateMatrixXd covariance() const;
  /// A NaN in the state or covariance, or the covariance trace above divergence_trace.
  bool diverged() const;
  EstimatorCounts counts() const;
  const model::EelParameters& parameters() const { return params_; }

  /// Longest RK4 step [T]; longer intervals are split (file comment).
  static constexpr double kMaxStep = 0.02;
  /// Default initial standard deviations of reset(t, z0): pose [L, rad], momentum.
  static constexpr double kInitialPoseStd = 0.01;
  static constexpr double kInitialMomentumStd = 1e-3;

 private:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;
  using Shape = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, model::kMaxLinks - 1, 1>;

  /// The filter at time t: (g, p), its covariance, the shape at t.
  struct Belief {
    double t = 0.0;
    Vector6 x = Vector6::Zero();
    Matrix6 p = Matrix6::Zero();
    Shape r;
  };
  /// One propagate() interval (previous step's t, t]: what it saw and where it ended.
  struct Step {
    Belief after;         ///< at t, with every accepted fix stamped up to t
    Shape u_hold;         ///< joint velocities held over the interval
    Shape r_measured;     ///< measured at t; the shape is set to it at the end
    Shape u_measured;     ///< measured at t; half of the next interval's u_hold
    bool velocity_known;  ///< false for the reset step (no velocity measured yet)
  };
  struct Fix {
    double t;
    Eigen::Vector3d pose;
  };

  /// Advances b by h >= 0 with u held (split at kMaxStep), covariance included. `interval`
  /// is the whole step's length (h is a part of it when a fix splits the step): the joint
  /// noise term is scaled by h * interval so that the parts add up to the whole step's.
  void advance(Belief& b, const Shape& u, double h, double interval);
  /// The gate's Mahalanobis distance of `pose` against b (infinite when S is not SPD).
  double mahalanobis2(const Belief& b, const Eigen::Vector3d& pose) const;
  /// The Joseph-form update of b by an accepted fix.
  void update(Belief& b, const Eigen::Vector3d& pose) const;
  /// The belief at t_fix inside step i's interval (i >= 1), with the accepted fixes up to it.
  Belief belief_inside(std::size_t i, double t_fix);
  /// Re-runs steps i.. to now from step i-1's belief through the stored inputs and fixes.
  void replay_from(std::size_t i);
  /// Drops steps and fixes older than needed to apply a fix `history` old.
  void prune();
  void drain_queue();

  model::EelParameters params_;
  EstimatorOptions options_;
  Matrix6 q_ = Matrix6::Zero();  ///< process noise density
  /// (angle, velocity) variances per joint, 2 s entries.
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 2 * (model::kMaxLinks - 1), 1> joint_var_;
  Eigen::Matrix3d r_fix_;     ///< fix noise covariance
  RingBuffer<Step> history_;  ///< oldest first; back() is now
  RingBuffer<Fix> accepted_;  ///< accepted fixes still in the history, by stamp
  EstimatorCounts counts_;
  Eigen::MatrixXd f_z_, f_u_;  ///< Jacobian scratch (sized once)
  /// [F_r F_u] restricted to the (g, p) rows: the joint noise's input matrix.
  Eigen::Matrix<double, 6, Eigen::Dynamic, 0, 6, 2 * (model::kMaxLinks - 1)> g_;
  mutable std::mutex queue_mutex_;  ///< guards queue_
  std::vector<Fix> queue_;          ///< submit_fix()'s fixes, for the next propagate()
  std::vector<Fix> draining_;       ///< drain_queue()'s copy of queue_ (capacity kept)
};

}  // namespace anguilla::estimate
