#include "drivers/sim/simulated_tracker.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "runtime/model/angles.h"

namespace anguilla::sim {
namespace {

constexpr double kControlPeriod = 0.005;  // 200 Hz

// A truth that moves, so that a fix stamped at the wrong time would be visibly off.
BodyPose truth_at(double t) { return BodyPose{0.2 * t, -0.1 * t, 0.3 * t}; }

TEST(SimulatedTracker, RateIsFixesPerTimeUnitCountedFromTheFirst) {
  SimulatedTracker tracker(TrackerOptions{});  // 5 Hz
  int fixes = 0;
  double last_stamp = -1.0;
  for (int k = 0; k <= 2000; ++k) {  // t = 0 .. 10 inclusive
    const double t = k * kControlPeriod;
    tracker.observe(t, truth_at(t));
    for (const TrackedFix& f : tracker.take_due(t)) {
      if (last_stamp >= 0.0) {
        EXPECT_NEAR(f.stamp - last_stamp, 0.2, 1e-9);  // every 40th period exactly
      }
      last_stamp = f.stamp;
      ++fixes;
    }
  }
  // Stamps 0, 0.2, ..., 10.0 are captured (51); the last one arrives at 10.1, after the run.
  EXPECT_EQ(tracker.captured(), 51u);
  EXPECT_EQ(fixes, 50);
}

TEST(SimulatedTracker, AFixArrivesLatencyAfterItsStampAndNotBefore) {
  TrackerOptions options;
  options.latency = 0.1;
  SimulatedTracker tracker(options);
  int checked = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * kControlPeriod;
    tracker.observe(t, truth_at(t));
    for (const TrackedFix& f : tracker.take_due(t)) {
      // Arrives in the first control period at or after stamp + latency.
      EXPECT_GE(t + 1e-9, f.stamp + 0.1);
      EXPECT_LT(t, f.stamp + 0.1 + kControlPeriod - 1e-9);
      EXPECT_DOUBLE_EQ(f.arrival, f.stamp + 0.1);
      ++checked;
    }
  }
  EXPECT_EQ(checked, 10);  // stamps 0 .. 1.8 arrive by t = 2; 2.0 is still in flight
  // Oldest first, each returned once.
  SimulatedTracker burst(TrackerOptions{1000.0, 0.0, 0.0, 0.5, 1});
  for (int k = 0; k < 10; ++k) burst.observe(k * 0.001, truth_at(k * 0.001));
  const auto due = burst.take_due(10.0);
  ASSERT_EQ(due.size(), 10u);
  for (std::size_t i = 1; i < due.size(); ++i) EXPECT_LT(due[i - 1].stamp, due[i].stamp);
  EXPECT_TRUE(burst.take_due(10.0).empty());
  EXPECT_TRUE(burst.take_due(0.4).empty());
}

// Noise statistics over N = 4000 fixes: the sample mean's standard error is sigma / sqrt(N)
// (3.2e-4 at sigma 0.02), the sample variance's relative one sqrt(2 / N) (2.2%); 4 standard
// errors bound each (false alarm ~6e-5 per check).
TEST(SimulatedTracker, NoiseHasTheConfiguredMeanAndSpread) {
  TrackerOptions options;
  options.rate_hz = 200.0;  // one fix per period
  options.latency = 0.0;
  options.position_std = 0.02;
  options.heading_std = 0.05;
  SimulatedTracker tracker(options);
  constexpr int kN = 4000;
  double sum[3] = {0, 0, 0}, sum2[3] = {0, 0, 0};
  int n = 0;
  for (int k = 0; k < kN + 1; ++k) {
    const double t = k * kControlPeriod;
    const BodyPose truth{1.0, -2.0, 3.1};  // heading near pi: the noise wraps it
    tracker.observe(t, truth);
    for (const TrackedFix& f : tracker.take_due(t)) {
      EXPECT_GT(f.pose.theta, -std::numbers::pi);
      EXPECT_LE(f.pose.theta, std::numbers::pi);
      const double e[3] = {f.pose.x - truth.x, f.pose.y - truth.y,
                           model::wrap_angle(f.pose.theta - truth.theta)};
      for (int i = 0; i < 3; ++i) sum[i] += e[i], sum2[i] += e[i] * e[i];
      ++n;
    }
  }
  ASSERT_EQ(n, kN + 1);
  const double sigma[3] = {0.02, 0.02, 0.05};
  for (int i = 0; i < 3; ++i) {
    const double mean = sum[i] / n;
    const double var = sum2[i] / n - mean * mean;
    EXPECT_LT(std::abs(mean), 4.0 * sigma[i] / std::sqrt(n)) << "component " << i;
    EXPECT_LT(std::abs(var / (sigma[i] * sigma[i]) - 1.0), 4.0 * std::sqrt(2.0 / n))
        << "component " << i;
  }
}

TEST(SimulatedTracker, SameSeedSameFixesOtherSeedOthers) {
  auto fixes = [](std::uint64_t seed) {
    TrackerOptions options;
    options.seed = seed;
    SimulatedTracker tracker(options);
    std::vector<TrackedFix> all;
    for (int k = 0; k <= 400; ++k) {
      const double t = k * kControlPeriod;
      tracker.observe(t, truth_at(t));
      for (const TrackedFix& f : tracker.take_due(t)) all.push_back(f);
    }
    return all;
  };
  const auto a = fixes(1), b = fixes(1), c = fixes(2);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  bool any_differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.x, b[i].pose.x);
    EXPECT_EQ(a[i].pose.y, b[i].pose.y);
    EXPECT_EQ(a[i].pose.theta, b[i].pose.theta);
    any_differs = any_differs || a[i].pose.x != c[i].pose.x;
  }
  EXPECT_TRUE(any_differs);
}

TEST(SimulatedTracker, RateZeroMeansNoFixesAndNoNoiseMeansTheTruth) {
  SimulatedTracker off(TrackerOptions{0.0, 0.02, 0.02, 0.1, 1});
  SimulatedTracker exact(TrackerOptions{5.0, 0.0, 0.0, 0.0, 1});
  for (int k = 0; k <= 400; ++k) {
    const double t = k * kControlPeriod;
    off.observe(t, truth_at(t));
    EXPECT_TRUE(off.take_due(t).empty());
    exact.observe(t, truth_at(t));
    for (const TrackedFix& f : exact.take_due(t)) {
      EXPECT_EQ(f.stamp, t);
      EXPECT_EQ(f.pose.x, truth_at(t).x);
      EXPECT_DOUBLE_EQ(f.pose.theta, truth_at(t).theta);
    }
  }
  EXPECT_EQ(off.captured(), 0u);
  EXPECT_EQ(exact.captured(), 11u);
}

TEST(SimulatedTracker, SlowObserverCapturesOneFixPerCall) {
  SimulatedTracker tracker(TrackerOptions{5.0, 0.0, 0.0, 0.0, 1});
  tracker.observe(0.0, truth_at(0.0));
  tracker.observe(1.0, truth_at(1.0));  // five fixes were due; one is taken, stamped 1.0
  tracker.observe(1.1, truth_at(1.1));  // the next is due at 1.2
  tracker.observe(1.2, truth_at(1.2));
  const auto due = tracker.take_due(2.0);
  ASSERT_EQ(due.size(), 3u);
  EXPECT_EQ(due[1].stamp, 1.0);
  EXPECT_EQ(due[2].stamp, 1.2);
}

void expect_invalid(const std::function<void()>& f, const std::string& names) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << names;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(SimulatedTracker, BadInputIsRefusedNamingTheValue) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  expect_invalid(
      [] {
        SimulatedTracker(TrackerOptions{-1.0, 0.02, 0.02, 0.1, 1});
      },
      "rate_hz = -1");
  expect_invalid(
      [&] {
        SimulatedTracker(TrackerOptions{5.0, nan, 0.02, 0.1, 1});
      },
      "position_std = nan");
  expect_invalid(
      [] {
        SimulatedTracker(TrackerOptions{5.0, 0.02, -0.5, 0.1, 1});
      },
      "heading_std = -0.5");
  expect_invalid(
      [] {
        SimulatedTracker(TrackerOptions{5.0, 0.02, 0.02, -0.1, 1});
      },
      "latency = -0.1");
  SimulatedTracker tracker(TrackerOptions{});
  tracker.observe(1.0, truth_at(1.0));
  expect_invalid([&] { tracker.observe(0.5, truth_at(0.5)); }, "time 0.5 is before");
  expect_invalid([&] { tracker.observe(nan, truth_at(1.0)); }, "time nan");
  expect_invalid([&] { tracker.observe(2.0, BodyPose{0.0, nan, 0.0}); }, "pose (0, nan, 0)");
}

}  // namespace
}  // namespace anguilla::sim
