#pragma once
/// \file
/// SimulatedTracker: the external pose tracker of `--sim`, a video camera looking at the
/// tank (like the paper's video tracking of REEL II). It samples the ground-truth body pose
/// at `rate_hz`, adds seeded Gaussian noise, and delivers each fix `latency` after its stamp
/// (the camera pipeline's delay). Pure: no DDS; the app publishes the fixes on the bus and
/// the state estimator applies them at their stamps.
///
/// Units are the caller's (model units in the app: lengths in L, times in T, angles in rad).
/// A fix's heading is wrapped to (-pi, pi], as a camera reports it, whatever the number of
/// turns of the truth.
///
/// Timing: the first observe() captures a fix; after that one is due every 1 / rate_hz,
/// counted from the first capture (not accumulated, so 5 Hz at a 5 ms control period is
/// exactly every 40th call). A fix is stamped with the observe() time that captured it and
/// arrives at stamp + latency. If observe() is called less often than the rate, each call
/// captures at most one fix.
///
/// Example (every control period):
///   SimulatedTracker tracker(TrackerOptions{});        // 5 Hz, sigma 0.02, 100 ms late
///   tracker.observe(t, eel.pose());
///   for (const TrackedFix& f : tracker.take_due(t)) estimator.submit_fix(f.stamp, ...);

#include <cstdint>
#include <optional>
#include <random>
#include <vector>

#include "drivers/sim/simulated_eel.h"
#include "runtime/clock/ring_buffer.h"

namespace anguilla::sim {

struct TrackerOptions {
  double rate_hz = 5.0;        ///< fixes per time unit [1/T; Hz at 1 s per T]; 0 = none
  double position_std = 0.02;  ///< noise on x and y [L]
  double heading_std = 0.02;   ///< noise on theta [rad]
  double latency = 0.1;        ///< a fix stamped t arrives at t + latency [T]
  std::uint64_t seed = 1;      ///< noise draws: the same seed gives the same fixes
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

/// One pose fix: the noisy pose at `stamp`, delivered from `arrival` = stamp + latency on.
struct TrackedFix {
  double stamp = 0.0;
  double arrival = 0.0;
  BodyPose pose;  ///< world frame; theta in (-pi, pi]
};

class SimulatedTracker {
 public:
  /// Throws std::invalid_argument for invalid options.
  explicit SimulatedTracker(const TrackerOptions& options);

  /// The truth at time t (non-decreasing between calls); captures a fix if one is due.
  /// Throws std::invalid_argument for a non-finite t or pose, or t before the last call.
  void observe(double t, const BodyPose& truth);
  /// The fixes that have arrived by `now` (arrival <= now), oldest first; each is returned
  /// once.
  std::vector<TrackedFix> take_due(double now);
  /// The oldest fix that has arrived by `now`, if any (take_due one at a time, allocating
  /// nothing: the control cycle's way).
  std::optional<TrackedFix> pop_due(double now);

  /// Fixes captured so far (delivered or in flight).
  std::uint64_t captured() const { return captured_; }
  const TrackerOptions& options() const { return options_; }

 private:
  TrackerOptions options_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  RingBuffer<TrackedFix> in_flight_;
  bool started_ = false;
  double first_ = 0.0;      ///< stamp of the first fix
  std::uint64_t next_ = 0;  ///< index of the next due fix: due at first_ + next_ / rate
  double last_t_ = 0.0;
  std::uint64_t captured_ = 0;
};

}  // namespace anguilla::sim
