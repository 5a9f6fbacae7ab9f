// The estimator's pose fixes: with a SimulatedTracker (5 Hz, sigma 0.02, 100 ms late) on a
// SimulatedEel plant, the error against the truth stays within the filter's own covariance and
// below the fix noise; a late fix ends where an on-time one does; fixes inside a period and out
// of order; the heading wrap; outliers, too-old, future and non-finite fixes; threads.
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <thread>

#include <gtest/gtest.h>

#include "runtime/estimate/state_estimator.h"
#include "tests/support/estimator_run.h"
#include "tests/support/swim_scenario.h"

namespace anguilla::estimate {
namespace {

using testing::run_estimator;
using testing::SwimScenario;
using testing::SwimScenarioOptions;
constexpr double kPeriod = 6.283185307179586;
constexpr double kSigma = 0.02;  // tracker and filter: x, y [L] and theta [rad]

SwimScenarioOptions noisy_joints(gait::Primitive primitive = gait::Primitive::kForward) {
  SwimScenarioOptions s;
  s.primitive = primitive;
  s.angle_noise = 1e-3;
  s.velocity_noise = 1e-2;
  return s;
}

EstimatorOptions filter_options() {
  EstimatorOptions o;
  o.joint_velocity_std = 1e-2;
  return o;
}

// NEES-style consistency and a bound from the fix noise, after the first period (burn-in).
// - Each sample's position NEES e^T P^-1 e below chi-square(2 dof) at p = 1e-4 (18.42), and
//   the mean in [0.5, 3] (a consistent filter gives 2; without fixes reaching the state it
//   is ~0.01, an overconfident one is far above).
// - RMS error per axis below sigma / sqrt(2), the error of the mean of two independent fixes:
//   the filter sees a fix every 0.2 T and drifts by ~0.004 L between two (well under sigma),
//   so it must average at least two. Measured 0.008 L (and 0.024 L without fixes).
TEST(StateEstimatorFixes, ErrorStaysWithinTheFilterCovarianceAndBelowTheFixNoise) {
  const auto run = run_estimator(noisy_joints(), filter_options(), 10.0, sim::TrackerOptions{});
  const double burn_in = kPeriod;
  std::printf(
      "[ fixes ] 5 Hz, sigma %.2f, 100 ms late: rms %.4f L per axis, max %.4f L,"
      " heading rms %.4f rad, NEES mean %.2f max %.2f; applied %llu (late %llu),"
      " outliers %llu\n",
      kSigma, run.position_rms_per_axis(burn_in), run.max_position_error(burn_in),
      run.heading_rms(burn_in), run.mean_nees(burn_in), run.max_nees(burn_in),
      static_cast<unsigned long long>(run.counts.fixes_applied),
      static_cast<unsigned long long>(run.counts.fixes_late),
      static_cast<unsigned long long>(run.counts.fixes_outlier));
  EXPECT_LT(run.max_nees(burn_in), 18.42);
  EXPECT_GT(run.mean_nees(burn_in), 0.5);
  EXPECT_LT(run.mean_nees(burn_in), 3.0);
  EXPECT_LT(run.position_rms_per_axis(burn_in), kSigma / std::sqrt(2.0));
  EXPECT_LT(run.heading_rms(burn_in), kSigma / std::sqrt(2.0));
  // 10 periods at 5 Hz: 315 fixes captured, the last 20 periods' ones still in flight.
  EXPECT_GE(run.counts.fixes_applied, 300u);
  EXPECT_EQ(run.counts.fixes_late, run.counts.fixes_applied);
  EXPECT_LE(run.counts.fixes_outlier, 3u);  // p = 0.001 gate: ~0.3 expected by chance
}

// Two estimators on one plant and one noise sequence: one gets each fix at its stamp, the
// other 100 ms later (rewind, update at the stamp, replay). Once a late fix is in, the two
// estimates are the same (the replay redoes the same arithmetic: measured 0); only the 0.1 T
// windows before arrival differ, so the RMS errors agree within 10%. A run that applies the
// late fixes as if taken on arrival, and one without fixes, are printed for contrast.
TEST(StateEstimatorFixes, DelayedFixImprovesAsMuchAsAnOnTimeOne) {
  SwimScenario swim(noisy_joints());
  sim::TrackerOptions on_time_camera, late_camera;
  on_time_camera.latency = 0.0;
  late_camera.latency = 0.1;
  sim::SimulatedTracker on_time_tracker(on_time_camera), late_tracker(late_camera),
      naive_tracker(late_camera);
  const model::EelParameters params = noisy_joints().plant;
  StateEstimator on_time(params, filter_options()), late(params, filter_options()),
      naive(params, filter_options()), none(params, filter_options());
  for (StateEstimator* e : {&on_time, &late, &naive, &none}) e->reset(0.0, swim.initial_state());
  for (auto* t : {&on_time_tracker, &late_tracker, &naive_tracker}) t->observe(0.0, swim.truth());
  double sum[4] = {0, 0, 0, 0};
  int samples = 0;
  double worst_gap_after_arrival = 0.0;
  int arrivals = 0;
  for (int k = 0; k < swim.steps_for(10.0); ++k) {
    swim.step();
    const double now = swim.time();
    for (const auto& f : on_time_tracker.take_due(now))
      on_time.submit_fix(f.stamp, Eigen::Vector3d(f.pose.x, f.pose.y, f.pose.theta));
    const auto arrived = late_tracker.take_due(now);
    for (const auto& f : arrived)
      late.submit_fix(f.stamp, Eigen::Vector3d(f.pose.x, f.pose.y, f.pose.theta));
    for (const auto& f : naive_tracker.take_due(now))  // stamped on arrival: no rewind
      naive.submit_fix(std::min(f.arrival, naive.time()),
                       Eigen::Vector3d(f.pose.x, f.pose.y, f.pose.theta));
    for (StateEstimator* e : {&on_time, &late, &naive, &none})
      e->propagate(now, swim.measured_angles(), swim.measured_velocities());
    for (auto* t : {&on_time_tracker, &late_tracker, &naive_tracker}) t->observe(now, swim.truth());
    if (!arrived.empty()) {
      ++arrivals;
      worst_gap_after_arrival =
          std::max(worst_gap_after_arrival, (late.state() - on_time.state()).norm());
      worst_gap_after_arrival =
          std::max(worst_gap_after_arrival, (late.covariance() - on_time.covariance()).norm());
    }
    if (now < kPeriod) continue;
    const Eigen::Vector2d truth(swim.truth().x, swim.truth().y);
    int i = 0;
    for (StateEstimator* e : {&on_time, &late, &naive, &none})
      sum[i++] += (e->state().head<2>() - truth).squaredNorm();
    ++samples;
  }
  double rms[4];
  for (int i = 0; i < 4; ++i) rms[i] = std::sqrt(sum[i] / (2.0 * samples));
  std::printf(
      "[ late fixes ] rms per axis: on time %.4f, 100 ms late at stamp %.4f (ratio"
      " %.3f), late as if new %.4f, no fixes %.4f L; after %d arrivals late == on time"
      " to %.3g\n",
      rms[0], rms[1], rms[1] / rms[0], rms[2], rms[3], arrivals, worst_gap_after_arrival);
  EXPECT_GT(arrivals, 300);
  EXPECT_LT(worst_gap_after_arrival, 1e-12);
  EXPECT_LT(rms[1] / rms[0], 1.10);
  EXPECT_LT(rms[1], 0.6 * rms[3]);  // and the fixes did improve the estimate
  EXPECT_EQ(late.counts().fixes_late, late.counts().fixes_applied);
  EXPECT_EQ(on_time.counts().fixes_late, 0u);
}

// A fix stamped inside a control period is applied at its stamp: with a constant joint
// velocity (so the held input is exact on any split), an estimator that propagates to the
// stamp and takes the fix there ends where one taking it late (after the period) does.
TEST(StateEstimatorFixes, FixInsideAControlPeriodIsAppliedAtItsStamp) {
  const model::EelParameters params = sim::default_plant_parameters();
  EstimatorOptions options;
  options.joint_angle_std = 0.0;
  const Eigen::VectorXd u = Eigen::Vector4d(0.4, -0.3, 0.5, 0.2);
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(10);
  z0.segment<3>(3) << 0.5, -0.4, 0.2;
  const auto r = [&](double t) { return Eigen::VectorXd(z0.tail(4) + t * u); };
  StateEstimator split(params, options), late(params, options);
  for (StateEstimator* e : {&split, &late}) {
    e->reset(0.0, z0);
    e->propagate(0.0, r(0.0), u);
    for (int k = 1; k <= 10; ++k) e->propagate(0.005 * k, r(0.005 * k), u);
  }
  const double stamp = 0.052;  // 0.4 of the way into the 11th period
  const Eigen::Vector3d pose = split.state().head<3>() + Eigen::Vector3d(0.015, -0.01, 0.01);
  split.propagate(stamp, r(stamp), u);
  EXPECT_EQ(split.apply_fix(stamp, pose), FixOutcome::kApplied);
  for (StateEstimator* e : {&split, &late})
    for (int k = 11; k <= 20; ++k) e->propagate(0.005 * k, r(0.005 * k), u);
  EXPECT_EQ(late.apply_fix(stamp, pose), FixOutcome::kApplied);
  EXPECT_EQ(late.counts().fixes_late, 1u);
  EXPECT_EQ(split.counts().fixes_late, 0u);
  EXPECT_LT((split.state() - late.state()).norm(), 1e-12);
  EXPECT_LT((split.covariance() - late.covariance()).norm(), 1e-12);
  // And the fix did move it: it is not the estimate of one never fixed.
  StateEstimator unfixed(params, options);
  unfixed.reset(0.0, z0);
  unfixed.propagate(0.0, r(0.0), u);
  for (int k = 1; k <= 20; ++k) unfixed.propagate(0.005 * k, r(0.005 * k), u);
  EXPECT_GT((late.state() - unfixed.state()).norm(), 1e-3);
}

// A small helper world for the micro tests: the plant swimming, an estimator fed every period.
struct Swimming {
  SwimScenario swim{noisy_joints()};
  StateEstimator est{sim::default_plant_parameters(), filter_options()};
  Swimming() { est.reset(0.0, swim.initial_state()); }
  void periods(double n) {
    for (int k = 0; k < swim.steps_for(n); ++k) {
      swim.step();
      est.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
    }
  }
  Eigen::Vector3d truth() const {
    return Eigen::Vector3d(swim.truth().x, swim.truth().y, swim.truth().theta);
  }
};

// Two late fixes applied in reverse order (the older rewinds past the newer, which the replay
// applies again) give what applying them in stamp order on time gives.
TEST(StateEstimatorFixes, OutOfOrderFixesEndWhereInOrderOnesDo) {
  Swimming in_order, reversed;
  in_order.periods(1.0);
  reversed.periods(1.0);
  const Eigen::Vector3d offset_a(0.01, -0.02, 0.01), offset_b(-0.015, 0.01, -0.02);
  Eigen::Vector3d pose_a, pose_b;
  double t_a = 0.0, t_b = 0.0;
  for (int k = 0; k < 40; ++k) {
    for (Swimming* s : {&in_order, &reversed}) s->periods(0.005 / kPeriod);
    if (k == 5) {
      t_a = in_order.est.time();
      pose_a = in_order.truth() + offset_a;
      EXPECT_EQ(in_order.est.apply_fix(t_a, pose_a), FixOutcome::kApplied);
    }
    if (k == 25) {
      t_b = in_order.est.time();
      pose_b = in_order.truth() + offset_b;
      EXPECT_EQ(in_order.est.apply_fix(t_b, pose_b), FixOutcome::kApplied);
    }
  }
  EXPECT_EQ(in_order.est.time(), reversed.est.time());
  EXPECT_EQ(reversed.est.apply_fix(t_b, pose_b), FixOutcome::kApplied);
  EXPECT_EQ(reversed.est.apply_fix(t_a, pose_a), FixOutcome::kApplied);
  EXPECT_LT((in_order.est.state() - reversed.est.state()).norm(), 1e-12);
  EXPECT_LT((in_order.est.covariance() - reversed.est.covariance()).norm(), 1e-12);
  EXPECT_EQ(reversed.est.counts().fixes_late, 2u);
}

// The turn wave turns the eel ~-0.57 rad per period, past -pi within ten periods; the tracker
// reports headings in (-pi, pi] like a camera, the estimate's heading is continuous. Only the
// wrapped innovation keeps the fixes inside the gate.
TEST(StateEstimatorFixes, HeadingInnovationIsWrappedWhileTurning) {
  const auto run = run_estimator(noisy_joints(gait::Primitive::kTurn), filter_options(), 10.0,
                                 sim::TrackerOptions{});
  std::printf(
      "[ turn ] true heading down to %.2f rad; heading rms %.4f rad, position rms %.4f"
      " L; outliers %llu of %llu\n",
      run.truth_heading_min, run.heading_rms(kPeriod), run.position_rms_per_axis(kPeriod),
      static_cast<unsigned long long>(run.counts.fixes_outlier),
      static_cast<unsigned long long>(run.counts.fixes_applied + run.counts.fixes_outlier));
  EXPECT_LT(run.truth_heading_min, -std::numbers::pi - 1.0);
  EXPECT_LE(run.counts.fixes_outlier, 3u);
  EXPECT_LT(run.heading_rms(kPeriod), kSigma / std::sqrt(2.0));
  EXPECT_LT(run.position_rms_per_axis(kPeriod), kSigma / std::sqrt(2.0));
}

TEST(StateEstimatorRejection, OutlierIsRejectedCountedAndLeavesTheStateBitIdentical) {
  Swimming w;
  w.periods(1.0);
  const Eigen::VectorXd z = w.est.state();
  const Eigen::MatrixXd p = w.est.covariance();
  const double now = w.est.time();
  EXPECT_EQ(w.est.apply_fix(now, w.truth() + Eigen::Vector3d(1.0, 0.0, 0.0)), FixOutcome::kOutlier);
  EXPECT_EQ(w.est.apply_fix(now - 0.05, w.truth() + Eigen::Vector3d(0.0, -1.0, 0.0)),
            FixOutcome::kOutlier);  // a late one: rewound, gated at its stamp, dropped
  EXPECT_EQ(w.est.apply_fix(now, w.truth() + Eigen::Vector3d(0.0, 0.0, 1.0)),
            FixOutcome::kOutlier);  // right place, heading 1 rad off
  EXPECT_TRUE(w.est.state() == z);
  EXPECT_TRUE(w.est.covariance() == p);
  EXPECT_EQ(w.est.counts().fixes_outlier, 3u);
  EXPECT_EQ(w.est.counts().fixes_rejected(), 3u);
  EXPECT_EQ(w.est.counts().fixes_applied, 0u);
  // The gate is not shut: a good fix, its heading given on another branch (+6 pi), applies.
  EXPECT_EQ(w.est.apply_fix(now, w.truth() + Eigen::Vector3d(0.005, 0.0, 6.0 * std::numbers::pi)),
            FixOutcome::kApplied);
  EXPECT_LT(std::abs(w.est.state()[2] - w.truth()[2]), 0.05);
  EXPECT_EQ(w.est.counts().fixes_applied, 1u);
}

TEST(StateEstimatorRejection, TooOldAndFutureFixesAreRejectedAndCounted) {
  Swimming w;
  w.periods(0.5);  // ~3.1 T, more than the 2 T history
  const Eigen::VectorXd z = w.est.state();
  const Eigen::MatrixXd p = w.est.covariance();
  const double now = w.est.time();
  EXPECT_EQ(w.est.apply_fix(now - 2.1, w.truth()), FixOutcome::kTooOld);
  EXPECT_EQ(w.est.apply_fix(-1.0, w.truth()), FixOutcome::kTooOld);  // before the reset
  EXPECT_EQ(w.est.apply_fix(now + 1e-3, w.truth()), FixOutcome::kFromFuture);
  EXPECT_TRUE(w.est.state() == z);
  EXPECT_TRUE(w.est.covariance() == p);
  const EstimatorCounts c = w.est.counts();
  EXPECT_EQ(c.fixes_too_old, 2u);
  EXPECT_EQ(c.fixes_from_future, 1u);
  EXPECT_EQ(c.fixes_rejected(), 3u);
  // Within the history: applied, however late (1.9 T back: the truth there, from a second
  // plant run on the same noise).
  SwimScenario replay(noisy_joints());
  for (int k = 0; k < replay.steps_for(0.5) - 380; ++k) replay.step();
  const double stamp = replay.time();
  EXPECT_NEAR(stamp, now - 1.9, 1e-9);
  EXPECT_EQ(w.est.apply_fix(
                stamp, Eigen::Vector3d(replay.truth().x, replay.truth().y, replay.truth().theta)),
            FixOutcome::kApplied);
  EXPECT_EQ(w.est.counts().fixes_late, 1u);
}

TEST(StateEstimatorRejection, NonFiniteFixIsCountedNotThrown) {
  Swimming w;
  w.periods(0.1);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double now = w.est.time();
  EXPECT_EQ(w.est.apply_fix(nan, w.truth()), FixOutcome::kNotFinite);
  EXPECT_EQ(w.est.apply_fix(now, Eigen::Vector3d(0.0, nan, 0.0)), FixOutcome::kNotFinite);
  w.est.submit_fix(now, Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0.0, 0.0));
  w.est.submit_fix(nan, w.truth());
  EXPECT_NO_THROW(w.periods(0.01));
  EXPECT_EQ(w.est.counts().fixes_not_finite, 4u);
  EXPECT_FALSE(w.est.diverged());
  EXPECT_STREQ(to_string(FixOutcome::kNotFinite), "not finite");
}

// submit_fix from a second thread (the DDS listener) while the control thread propagates:
// every fix is accounted for, and the estimate stays sound.
TEST(StateEstimatorFixes, FixesSubmittedFromAnotherThreadAreAllApplied) {
  const model::EelParameters params = sim::default_plant_parameters();
  StateEstimator est(params, filter_options());
  est.reset(0.0, Eigen::VectorXd::Zero(10));
  const Eigen::VectorXd still = Eigen::VectorXd::Zero(4);
  double t = 0.0;
  for (; t < 1.0 - 1e-9; t += 0.005) est.propagate(t + 0.005, still, still);
  constexpr int kFixes = 1000;
  std::thread listener([&] {
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 0.005);
    for (int i = 0; i < kFixes; ++i)  // stamps in the past, within the history
      est.submit_fix(0.5 + 0.0005 * i, Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  });
  for (int k = 0; k < 100; ++k) {
    t += 0.005;
    est.propagate(t, still, still);
  }
  listener.join();
  est.propagate(t + 0.005, still, still);
  const EstimatorCounts c = est.counts();
  EXPECT_EQ(c.fixes_applied + c.fixes_rejected(), static_cast<std::uint64_t>(kFixes));
  EXPECT_EQ(c.fixes_too_old + c.fixes_from_future + c.fixes_not_finite, 0u);
  EXPECT_GE(c.fixes_applied, static_cast<std::uint64_t>(kFixes - 5));
  EXPECT_FALSE(est.diverged());
  EXPECT_LT(est.state().head<3>().norm(), 0.01);
}

TEST(StateEstimatorFixes, ResetDropsQueuedFixesAndHistory) {
  Swimming w;
  w.periods(0.2);
  w.est.submit_fix(w.est.time(), w.truth());
  w.est.reset(0.0, w.swim.initial_state());
  w.est.propagate(0.005, w.swim.initial_state().tail(4), Eigen::VectorXd::Zero(4));
  EXPECT_EQ(w.est.counts().fixes_applied + w.est.counts().fixes_rejected(), 0u);
  EXPECT_EQ(w.est.counts().propagations, 1u);
}

}  // namespace
}  // namespace anguilla::estimate
