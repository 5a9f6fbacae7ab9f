#include "runtime/control/setpoint_timeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::control {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

SetpointTimeline::SetpointTimeline(const Eigen::VectorXd& shape, double t,
                                   const model::Units& units, double blend_time)
    : units_(units), blend_time_(blend_time) {
  Segment s;
  s.kind = Kind::kHold;
  s.t0 = t;
  s.t1 = kInf;
  s.r0 = shape;
  segments_.push_back(s);
}

JointSetpoint SetpointTimeline::sample_segment(const Segment& s, double t, bool with_blend) const {
  JointSetpoint out;
  const double tau = std::max(0.0, t - s.t0);
  switch (s.kind) {
    case Kind::kHold:
      out.position = s.r0;
      out.velocity = model::JointVector::Zero(s.r0.size());
      break;
    case Kind::kMove: {
      const double d = s.t1 - s.t0;
      const double x = std::min(1.0, tau / d);
      const model::JointVector dr = s.r1 - s.r0;
      out.position = s.r0 + dr * (0.5 * (1.0 - std::cos(std::numbers::pi * x)));
      if (x >= 1.0)
        out.velocity = model::JointVector::Zero(dr.size());
      else
        out.velocity = dr * (0.5 * std::numbers::pi / d * std::sin(std::numbers::pi * x));
      break;
    }
    case Kind::kGait: {
      const double tm = std::min(units_.time_from_si(tau), s.gait.basis.period());
      out.position = s.gait.shape(s.r0, tm);
      out.velocity = s.gait.velocity(tm) / units_.seconds_per_unit;
      break;
    }
  }
  if (with_blend && s.blend_du.size() > 0 && tau < s.blend_tau) {
    const double x = tau / s.blend_tau;
    out.position += s.blend_du * (s.blend_tau * x * (1.0 - x) * (1.0 - x));
    out.velocity += s.blend_du * ((1.0 - x) * (1.0 - 3.0 * x));
  }
  return out;
}

void SetpointTimeline::push(Segment s, std::optional<double> start) {
  // The previous segment ends where this one starts (an open-ended hold is cut there; a gap
  // after a finite segment is filled with a hold of its end shape).
  if (!std::isfinite(segments_.back().t1) && !start)
    throw std::logic_error(
        "SetpointTimeline: a segment after an open-ended hold needs a start time");
  const double t0 = start.value_or(segments_.back().t1);
  if (std::isfinite(segments_.back().t1) && t0 > segments_.back().t1 + 1e-9) {
    Segment gap;
    gap.kind = Kind::kHold;
    gap.t1 = t0 - segments_.back().t1;
    push(std::move(gap), segments_.back().t1);
  }
  Segment& last = segments_.back();
  if (t0 < last.t0 || (std::isfinite(last.t1) && t0 < last.t1 - 1e-9))
    throw std::logic_error(fmt::format(
        "SetpointTimeline: a segment starting at {:.6f} s does not follow [{:.6f}, {:.6f})", t0,
        last.t0, last.t1));
  const double length = s.t1 - s.t0;
  s.t0 = t0;
  s.t1 = t0 + length;
  last.t1 = t0;
  const JointSetpoint end = sample_segment(last, t0, true);
  s.r0 = end.position;
  const JointSetpoint first = sample_segment(s, s.t0, false);
  const Eigen::VectorXd du = end.velocity - first.velocity;
  if (du.cwiseAbs().maxCoeff() > 1e-12) {
    s.blend_du = du;
    s.blend_tau = s.kind == Kind::kHold ? blend_time_ : std::min(blend_time_, 0.5 * length);
  }
  segments_.push_back(std::move(s));
}

double SetpointTimeline::append_gait(const gait::Gait& gait, std::optional<double> start) {
  Segment s;
  s.kind = Kind::kGait;
  s.t1 = units_.time_to_si(gait.basis.period());
  s.gait = gait;
  push(std::move(s), start);
  return segments_.back().t1;
}

double SetpointTimeline::append_move(const Eigen::VectorXd& shape, double duration,
                                     std::optional<double> start) {
  if (!(duration > 0.0) || !std::isfinite(duration))
    throw std::invalid_argument(fmt::format("move duration {:g} s must be > 0", duration));
  Segment s;
  s.kind = Kind::kMove;
  s.t1 = duration;
  s.r1 = shape;
  push(std::move(s), start);
  return segments_.back().t1;
}

double SetpointTimeline::append_hold(double duration, std::optional<double> start) {
  Segment s;
  s.kind = Kind::kHold;
  s.t1 = duration;
  push(std::move(s), start);
  return segments_.back().t1;
}

void SetpointTimeline::hold_at(double t) {
  while (segments_.size() > 1 && segments_.back().t0 >= t) segments_.pop_back();
  if (std::isfinite(segments_.back().t1) && t > segments_.back().t1) {
    // Past the end, sample() blends the end velocity out like a hold appended at the end;
    // append that hold first, so that the hold below starts from what sample(t) gave (cutting
    // the last segment at t instead would replay its end velocity: a jump).
    Segment end_hold;
    end_hold.kind = Kind::kHold;
    end_hold.t1 = kInf;
    push(std::move(end_hold), segments_.back().t1);
  }
  Segment s;
  s.kind = Kind::kHold;
  s.t1 = kInf;
  const double t0 = std::max(t, segments_.back().t0);
  segments_.back().t1 = kInf;  // cut below, at t0
  push(std::move(s), t0);
}

void SetpointTimeline::prune(double t) {
  // Keep one second of the past so that samples slightly behind `t` stay exact.
  while (segments_.size() > 1 && segments_[1].t0 <= t - 1.0) segments_.pop_front();
}

const SetpointTimeline::Segment* SetpointTimeline::active(double t) const {
  for (auto it = segments_.rbegin(); it != segments_.rend(); ++it)
    if (it->t0 <= t) return &*it;
  return &segments_.front();
}

JointSetpoint SetpointTimeline::sample(double t) const {
  const Segment* s = active(t);
  if (t >= s->t1) {
    // Past the end: hold the final shape, the end velocity blended to zero like a hold
    // segment appended there would (push()).
    JointSetpoint out = sample_segment(*s, s->t1, true);
    const double x = (t - s->t1) / blend_time_;
    if (x < 1.0) {
      out.position += out.velocity * (blend_time_ * x * (1.0 - x) * (1.0 - x));
      out.velocity *= (1.0 - x) * (1.0 - 3.0 * x);
    } else {
      out.velocity.setZero();
    }
    return out;
  }
  return sample_segment(*s, t, true);
}

double SetpointTimeline::end_time() const { return segments_.back().t1; }

Eigen::VectorXd SetpointTimeline::end_shape() const {
  const Segment& last = segments_.back();
  return sample_segment(last, std::isfinite(last.t1) ? last.t1 : last.t0, true).position;
}

double SetpointTimeline::segment_start(double t) const { return active(t)->t0; }

bool SetpointTimeline::gait_active(double t) const {
  const Segment* s = active(t);
  return s->kind == Kind::kGait && t < s->t1;
}

double SetpointTimeline::move_duration(const Eigen::VectorXd& from, const Eigen::VectorXd& to,
                                       double max_velocity, double max_acceleration,
                                       double velocity_fraction, double min_duration) {
  const double d = (to - from).cwiseAbs().maxCoeff();
  const double by_velocity = std::numbers::pi * d / (2.0 * velocity_fraction * max_velocity);
  const double by_acceleration = std::sqrt(std::numbers::pi * std::numbers::pi * d /
                                           (2.0 * velocity_fraction * max_acceleration));
  return std::max({min_duration, by_velocity, by_acceleration});
}

}  // namespace anguilla::control
