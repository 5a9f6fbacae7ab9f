// The executor's step life cycle (executor.h): starting a step, its periods, pause, resume,
// abort and the end of a step.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/control/body_predictor.h"
#include "runtime/control/executor.h"
#include "runtime/control/executor_active.h"
#include "runtime/gait/basis_solver.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::control {

namespace si = model::state_index;

const char* to_string(StepKind kind) {
  switch (kind) {
    case StepKind::kForward:
      return "forward";
    case StepKind::kTurn:
      return "turn";
    case StepKind::kParallel:
      return "parallel";
    case StepKind::kHold:
      return "hold";
    case StepKind::kStop:
      return "stop";
    case StepKind::kDrive:
      return "drive";
  }
  return "?";
}

const char* to_string(StepOutcome outcome) {
  switch (outcome) {
    case StepOutcome::kSucceeded:
      return "succeeded";
    case StepOutcome::kFailed:
      return "failed";
    case StepOutcome::kAborted:
      return "aborted";
  }
  return "?";
}

namespace {

gait::Primitive primitive_of(StepKind kind) {
  switch (kind) {
    case StepKind::kTurn:
      return gait::Primitive::kTurn;
    case StepKind::kParallel:
      return gait::Primitive::kParallel;
    default:
      return gait::Primitive::kForward;
  }
}

/// The wave runs the other way for targets against the primitive's base direction
/// (travelling_wave.h: forward swims head first, turn turns clockwise, parallel goes to -y).
bool reversed(StepKind kind, double amount) {
  return kind == StepKind::kForward ? amount < 0.0 : amount > 0.0;
}

/// The target pose of a step of `amount` from `start` (step.h conventions; the head is -x of
/// the body frame).
Pose2 step_target(StepKind kind, double amount, const Pose2& start) {
  const double c = std::cos(start[2]), s = std::sin(start[2]);
  switch (kind) {
    case StepKind::kForward:
      return {start[0] - amount * c, start[1] - amount * s, start[2]};
    case StepKind::kParallel:
      return {start[0] - amount * s, start[1] + amount * c, start[2]};
    case StepKind::kTurn:
      return {start[0], start[1], gait::wrap_angle(start[2] + amount)};
    default:
      return start;
  }
}

}  // namespace

int default_periods(const model::EelParameters& params, const gait::FourierBasis& basis,
                    const model::Units& units, StepKind kind, double amount, double fraction) {
  if (kind == StepKind::kHold || kind == StepKind::kStop) return 0;
  const gait::TravellingWave wave = gait::travelling_wave(
      params, primitive_of(kind), basis.harmonics(), basis.period(), reversed(kind, amount));
  const Eigen::VectorXd z =
      gait::simulate_gait(params, wave.gait, gait::rest_state(params, wave.shape0));
  const double per_period =
      kind == StepKind::kTurn ? std::abs(z[si::kTheta]) : units.length_to_si(z.head<2>().norm());
  return std::max(1,
                  static_cast<int>(std::ceil(std::abs(amount) / (fraction * per_period) - 1e-9)));
}

sim::TrackerOptions Executor::tracker_options() const {
  // The tracker looks at the simulated body, whose units are the model's.
  const model::Units& u = options_.units;
  sim::TrackerOptions t;
  t.rate_hz = options_.tracker.rate_hz * u.seconds_per_unit;
  t.position_std = u.length_from_si(options_.tracker.position_std);
  t.heading_std = options_.tracker.heading_std;
  t.latency = u.time_from_si(options_.tracker.latency);
  t.seed = options_.tracker.seed;
  return t;
}

void Executor::feed_tracker() {
  if (!tracker_) return;
  const auto truth = joints_.truth();
  if (!truth) return;
  const model::Units& u = options_.units;
  const double tm = u.time_from_si(t_);
  tracker_->observe(tm, *truth);
  while (const auto due = tracker_->pop_due(tm)) {
    const sim::TrackedFix& f = *due;
    const Eigen::Vector3d pose_si(u.length_to_si(f.pose.x), u.length_to_si(f.pose.y), f.pose.theta);
    if (options_.fix_sink) {
      options_.fix_sink(u.time_to_si(f.stamp), pose_si);
    } else {
      estimator_.submit_fix(f.stamp, Eigen::Vector3d(f.pose.x, f.pose.y, f.pose.theta));
    }
  }
}

Executor::PeriodProgress Executor::period_progress(const Active& a) const {
  const int completed = static_cast<int>(
      std::count_if(a.period_ends.begin(), a.period_ends.end(), [&](double e) { return e <= t_; }));
  if (a.started <= completed) return {completed, 0.0};
  return {completed,
          std::clamp((t_ - (a.period_ends[completed] - gait_period_s_)) / gait_period_s_, 0.0, 1.0)};
}

void Executor::take_requests() {
  std::pair<std::uint64_t, StepRequest> next;
  {
    std::lock_guard lock(mutex_);
    if (requests_.empty()) {
      if (status_.state == ExecutorState::kRunning) status_.state = ExecutorState::kIdle;
      if (status_.state == ExecutorState::kStopping && t_ >= timeline_->end_time())
        status_.state = ExecutorState::kIdle;
      return;
    }
    next = std::move(requests_.front());
    requests_.pop_front();
  }
  active_ = std::make_unique<Active>();
  active_->id = next.first;
  active_->request = next.second;
  active_->t_start = t_;
  begin(*active_);
}

void Executor::begin(Active& a) {
  const model::Units& units = options_.units;
  const double t_sp = t_ + period_s_;
  const double start =
      std::isfinite(timeline_->end_time()) ? std::max(t_sp, timeline_->end_time()) : t_sp;
  {
    std::lock_guard lock(mutex_);
    status_.state = ExecutorState::kRunning;
    status_.step = a.id;
    status_.step_label = a.request.label;
    status_.kind = a.request.kind;
    status_.progress = 0.0;
  }
  switch (a.request.kind) {
    case StepKind::kHold:
      a.phase = Active::Phase::kTimed;
      a.t_end = timeline_->append_hold(a.request.amount, start);
      return;
    case StepKind::kDrive:
      begin_drive(a, start);
      return;
    case StepKind::kStop: {
      a.phase = Active::Phase::kTimed;
      const Eigen::VectorXd from = timeline_->sample(start).position;
      const Eigen::VectorXd straight = Eigen::VectorXd::Zero(from.size());
      a.t_end = timeline_->append_move(
          straight,
          SetpointTimeline::move_duration(from, straight, options_.limits.max_velocity,
                                          options_.limits.max_acceleration),
          start);
      return;
    }
    default:
      break;
  }
  // A swimming step: target, periods, the wave's shape, the first period's solve.
  a.phase = Active::Phase::kSwim;
  a.primitive = primitive_of(a.request.kind);
  if (a.completed == 0) {  // not a resume: fix the target now
    Pose2 from = estimate_pose();
    if (options_.open_loop) {
      z_nominal_ =
          predict_state(options_.planning_model, units, *timeline_, z_nominal_, t_nominal_, t_);
      t_nominal_ = t_;
      from = {units.length_to_si(z_nominal_[si::kX]), units.length_to_si(z_nominal_[si::kY]),
              z_nominal_[si::kTheta]};
    }
    a.target = step_target(a.request.kind, a.request.amount, from);
    a.periods = a.request.periods.value_or(default_periods(
        options_.planning_model, gaits_.basis(), units, a.request.kind, a.request.amount));
  }
  a.started = a.completed;
  a.first_period = a.completed;
  // Gaits start from the current shape: the solver finds a gait from any shape (a reshaping
  // move first would itself swim the body, up to a metre between the turn's and the parallel
  // wave's shapes, measured). The first gait starts after start_delay, time for its solve.
  a.next_boundary = timeline_->append_hold(options_.start_delay, start);
  a.first_deadline = a.next_boundary + options_.first_gait_wait;
  schedule_period(a);
}

Eigen::VectorXd Executor::predicted_start(const Active&, double t_start) {
  const model::Units& units = options_.units;
  if (options_.open_loop) {
    z_nominal_ =
        predict_state(options_.planning_model, units, *timeline_, z_nominal_, t_nominal_, t_start);
    t_nominal_ = t_start;
    return z_nominal_;
  }
  return predict_state(estimator_.parameters(), units, *timeline_, estimator_.state(), t_, t_start);
}

gait::GaitQuery Executor::period_query(const Active& a, const Eigen::VectorXd& z0) const {
  const model::Units& u = options_.units;
  const int left = a.periods - a.started;
  gait::GaitQuery q;
  q.primitive = a.primitive;
  q.z0 = z0;
  q.z_target = z0;
  q.z_target.segment<3>(si::kP).setZero();
  const double tx = u.length_from_si(a.target[0]), ty = u.length_from_si(a.target[1]);
  q.z_target[si::kX] = z0[si::kX] + (tx - z0[si::kX]) / left;
  q.z_target[si::kY] = z0[si::kY] + (ty - z0[si::kY]) / left;
  q.z_target[si::kTheta] = z0[si::kTheta] + gait::wrap_angle(a.target[2] - z0[si::kTheta]) / left;
  // Aim off by the model error the previous periods showed (a repeatable miss is taken out).
  const double c = std::cos(z0[si::kTheta]), s = std::sin(z0[si::kTheta]);
  q.z_target[si::kX] -= u.length_from_si(c * a.bias[0] - s * a.bias[1]);
  q.z_target[si::kY] -= u.length_from_si(s * a.bias[0] + c * a.bias[1]);
  q.z_target[si::kTheta] -= a.bias[2];
  q.weights = Eigen::VectorXd::Zero(z0.size());
  q.weights.head<3>().setOnes();
  return q;
}

void Executor::schedule_period(Active& a) {
  const Eigen::VectorXd z0 = predicted_start(a, a.next_boundary);
  a.query = period_query(a, z0);
  // The intended end: the query's target with the feedforward taken back out.
  const model::Units& u = options_.units;
  const double c = std::cos(z0[si::kTheta]), s = std::sin(z0[si::kTheta]);
  a.period_target = {u.length_to_si(a.query.z_target[si::kX]) + c * a.bias[0] - s * a.bias[1],
                     u.length_to_si(a.query.z_target[si::kY]) + s * a.bias[0] + c * a.bias[1],
                     a.query.z_target[si::kTheta] + a.bias[2]};
  a.ticket = gaits_.submit(a.query);
}

void Executor::advance(Active& a) {
  const double t_sp = t_ + period_s_;
  if (a.request.timeout && t_ - a.t_start > *a.request.timeout) {
    timeline_->hold_at(t_sp);
    if (a.ticket) gaits_.cancel(*a.ticket);
    finish(a, StepOutcome::kFailed, fmt::format("timeout after {:g} s", *a.request.timeout));
    return;
  }
  if (a.request.kind == StepKind::kDrive) {
    advance_drive(a);
    return;
  }
  switch (a.phase) {
    case Active::Phase::kPaused:
      take_over_paused();  // a drive step queued behind a paused step runs meanwhile
      return;
    case Active::Phase::kTimed: {
      std::lock_guard lock(mutex_);
      const double span = a.t_end - a.t_start;
      status_.progress = span > 0.0 ? std::clamp((t_ - a.t_start) / span, 0.0, 1.0) : 1.0;
    }
      if (t_ >= a.t_end) finish(a, StepOutcome::kSucceeded, "");
      return;
    case Active::Phase::kSwim:
      break;
  }
  // The next period's gait is needed by the next setpoint: take the solve (stepped: wait for
  // it; real time: whatever is ready, else a fallback).
  if (a.ticket && t_sp >= a.next_boundary - 1e-9) {
    const std::optional<gait::GaitPlan> plan = take_period_plan(a, t_sp);
    if (!plan) return;  // the first gait may still come: the joints are held meanwhile
    a.ticket.reset();
    if (a.started > a.first_period && !options_.open_loop && options_.bias_gain > 0.0) {
      // The previous period ends now: its miss, in the body frame, feeds the next targets.
      const Pose2 now = estimate_pose();
      const double c = std::cos(now[2]), s = std::sin(now[2]);
      const double dx = now[0] - a.playing_target[0], dy = now[1] - a.playing_target[1];
      a.bias[0] += options_.bias_gain * (c * dx + s * dy);
      a.bias[1] += options_.bias_gain * (-s * dx + c * dy);
      a.bias[2] += options_.bias_gain * gait::wrap_angle(now[2] - a.playing_target[2]);
    }
    a.playing_target = a.period_target;
    play_period(a, *plan, a.request.kind);
    if (a.started < a.periods) {
      a.replan_at = a.next_boundary + options_.replan_fraction * gait_period_s_;
      a.next_boundary = a.last_end;
    }
  }
  if (!a.ticket && a.started < a.periods && a.started > a.completed && t_ >= a.replan_at)
    schedule_period(a);
  {
    const PeriodProgress progress = period_progress(a);
    a.completed = progress.completed;
    const double in_period = progress.in_period;
    std::lock_guard lock(mutex_);
    status_.progress = std::clamp((a.completed + in_period) / a.periods, 0.0, 1.0);
  }
  if (a.started == a.periods && !a.ticket && t_ >= a.last_end) {
    const Pose2 where = truth_pose().value_or(estimate_pose());
    const double pos = std::hypot(where[0] - a.target[0], where[1] - a.target[1]);
    const double head = std::abs(gait::wrap_angle(where[2] - a.target[2]));
    if (pos <= options_.position_tolerance && head <= options_.heading_tolerance) {
      finish(a, StepOutcome::kSucceeded, "");
    } else {
      finish(a, StepOutcome::kFailed,
             fmt::format("ended {:.3f} m and {:.3f} rad from the target (tolerances {:g} m, "
                         "{:g} rad)",
                         pos, head, options_.position_tolerance, options_.heading_tolerance));
    }
  }
}

void Executor::finish(Active& a, StepOutcome outcome, const std::string& reason) {
  StepResult r;
  r.id = a.id;
  r.request = a.request;
  r.outcome = outcome;
  r.reason = reason;
  r.estimate = estimate_pose();
  r.truth = truth_pose();
  r.target = a.phase == Active::Phase::kTimed ? r.truth.value_or(r.estimate) : a.target;
  if (a.phase != Active::Phase::kTimed || a.request.kind == StepKind::kForward) {
    const Pose2 where = r.truth.value_or(r.estimate);
    r.position_error = std::hypot(where[0] - r.target[0], where[1] - r.target[1]);
    r.heading_error = gait::wrap_angle(where[2] - r.target[2]);
  }
  r.periods = a.started;
  r.energy = a.energy;
  r.t_start = a.t_start;
  r.t_end = t_;
  r.injections = std::move(a.injections);
  if (faulted_ && outcome == StepOutcome::kFailed) r.fault_detected_at = t_;
  if (a.ticket) gaits_.cancel(*a.ticket);
  active_.reset();
  {
    std::lock_guard lock(mutex_);
    results_[r.id] = r;
    status_.progress = 1.0;
    if (outcome != StepOutcome::kSucceeded) status_.last_error = reason;
    if (!faulted_)
      status_.state = requests_.empty() ? ExecutorState::kIdle : ExecutorState::kRunning;
  }
  changed_.notify_all();
  if (observer_.on_step_end) observer_.on_step_end(r);
  // A fault also ends the step a drive step took over from (executor_drive.cpp).
  if (faulted_ && suspended_) {
    active_ = std::move(suspended_);
    finish(*active_, outcome, reason);
  }
}

std::optional<gait::GaitPlan> Executor::take_period_plan(Active& a, double t_sp) {
  std::optional<gait::GaitPlan> plan;
  if (joints_.stepped()) {
    plan = gaits_.take(*a.ticket);
  } else {
    plan = gaits_.poll(*a.ticket);
    if (!plan && a.started == a.first_period && t_sp < a.first_deadline) {
      // The step's first gait may wait for its solve (the joints are held, nothing is
      // interrupted): push its start back by a control period.
      timeline_->hold_at(t_sp);
      a.next_boundary = t_sp + period_s_;
      return std::nullopt;
    }
    if (!plan) {
      gaits_.cancel(*a.ticket);
      plan = gaits_.fallback(
          a.query, fmt::format("the solve missed its deadline ({:.3f} s)", a.next_boundary));
    }
  }
  a.ticket.reset();
  return plan;
}

void Executor::play_period(Active& a, const gait::GaitPlan& plan, StepKind kind) {
  const bool fallback =
      plan.source == gait::GaitSource::kFallback || plan.source == gait::GaitSource::kWave;
  a.last_end = timeline_->append_gait(plan.gait, a.next_boundary);
  a.period_ends.push_back(a.last_end);
  a.energy += plan.j;
  PeriodEvent e;
  e.step = a.id;
  e.kind = kind;
  e.period = a.started;
  e.source = plan.source;
  e.solve_ms = plan.solve_ms;
  e.j = plan.j;
  e.note = plan.note;
  e.t = a.next_boundary;
  e.estimate = estimate_pose();
  e.truth = truth_pose();
  e.target = a.period_target;
  ++a.started;
  {
    std::lock_guard lock(mutex_);
    ++counters_.periods;
    if (fallback) ++counters_.fallbacks;
  }
  supervisor_.period_started(t_, fallback);
  if (observer_.on_period) observer_.on_period(e);
}

void Executor::apply_command(Command command, const std::string& reason) {
  const double t_sp = t_ + period_s_;
  switch (command) {
    case Command::kNone:
      return;
    case Command::kQuickStop:
      if (!faulted_) fault("quick stop: " + reason);
      return;
    case Command::kRecover: {
      if (!faulted_ || recovery_deadline_) return;  // nothing to recover, or running
      const int s = static_cast<int>(master_.joint_count());
      Eigen::VectorXd r(s);
      for (int j = 0; j < s; ++j) {
        const can::JointFeedback& f = master_.joint(j);
        r[j] = f.has_position ? f.position : last_setpoint_[j];
      }
      // Held where they are: the timeline, the master's targets and the last setpoint all
      // start from the measured angles, so the re-enabled drives do not move.
      timeline_ = std::make_unique<SetpointTimeline>(r, t_, options_.units);
      last_setpoint_ = r;
      last_setpoint_velocity_.setZero();
      last_setpoint_time_ = t_ + period_s_;
      master_.set_target_positions(std::span<const double>(r.data(), r.size()));
      // Faults reset and every drive switched off first; enable() only once no drive still
      // reports operation enabled (advance_recovery), so a statusword in flight from the stop
      // is not taken for a drive leaving operation enabled on its own.
      master_.fault_reset();
      recovery_enabling_ = false;
      recovery_deadline_ = t_ + options_.bring_up_timeout;
      supervisor_.recovery_started(t_);
      {
        std::lock_guard lock(mutex_);
        status_.last_error = "recovering: " + (reason.empty() ? std::string("operator") : reason);
      }
      report_safety();
      return;
    }
    case Command::kPause:
      if (!active_ || active_->phase == Active::Phase::kPaused) return;
      timeline_->hold_at(t_sp);
      if (active_->ticket) gaits_.cancel(*active_->ticket);
      active_->ticket.reset();
      if (active_->phase == Active::Phase::kSwim) {
        // Only periods played to their end count; the interrupted one is swum again.
        auto& ends = active_->period_ends;
        ends.erase(std::remove_if(ends.begin(), ends.end(), [&](double e) { return e > t_; }),
                   ends.end());
        active_->completed = static_cast<int>(ends.size());
      }
      active_->phase = Active::Phase::kPaused;
      {
        std::lock_guard lock(mutex_);
        status_.state = ExecutorState::kPaused;
      }
      return;
    case Command::kResume:
      restore_suspended("the paused step resumed");
      if (!active_ || active_->phase != Active::Phase::kPaused) return;
      if (active_->request.kind == StepKind::kHold || active_->request.kind == StepKind::kStop) {
        finish(*active_, StepOutcome::kSucceeded, "");
        return;
      }
      begin(*active_);
      return;
    case Command::kAbort: {
      restore_suspended("aborted: " + reason);
      if (active_) {
        timeline_->hold_at(t_sp);
        finish(*active_, StepOutcome::kAborted, "aborted: " + reason);
      }
      drop_queued(StepOutcome::kAborted, "aborted: " + reason);
      if (!faulted_) {
        // Controlled stop: straighten at limited speed, then hold.
        const Eigen::VectorXd from = timeline_->sample(t_sp).position;
        const Eigen::VectorXd straight = Eigen::VectorXd::Zero(from.size());
        timeline_->hold_at(t_sp);
        timeline_->append_move(
            straight,
            SetpointTimeline::move_duration(from, straight, options_.limits.max_velocity,
                                            options_.limits.max_acceleration),
            t_sp);
        std::lock_guard lock(mutex_);
        status_.state = ExecutorState::kStopping;
        status_.last_error = "aborted: " + reason;
      }
      changed_.notify_all();
      return;
    }
  }
}

}  // namespace anguilla::control
