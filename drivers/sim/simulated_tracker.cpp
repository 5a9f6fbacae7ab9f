#include "drivers/sim/simulated_tracker.h"

#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/angles.h"

namespace anguilla::sim {

namespace {

// Slack on "a fix is due" and "a fix has arrived": times built as k * dt round to within a
// few ulps of the nominal instants; 1e-9 T (5 ns at REEL II's scale) absorbs that.
constexpr double kTimeSlack = 1e-9;

}  // namespace

void TrackerOptions::validate() const {
  auto check = [](const char* field, double v) {
    if (!std::isfinite(v) || v < 0.0)
      throw std::invalid_argument(
          fmt::format("tracker option {} = {}: must be finite and >= 0", field, v));
  };
  check("rate_hz", rate_hz);
  check("position_std", position_std);
  check("heading_std", heading_std);
  check("latency", latency);
}

SimulatedTracker::SimulatedTracker(const TrackerOptions& options)
    : options_(options), rng_(options.seed) {
  options_.validate();
}

void SimulatedTracker::observe(double t, const BodyPose& truth) {
  if (!std::isfinite(t))
    throw std::invalid_argument(fmt::format("simulated tracker: time {} is not finite", t));
  if (!std::isfinite(truth.x) || !std::isfinite(truth.y) || !std::isfinite(truth.theta))
    throw std::invalid_argument(fmt::format("simulated tracker: pose ({}, {}, {}) is not finite",
                                            truth.x, truth.y, truth.theta));
  if (started_ && t < last_t_)
    throw std::invalid_argument(
        fmt::format("simulated tracker: time {} is before the previous {}", t, last_t_));
  last_t_ = t;
  if (options_.rate_hz == 0.0) return;
  if (!started_) {
    started_ = true;
    first_ = t;
    next_ = 0;
  }
  const double period = 1.0 / options_.rate_hz;
  if (t + kTimeSlack < first_ + static_cast<double>(next_) * period) return;
  TrackedFix fix;
  fix.stamp = t;
  fix.arrival = t + options_.latency;
  fix.pose.x = truth.x + options_.position_std * normal_(rng_);
  fix.pose.y = truth.y + options_.position_std * normal_(rng_);
  fix.pose.theta = model::wrap_angle(truth.theta + options_.heading_std * normal_(rng_));
  in_flight_.push_back(fix);
  ++captured_;
  // The next due instant after t (one capture per call, however late the call).
  next_ = static_cast<std::uint64_t>(std::floor((t + kTimeSlack - first_) / period)) + 1;
}

std::optional<TrackedFix> SimulatedTracker::pop_due(double now) {
  if (in_flight_.empty() || in_flight_.front().arrival > now + kTimeSlack) return std::nullopt;
  const TrackedFix f = in_flight_.front();
  in_flight_.pop_front();
  return f;
}

std::vector<TrackedFix> SimulatedTracker::take_due(double now) {
  std::vector<TrackedFix> due;
  while (const auto f = pop_due(now)) due.push_back(*f);
  return due;
}

}  // namespace anguilla::sim
