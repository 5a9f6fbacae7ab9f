#include "runtime/mission/dry_run_backend.h"

#include <cmath>

#include "runtime/mission/engine.h"
namespace anguilla::mission {

namespace {

double wrap(double a) {
  a = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  return a <= -M_PI ? a + 2.0 * M_PI : a;
}

}  // namespace

DryRunBackend::DryRunBackend(Options options) : options_(options) {}

void DryRunBackend::forward(double d) {
  // The middle link's frame has x towards the tail: the eel faces theta + pi.
  x_ -= d * std::cos(theta_);
  y_ -= d * std::sin(theta_);
  t_ += std::fabs(d) / options_.speed_m_s;
}

void DryRunBackend::turn(double a) {
  theta_ = wrap(theta_ + a);
  t_ += std::fabs(a) / options_.turn_rate_rad_s;
}

std::uint64_t DryRunBackend::start_motion(const MotionRequest& r) {
  requests_.push_back(r);
  const double t0 = t_;
  switch (r.kind) {
    case MotionKind::kForward:
      forward(r.distance);
      break;
    case MotionKind::kParallel:
      x_ -= r.distance * std::sin(theta_);
      y_ += r.distance * std::cos(theta_);
      t_ += std::fabs(r.distance) / options_.speed_m_s;
      break;
    case MotionKind::kTurn:
      turn(r.angle);
      break;
    case MotionKind::kGoTo: {
      const double dx = r.x - x_, dy = r.y - y_;
      const double distance = std::hypot(dx, dy);
      if (distance > 1e-12) {
        turn(wrap(std::atan2(dy, dx) - (theta_ + M_PI)));  // face the goal (head first)
        forward(distance);
      }
      if (r.heading) turn(wrap(*r.heading - theta_));
      break;
    }
    case MotionKind::kHold:
    case MotionKind::kWait:
      t_ += r.seconds;
      break;
    case MotionKind::kStop:
      break;
  }
  MotionResult result;
  result.ok = true;
  const bool gait =
      r.kind != MotionKind::kHold && r.kind != MotionKind::kWait && r.kind != MotionKind::kStop;
  result.periods =
      r.periods
          ? *r.periods
          : (gait ? std::max(1, static_cast<int>(std::ceil((t_ - t0) / options_.period_s))) : 0);
  last_ = result;
  return next_id_++;
}

std::optional<MotionResult> DryRunBackend::wait_motion(std::uint64_t id, double) {
  if (id + 1 != next_id_) return MotionResult{false, "unknown motion", 0, 0, 0, 0, {}, {}};
  return last_;
}

void DryRunBackend::stop(const std::string&) { ++stops_; }
void DryRunBackend::quick_stop(const std::string&) { ++quick_stops_; }

MissionCheck check_mission(const MissionOptions& options) {
  DryRunBackend dry;
  MissionCheck check;
  check.outcome = run_mission(options, dry);
  check.plan = dry.requests();
  check.end = dry.state();
  return check;
}

EelState DryRunBackend::state() {
  EelState s;
  s.t = t_;
  s.x = x_;
  s.y = y_;
  s.theta = theta_;
  s.shape.assign(static_cast<std::size_t>(options_.joints), 0.0);
  const std::size_t n = 6 + static_cast<std::size_t>(options_.joints);
  s.covariance.assign(n * n, 0.0);
  return s;
}

}  // namespace anguilla::mission
