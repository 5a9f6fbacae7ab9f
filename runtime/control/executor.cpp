#include "runtime/control/executor.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <iterator>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/LU>

#include "runtime/control/executor_active.h"
#include "runtime/control/realtime_priority.h"
#include "runtime/model/reduced_dynamics.h"

namespace anguilla::control {

namespace si = model::state_index;

const char* to_string(ExecutorState state) {
  switch (state) {
    case ExecutorState::kIdle:
      return "idle";
    case ExecutorState::kRunning:
      return "running";
    case ExecutorState::kPaused:
      return "paused";
    case ExecutorState::kStopping:
      return "stopping";
    case ExecutorState::kFaulted:
      return "faulted";
  }
  return "?";
}

namespace {

double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

double seconds(Nanoseconds d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

Executor::Executor(Joints& joints, estimate::StateEstimator& estimator, gait::GaitService& gaits,
                   ExecutorOptions options, ExecutorObserver observer)
    : joints_(joints),
      master_(joints.master()),
      estimator_(estimator),
      gaits_(gaits),
      options_(std::move(options)),
      observer_(std::move(observer)),
      period_s_(seconds(joints.master().config().control_period)),
      gait_period_s_(options_.units.time_to_si(gaits.basis().period())),
      supervisor_(options_.supervisor) {
  options_.units.validate();
  options_.limits.validate();
  if (options_.limits.joints() != static_cast<int>(master_.joint_count()))
    throw std::invalid_argument(fmt::format("joint limits list {} joints, the master drives {}",
                                            options_.limits.joints(), master_.joint_count()));
  if (!(options_.replan_fraction > 0.0 && options_.replan_fraction < 1.0))
    throw std::invalid_argument(
        fmt::format("replan_fraction = {:g} must be in (0, 1)", options_.replan_fraction));
}

Executor::~Executor() { stop_realtime(); }

void Executor::bring_up() {
  const bool stay_stopped = !options_.start_stopped.empty();
  master_.start();
  if (!stay_stopped) master_.enable();
  // Kept stopped: the drives stay disabled, and bring-up ends once each reported its position.
  auto up = [&] {
    if (!stay_stopped) return master_.all_operation_enabled();
    for (std::size_t j = 0; j < master_.joint_count(); ++j)
      if (!master_.joint(j).has_position) return false;
    return true;
  };
  const Clock& clock = joints_.clock();
  const Nanoseconds period = master_.config().control_period;
  const Nanoseconds deadline =
      clock.now() + std::chrono::duration_cast<Nanoseconds>(
                        std::chrono::duration<double>(options_.bring_up_timeout));
  Nanoseconds next = clock.now();
  std::string events;
  while (!up()) {
    if (clock.now() > deadline)
      throw std::runtime_error(
          fmt::format("the drives did not reach {} within {:g} s{}",
                      stay_stopped ? "their first position report" : "operation enabled",
                      options_.bring_up_timeout, events.empty() ? "" : ": " + events));
    if (!joints_.stepped()) {
      SteadyClock::sleep_until(next);
      next += period;
    }
    master_.cycle();
    for (const can::MasterEvent& e : master_.take_events())
      if (e.requires_safe_stop()) events += (events.empty() ? "" : "; ") + e.message;
    joints_.after_cycle();
  }
  master_.take_events();
  t0_ = clock.now();
  t_ = 0.0;
  const int s = static_cast<int>(master_.joint_count());
  Eigen::VectorXd r(s);
  for (int j = 0; j < s; ++j) r[j] = master_.joint(j).position;
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(6 + s);
  z0.tail(s) = r;
  estimator_.reset(0.0, z0);
  // Its whole history now, not by doubling while the loop runs (a 1.2 ms cycle, measured).
  estimator_.reserve_history(options_.units.time_from_si(period_s_));
  z_nominal_ = z0;
  t_nominal_ = 0.0;
  timeline_ = std::make_unique<SetpointTimeline>(r, 0.0, options_.units);
  last_setpoint_ = r;
  last_setpoint_velocity_ = Eigen::VectorXd::Zero(s);
  last_setpoint_time_ = period_s_;
  next_fix_time_ = 0.0;
  tracker_ = options_.tracker.rate_hz > 0.0 && joints_.truth()
                 ? std::make_unique<sim::SimulatedTracker>(tracker_options())
                 : nullptr;
  supervisor_.start(0.0);
  fixes_seen_ = estimator_.counts().fixes_applied;
  // Kept stopped: STOPPED is the first state reported (never an OK before it, which the kept
  // file would take for the truth if the process died right then).
  if (stay_stopped)
    fault(options_.start_stopped);
  else
    report_safety();
  std::lock_guard lock(mutex_);
  latest_.t = 0.0;
  latest_.z_estimate = options_.units.state_to_si(z0);
  latest_.covariance = options_.units.covariance_to_si(estimator_.covariance());
  latest_.body_velocity.setZero();
  latest_.joints = latest_.setpoints = r;
  latest_.joint_velocities = latest_.setpoint_velocities = Eigen::VectorXd::Zero(s);
  latest_.truth = truth_pose();
}

void Executor::run_realtime() {
  if (joints_.stepped()) throw std::logic_error("run_realtime() needs a real-time backend");
  loop_stop_ = false;
  loop_ = std::thread([this] {
    try_realtime_priority(options_.realtime_priority, "control loop");
    const Clock& clock = joints_.clock();
    const Nanoseconds period = master_.config().control_period;
    Nanoseconds next = clock.now() + period;
    while (!loop_stop_) {
      SteadyClock::sleep_until(next);
      const double cpu0 = thread_cpu_us();
      cycle();
      const double cpu = thread_cpu_us() - cpu0;
      const Nanoseconds now = clock.now();
      std::lock_guard lock(mutex_);
      cycle_cpu_.add(cpu);
      last_cycle_late_ = now > next + period;  // the supervisor judges the streak
      if (now > next + period) {
        // The cycle ended after the next SYNC was due: a missed deadline. Far behind, skip
        // the SYNCs that are past instead of bursting them.
        const auto behind = (now - next) / period;
        counters_.deadline_misses += static_cast<std::uint64_t>(behind);
        next += behind * period;
      }
      next += period;
    }
  });
}

void Executor::stop_realtime() {
  loop_stop_ = true;
  if (loop_.joinable()) loop_.join();
}

std::uint64_t Executor::start_step(const StepRequest& request) {
  auto bad = [&](const std::string& why) {
    throw std::invalid_argument(fmt::format("step {}{}: {}", to_string(request.kind),
                                            request.label.empty() ? "" : " (" + request.label + ")",
                                            why));
  };
  if (!std::isfinite(request.amount)) bad(fmt::format("amount {} is not finite", request.amount));
  if (request.kind == StepKind::kTurn && std::abs(request.amount) > M_PI)
    bad(fmt::format("angle {:.4g} rad is beyond +-pi: split it into several turns",
                    request.amount));
  if ((request.kind == StepKind::kForward || request.kind == StepKind::kParallel) &&
      std::abs(request.amount) > 100.0)
    bad(fmt::format("distance {:g} m is beyond 100 m: split it into several steps",
                    request.amount));
  if (request.kind == StepKind::kHold && !(request.amount >= 0.0 && request.amount <= 86400.0))
    bad(fmt::format("hold of {:g} s must be in [0, 86400]", request.amount));
  if (request.periods && (*request.periods < 1 || *request.periods > 1000))
    bad(fmt::format("periods = {} must be in 1..1000", *request.periods));
  if (request.timeout && !(*request.timeout > 0.0 && std::isfinite(*request.timeout)))
    bad(fmt::format("timeout = {:g} s must be finite and > 0", *request.timeout));
  std::lock_guard lock(mutex_);
  if (faulted_) throw std::runtime_error("the executor is stopped after a fault: " + fault_reason_);
  const std::uint64_t id = next_id_++;
  requests_.emplace_back(id, request);
  return id;
}

std::optional<StepResult> Executor::result(std::uint64_t id) {
  std::lock_guard lock(mutex_);
  auto it = results_.find(id);
  if (it == results_.end()) return std::nullopt;
  StepResult r = it->second;
  results_.erase(it);
  return r;
}

std::optional<StepResult> Executor::wait(std::uint64_t id, double slice_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(slice_s);
  if (joints_.stepped()) {
    for (;;) {
      if (auto r = result(id)) return r;
      if (std::chrono::steady_clock::now() >= end) return std::nullopt;
      for (int k = 0; k < 20; ++k) cycle();  // check the wall clock every 20 cycles
    }
  }
  std::unique_lock lock(mutex_);
  changed_.wait_until(lock, end, [&] { return results_.count(id) > 0; });
  auto it = results_.find(id);
  if (it == results_.end()) return std::nullopt;
  StepResult r = it->second;
  results_.erase(it);
  return r;
}

void Executor::wait_for(double seconds_to_wait) {
  if (joints_.stepped()) {
    const double until = t_ + seconds_to_wait;
    while (t_ < until) cycle();
    return;
  }
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds_to_wait));
}

void Executor::pause() {
  std::lock_guard lock(mutex_);
  commands_.emplace_back(Command::kPause, "");
}
void Executor::resume() {
  std::lock_guard lock(mutex_);
  commands_.emplace_back(Command::kResume, "");
}
void Executor::abort(const std::string& reason) {
  std::lock_guard lock(mutex_);
  commands_.emplace_back(Command::kAbort, reason);
}
void Executor::quick_stop(const std::string& reason) {
  std::lock_guard lock(mutex_);
  commands_.emplace_back(Command::kQuickStop, reason);
}
void Executor::recover(const std::string& reason) {
  std::lock_guard lock(mutex_);
  commands_.emplace_back(Command::kRecover, reason);
}

ExecutorStatus Executor::status() const {
  std::lock_guard lock(mutex_);
  return status_;
}
ExecutorCounters Executor::counters() const {
  std::lock_guard lock(mutex_);
  return counters_;
}
CycleHistogram Executor::cycle_cpu() const {
  std::lock_guard lock(mutex_);
  return cycle_cpu_;
}
CycleSample Executor::latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}
double Executor::now() const {
  std::lock_guard lock(mutex_);
  return latest_.t;
}

void Executor::handle_master_events() {
  using K = can::MasterEvent::Kind;
  for (const can::MasterEvent& e : master_.take_events()) {
    // A missing answer to one SYNC is judged by its streak below, not by the first miss.
    if (e.kind == K::kFeedbackMissing || e.kind == K::kFeedbackResumed) continue;
    if (e.requires_safe_stop() && !faulted_)
      fault(fmt::format("{}: {}", can::to_string(e.kind), e.message));
  }
  for (std::size_t j = 0; j < master_.joint_count() && !faulted_; ++j)
    if (master_.joint(j).missed_syncs >= options_.max_missed_syncs)
      fault(fmt::format("drive of joint {} silent: no feedback for {} SYNCs in a row", j + 1,
                        master_.joint(j).missed_syncs));
}

void Executor::fault(const std::string& reason) {
  master_.quick_stop();
  faulted_ = true;
  fault_reason_ = reason;
  recovery_deadline_.reset();
  timeline_->hold_at(t_ + period_s_);
  supervisor_.stop(t_, reason);
  if (active_) finish(*active_, StepOutcome::kFailed, "fault: " + reason);
  {
    std::lock_guard lock(mutex_);
    ++counters_.faults;
    status_.state = ExecutorState::kFaulted;
    status_.last_error = reason;
  }
  report_safety();
  drop_queued(StepOutcome::kFailed, "stopped after a fault: " + reason);
  changed_.notify_all();
  if (observer_.on_fault) observer_.on_fault(t_, reason);
}

void Executor::schedule_injection(ScheduledInjection injection) {
  if (!joints_.simulated())
    throw std::logic_error("fault injection needs the simulated driver (--sim)");
  std::lock_guard lock(mutex_);
  const auto at = std::upper_bound(
      injections_.begin(), injections_.end(), injection.at,
      [](double t, const ScheduledInjection& other) { return t < other.at; });
  injections_.insert(at, std::move(injection));
  injections_pending_.store(true, std::memory_order_release);
}

void Executor::apply_due_injections() {
  std::vector<ScheduledInjection>& due = injections_due_;
  due.clear();
  {
    std::lock_guard lock(mutex_);
    auto end = injections_.begin();
    while (end != injections_.end() && end->at <= t_) ++end;
    std::move(injections_.begin(), end, std::back_inserter(due));
    injections_.erase(injections_.begin(), end);
    injections_pending_.store(!injections_.empty(), std::memory_order_release);
  }
  for (ScheduledInjection& i : due) {
    joints_.with_simulator(i.apply);
    const Injection done{t_, i.kind, i.joint};
    if (active_) active_->injections.push_back(done);
    if (observer_.on_injection) observer_.on_injection(done);
  }
}

void Executor::report_safety() {
  if (!supervisor_.take_changed()) return;
  const SafetyStatus st = supervisor_.status();
  {
    std::lock_guard lock(mutex_);
    status_.safety = st;
  }
  changed_.notify_all();
  if (observer_.on_safety) observer_.on_safety(t_, st);
}

void Executor::advance_recovery() {
  if (!recovery_enabling_) {
    bool off = true;
    for (std::size_t j = 0; j < master_.joint_count(); ++j)
      off = off && master_.joint(j).power_state != can::cia402::PowerState::kOperationEnabled;
    if (off) {
      master_.enable();
      recovery_enabling_ = true;
    }
  }
  if (recovery_enabling_ && master_.all_operation_enabled()) {
    recovery_deadline_.reset();
    faulted_ = false;
    fault_reason_.clear();
    supervisor_.recovered(t_);
    {
      std::lock_guard lock(mutex_);
      status_.state = ExecutorState::kIdle;
      status_.last_error.clear();
    }
    report_safety();
    return;
  }
  if (t_ <= *recovery_deadline_) return;
  recovery_deadline_.reset();
  std::string why;
  for (std::size_t j = 0; j < master_.joint_count(); ++j) {
    const can::JointFeedback& f = master_.joint(j);
    if (f.power_state != can::cia402::PowerState::kOperationEnabled || f.missed_syncs > 0 ||
        f.heartbeat_lost)
      why += fmt::format("{}joint {}: {}{}{}", why.empty() ? "" : "; ", j + 1,
                         f.power_state ? can::cia402::to_string(*f.power_state) : "no state",
                         f.heartbeat_lost ? ", no heartbeat" : "",
                         f.missed_syncs > 0 ? ", no feedback" : "");
  }
  const std::string reason =
      fmt::format("recovery failed: the drives were not operation enabled within {:g} s ({})",
                  options_.bring_up_timeout, why.empty() ? "no drive answered every SYNC" : why);
  master_.quick_stop();
  supervisor_.stop(t_, reason);
  {
    std::lock_guard lock(mutex_);
    status_.last_error = reason;
  }
  report_safety();
}

void Executor::drop_queued(StepOutcome outcome, const std::string& reason) {
  std::vector<StepResult> dropped;
  {
    std::lock_guard lock(mutex_);
    while (!requests_.empty()) {
      StepResult r;
      r.id = requests_.front().first;
      r.request = requests_.front().second;
      r.outcome = outcome;
      r.reason = "not run: " + reason;
      r.t_start = r.t_end = t_;
      results_[r.id] = r;
      dropped.push_back(r);
      requests_.pop_front();
    }
  }
  changed_.notify_all();
  for (const StepResult& r : dropped)
    if (observer_.on_step_end) observer_.on_step_end(r);
}

void Executor::cycle() {
  t_ = seconds(joints_.clock().now() - t0_);
  const model::Units& units = options_.units;
  const int s = static_cast<int>(master_.joint_count());

  // Commands from other threads (pause, resume, abort, quick stop).
  std::vector<std::pair<Command, std::string>>& commands = commands_taken_;
  commands.clear();
  {
    std::lock_guard lock(mutex_);
    commands.swap(commands_);
  }
  for (const auto& [command, reason] : commands) apply_command(command, reason);
  if (injections_pending_.load(std::memory_order_acquire)) apply_due_injections();

  // 1. Feedback; a fault stops every drive before this cycle's setpoints go out.
  master_.process_received();
  handle_master_events();
  if (auto why = supervisor_.cycle(t_, last_cycle_late_)) fault(*why);
  last_cycle_late_ = false;
  if (recovery_deadline_) advance_recovery();
  model::JointVector r(s), u(s);
  for (int j = 0; j < s; ++j) {
    const can::JointFeedback& f = master_.joint(j);
    r[j] = f.has_position ? f.position : last_setpoint_[j];
    u[j] = f.has_position ? f.velocity : 0.0;
  }

  // 2. Estimate (model units), with the simulated tracker's fixes. The estimator holds the
  // joint velocity over the interval since the last cycle; the mean over that interval is the
  // change of the measured angles, which is what moved the body. (The drives' own velocity
  // actual, 0x606C, made the estimate drift 0.2 m in 10 s against the simulated body, measured;
  // with the mean it is under 0.01 m.)
  model::JointVector u_mean = model::JointVector::Zero(s);
  if (have_previous_joints_ && t_ > t_previous_joints_)
    u_mean = (r - r_previous_) / (t_ - t_previous_joints_);
  r_previous_ = r;
  t_previous_joints_ = t_;
  have_previous_joints_ = true;
  const model::JointVector u_model = u_mean * units.seconds_per_unit;
  estimator_.propagate(units.time_from_si(t_), r, u_model);
  feed_tracker();

  // 3. Steps.
  if (!faulted_) {
    if (!active_) take_requests();
    if (active_) advance(*active_);
  }
  const double t_sp = t_ + period_s_;
  const JointSetpoint sp = timeline_->sample(t_sp);
  const model::JointVector dv = sp.velocity - last_setpoint_velocity_;
  const double change = dv.cwiseAbs().maxCoeff();
  const bool segment_started = timeline_->segment_start(t_sp) > t_sp - period_s_;

  // 4. Limits: every setpoint is checked before it is sent.
  if (!faulted_) {
    // Over the time since the last setpoint was sampled: after a late cycle (a real-time loop
    // starved for a few periods) the change spans several periods, not one.
    const double dt_sp = std::max(period_s_, t_sp - last_setpoint_time_);
    const model::JointVector acc = dv / dt_sp;
    for (int j = 0; j < s && !faulted_; ++j)
      if (auto why = options_.limits.violation(j, t_sp, sp.position[j], sp.velocity[j], acc[j]))
        fault("setpoint outside the joint limits: " + *why);
  }
  // 5. Send.
  if (!faulted_)
    master_.set_target_positions(std::span<const double>(sp.position.data(), sp.position.size()));
  master_.cycle();
  handle_master_events();
  timeline_->prune(t_);

  CycleSample sample;
  sample.t = t_;
  const model::StateVectorXd z = estimator_.state();
  const model::StateMatrixXd covariance = estimator_.covariance();
  sample.z_estimate = units.state_to_si(z);
  sample.covariance = units.covariance_to_si(covariance);
  const model::EelParameters& p = estimator_.parameters();
  const Eigen::Vector3d xi =
      model::body_velocity(p, z.data() + si::kP, z.data() + si::kR, u_model.data());
  sample.body_velocity =
      Eigen::Vector3d(units.speed_to_si(xi[0]), units.speed_to_si(xi[1]), units.rate_to_si(xi[2]));
  {
    const auto poses = model::link_poses_in_body_frame(p, z.data() + si::kR);
    const Eigen::Matrix3d inv = model::locked_inertia(p, poses).matrix().inverse();
    const Eigen::Matrix3d cov_p = covariance.block<3, 3>(si::kP, si::kP);
    const Eigen::Vector3d scale(units.speed_to_si(1.0), units.speed_to_si(1.0),
                                units.rate_to_si(1.0));
    sample.body_velocity_covariance =
        scale.asDiagonal() * (inv * cov_p * inv.transpose()) * scale.asDiagonal();
  }
  sample.truth = truth_pose();
  sample.joints = r;
  sample.joint_velocities = u;
  sample.setpoints = sp.position;
  sample.setpoint_velocities = sp.velocity;
  last_setpoint_ = sp.position;
  last_setpoint_velocity_ = sp.velocity;
  last_setpoint_time_ = t_sp;
  {
    std::lock_guard lock(mutex_);
    ++counters_.cycles;
    counters_.max_velocity_change = std::max(counters_.max_velocity_change, change);
    if (segment_started)
      counters_.max_velocity_jump = std::max(counters_.max_velocity_jump, change);
    latest_ = sample;
    status_.t = t_;
    if (estimator_.diverged() && !faulted_) {
      // handled below, outside the lock
    }
  }
  if (estimator_.diverged() && !faulted_)
    fault("the state estimate diverged (NaN or covariance blow-up)");
  const std::uint64_t fixes = estimator_.counts().fixes_applied;
  if (fixes != fixes_seen_) {
    fixes_seen_ = fixes;
    supervisor_.fix_received(t_);
  }
  report_safety();
  if (observer_.on_cycle) observer_.on_cycle(sample);
  joints_.after_cycle();
}

Pose2 Executor::estimate_pose() const {
  const model::StateVectorXd z = estimator_.state();
  return {options_.units.length_to_si(z[si::kX]), options_.units.length_to_si(z[si::kY]),
          z[si::kTheta]};
}

std::optional<Pose2> Executor::truth_pose() const {
  const auto t = joints_.truth();
  if (!t) return std::nullopt;
  return Pose2{options_.units.length_to_si(t->x), options_.units.length_to_si(t->y), t->theta};
}

}  // namespace anguilla::control
