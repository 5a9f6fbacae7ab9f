#pragma once
/// \file
/// SetpointTimeline: the joint setpoints r(t) and their velocities u(t) over time, as a list of
/// segments played back to back: one-period gaits (closed form, fourier_basis.h), smooth moves
/// between two shapes, and holds. The control loop samples it every period; the executor
/// appends segments ahead of time and predicts the body's motion along it.
///
/// Continuity, by construction:
/// - position: a segment starts where the previous one ends (a gait's r(0) is the previous
///   segment's end shape; a move starts at the current setpoint);
/// - velocity: when a segment starts with a velocity other than the previous segment's end
///   velocity (a new gait's u(0) differs from the last one's u(T); a hold after a gait), a
///   cubic Hermite correction delta(tau) = du tau_b s (1 - s)^2, s = tau / tau_b, is added over
///   tau_b = min(blend_time, half the segment): delta(0) = 0, delta'(0) = du,
///   delta(tau_b) = delta'(tau_b) = 0, peak |delta| = 4/27 du tau_b, peak acceleration
///   4 du / tau_b. The setpoint velocity is therefore continuous at every change; what is left
///   at a change is one control period's worth of acceleration (measured by the control loop).
/// Times are SI seconds on the control loop's clock; angles rad, velocities rad/s. A gait
/// (model units) is sampled at model time (t - t0) / seconds_per_unit.
/// Past the last segment the timeline holds its final shape.
///
/// Example:
///   SetpointTimeline tl(r_now, t_now, units);
///   double t1 = tl.append_move(shape0, 1.2);         // returns the move's end time
///   tl.append_gait(plan.gait);                        // starts at t1, from shape0
///   JointSetpoint s = tl.sample(t);

#include <deque>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "runtime/gait/gait.h"
#include "runtime/model/units.h"

namespace anguilla::control {

/// Inline storage: sample() allocates nothing (it runs every control cycle).
struct JointSetpoint {
  model::JointVector position;  ///< [rad]
  model::JointVector velocity;  ///< [rad/s]
};

class SetpointTimeline {
 public:
  /// Holds `shape` from time t.
  SetpointTimeline(const Eigen::VectorXd& shape, double t, const model::Units& units,
                   double blend_time = 0.5);

  /// Appends a gait after the last segment, starting from its end shape, at `start` (default:
  /// the last segment's end; required when the last segment is an open-ended hold, which is
  /// cut there). Returns its end time.
  double append_gait(const gait::Gait& gait, std::optional<double> start = std::nullopt);
  /// Appends a move to `shape` lasting `duration` s (raised-cosine profile: peak velocity
  /// pi |dr| / (2 duration), peak acceleration pi^2 |dr| / (2 duration^2)). Returns its end.
  double append_move(const Eigen::VectorXd& shape, double duration,
                     std::optional<double> start = std::nullopt);
  /// Appends a hold of the end shape for `duration` s (infinity: open-ended).
  double append_hold(double duration, std::optional<double> start = std::nullopt);
  /// Drops every segment after time t and holds the setpoint sampled at t from then on
  /// (velocity blended to zero). Used by pause, stop and faults.
  void hold_at(double t);
  /// Drops the segments that end before t (the loop calls this as time passes).
  void prune(double t);

  JointSetpoint sample(double t) const;
  /// End time of the last segment (the time from which the final shape is held); infinite when
  /// the last segment is an open-ended hold.
  double end_time() const;
  /// The shape at the end of the last segment.
  Eigen::VectorXd end_shape() const;
  /// Start time of the segment active at t, and whether a gait is active at t.
  double segment_start(double t) const;
  bool gait_active(double t) const;
  /// The duration of a move from `from` to `to` that keeps its peak velocity at
  /// `velocity_fraction` of max_velocity and its acceleration below max_acceleration,
  /// at least min_duration.
  static double move_duration(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                              double max_velocity, double max_acceleration,
                              double velocity_fraction = 0.5, double min_duration = 0.3);

 private:
  enum class Kind { kGait, kMove, kHold };
  struct Segment {
    Kind kind = Kind::kHold;
    double t0 = 0.0, t1 = 0.0;  ///< [t0, t1); t1 may be infinite for a hold
    Eigen::VectorXd r0, r1;     ///< start shape; move target
    gait::Gait gait;
    Eigen::VectorXd blend_du;  ///< velocity correction at the start (size 0: none)
    double blend_tau = 0.0;
  };
  JointSetpoint sample_segment(const Segment& s, double t, bool with_blend) const;
  void push(Segment s, std::optional<double> start);
  const Segment* active(double t) const;

  model::Units units_;
  double blend_time_;
  std::deque<Segment> segments_;
};

}  // namespace anguilla::control
