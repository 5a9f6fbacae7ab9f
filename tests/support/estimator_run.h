#pragma once
/// \file
/// estimator_run: a StateEstimator fed by a SwimScenario at the control rate, with an
/// optional SimulatedTracker publishing fixes from the ground truth, the way the app wires
/// them: each period the plant steps, the fixes that have arrived are submitted, the
/// estimator propagates with the measured joints, and the tracker looks at the new truth.
/// Records the pose error against the truth at every period.
///
/// Example:
///   EstimatorRun run = run_estimator(SwimScenarioOptions{}, EstimatorOptions{}, 10.0,
///                                    TrackerOptions{});
///   run.position_rms(1.0 * 2 * pi);    // after the first period

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <optional>
#include <vector>

#include "drivers/sim/simulated_tracker.h"
#include "runtime/estimate/state_estimator.h"
#include "runtime/model/angles.h"
#include "tests/support/swim_scenario.h"

namespace anguilla::testing {

/// One control period's comparison of the estimate with the truth.
struct EstimatorSample {
  double t = 0.0;
  Eigen::Vector2d position_error = Eigen::Vector2d::Zero();  ///< estimate - truth [L]
  double heading_error = 0.0;                                ///< wrapped [rad]
  double position_nees = 0.0;                                ///< e^T P_xy^-1 e (2 dof)
  Eigen::Matrix2d position_covariance = Eigen::Matrix2d::Zero();
  double heading_variance = 0.0;
};

struct EstimatorRun {
  std::vector<EstimatorSample> samples;
  estimate::EstimatorCounts counts;
  Eigen::VectorXd final_state, final_truth;
  Eigen::MatrixXd final_covariance;
  double truth_heading_min = 0.0;  ///< the continuous true heading's range [rad]
  double truth_heading_max = 0.0;

  /// RMS over samples with t >= t_from of one position axis (both axes pooled) [L].
  double position_rms_per_axis(double t_from) const {
    double sum = 0.0;
    int n = 0;
    for (const auto& s : samples)
      if (s.t >= t_from) sum += s.position_error.squaredNorm(), n += 2;
    return std::sqrt(sum / n);
  }
  double heading_rms(double t_from) const {
    double sum = 0.0;
    int n = 0;
    for (const auto& s : samples)
      if (s.t >= t_from) sum += s.heading_error * s.heading_error, ++n;
    return std::sqrt(sum / n);
  }
  double max_position_error(double t_from) const {
    double m = 0.0;
    for (const auto& s : samples)
      if (s.t >= t_from) m = std::max(m, s.position_error.norm());
    return m;
  }
  double mean_nees(double t_from) const {
    double sum = 0.0;
    int n = 0;
    for (const auto& s : samples)
      if (s.t >= t_from) sum += s.position_nees, ++n;
    return sum / n;
  }
  double max_nees(double t_from) const {
    double m = 0.0;
    for (const auto& s : samples)
      if (s.t >= t_from) m = std::max(m, s.position_nees);
    return m;
  }
};

/// Swims `periods` gait periods. `tracker` empty: no fixes. `p0` empty: the estimator's
/// default initial covariance. `after_step(k, estimator, swim)` (optional) runs at the end of
/// every period.
inline EstimatorRun run_estimator(
    const SwimScenarioOptions& scenario, const estimate::EstimatorOptions& options, double periods,
    const std::optional<sim::TrackerOptions>& tracker = std::nullopt,
    const std::optional<Eigen::MatrixXd>& p0 = std::nullopt,
    const std::function<void(int, estimate::StateEstimator&, SwimScenario&)>& after_step = {}) {
  SwimScenario swim(scenario);
  estimate::StateEstimator est(scenario.plant, options);
  if (p0)
    est.reset(0.0, swim.initial_state(), *p0);
  else
    est.reset(0.0, swim.initial_state());
  std::optional<sim::SimulatedTracker> camera;
  if (tracker) {
    camera.emplace(*tracker);
    camera->observe(swim.time(), swim.truth());
  }
  EstimatorRun run;
  const int n = swim.steps_for(periods);
  run.samples.reserve(n);
  for (int k = 0; k < n; ++k) {
    swim.step();
    if (camera)
      for (const sim::TrackedFix& f : camera->take_due(swim.time()))
        est.submit_fix(f.stamp, Eigen::Vector3d(f.pose.x, f.pose.y, f.pose.theta));
    est.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
    if (camera) camera->observe(swim.time(), swim.truth());

    const Eigen::VectorXd z = est.state();
    const Eigen::MatrixXd p = est.covariance();
    const sim::BodyPose truth = swim.truth();
    EstimatorSample s;
    s.t = swim.time();
    s.position_error = Eigen::Vector2d(z[0] - truth.x, z[1] - truth.y);
    s.heading_error = model::wrap_angle(z[2] - truth.theta);
    s.position_covariance = p.topLeftCorner<2, 2>();
    s.heading_variance = p(2, 2);
    s.position_nees = s.position_error.dot(s.position_covariance.ldlt().solve(s.position_error));
    run.samples.push_back(s);
    run.truth_heading_min = std::min(run.truth_heading_min, truth.theta);
    run.truth_heading_max = std::max(run.truth_heading_max, truth.theta);
    if (after_step) after_step(k, est, swim);
  }
  run.counts = est.counts();
  run.final_state = est.state();
  run.final_truth = swim.true_state();
  run.final_covariance = est.covariance();
  return run;
}

}  // namespace anguilla::testing
