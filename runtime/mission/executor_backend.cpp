#include "runtime/mission/executor_backend.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <thread>

#include <fmt/format.h>

#include "drivers/sim/fault_injection.h"
#include "runtime/model/angles.h"

namespace anguilla::mission {

namespace {

control::StepRequest step(control::StepKind kind, double amount, const MotionRequest& r) {
  control::StepRequest s;
  s.kind = kind;
  s.amount = amount;
  s.periods = r.periods;
  s.timeout = r.timeout;
  s.label =
      r.where.empty() ? to_string(r.kind) : fmt::format("{} ({})", to_string(r.kind), r.where);
  return s;
}

}  // namespace

ExecutorBackend::ExecutorBackend(
    control::Executor& executor,
    std::function<void(const std::string&, const std::string&)> log_sink)
    : executor_(executor), log_sink_(std::move(log_sink)) {}

std::uint64_t ExecutorBackend::start_motion(const MotionRequest& r) {
  using control::StepKind;
  Motion m;
  m.request = r;
  switch (r.kind) {
    case MotionKind::kForward:
      m.pending.push_back(step(StepKind::kForward, r.distance, r));
      break;
    case MotionKind::kTurn:
      m.pending.push_back(step(StepKind::kTurn, r.angle, r));
      break;
    case MotionKind::kParallel:
      m.pending.push_back(step(StepKind::kParallel, r.distance, r));
      break;
    case MotionKind::kHold:
    case MotionKind::kWait:
      m.pending.push_back(step(StepKind::kHold, r.seconds, r));
      break;
    case MotionKind::kStop:
      m.pending.push_back(step(StepKind::kStop, 0.0, r));
      break;
    case MotionKind::kGoTo: {
      // Turn to face the goal (the eel faces theta + pi), swim to it, turn to the heading.
      const EelState s = state();
      const double dx = r.x - s.x, dy = r.y - s.y;
      if (std::hypot(dx, dy) > 0.05) {
        const double turn = model::wrap_angle(std::atan2(dy, dx) - (s.theta + std::numbers::pi));
        if (std::abs(turn) > 0.02) m.pending.push_back(step(StepKind::kTurn, turn, r));
        m.pending.push_back(step(StepKind::kForward, 0.0, r));  // distance set when it starts
      }
      if (r.heading) m.pending.push_back(step(StepKind::kTurn, 0.0, r));  // angle set then too
      break;
    }
  }
  const std::uint64_t id = next_id_++;
  auto [it, inserted] = motions_.emplace(id, std::move(m));
  try {
    start_next(it->second);
  } catch (const std::runtime_error& e) {
    // A stopped executor (a fault, a kept safe stop) takes no step: the motion fails with the
    // reason, as any failed motion does, so on_fail = "return" gets its result (the
    // invalid_argument of a malformed request, a logic_error, is still thrown: a refusal).
    it->second.not_run = std::string("not run: ") + e.what();
  }
  return id;
}

void ExecutorBackend::start_next(Motion& m) {
  if (m.pending.empty()) return;
  control::StepRequest s = m.pending.front();
  m.pending.pop_front();
  if (m.request.kind == MotionKind::kGoTo) {
    // Each leg is planned from where the previous one ended.
    const EelState now = state();
    if (s.kind == control::StepKind::kForward) {
      s.amount = std::hypot(m.request.x - now.x, m.request.y - now.y);
    } else if (s.kind == control::StepKind::kTurn && m.pending.empty() && m.request.heading) {
      s.amount = model::wrap_angle(*m.request.heading - now.theta);
    }
  }
  m.step = executor_.start_step(s);  // throws std::invalid_argument for a refused request
}

std::optional<MotionResult> ExecutorBackend::wait_motion(std::uint64_t id, double slice_s) {
  auto it = motions_.find(id);
  if (it == motions_.end()) throw std::logic_error(fmt::format("wait_motion: no motion {}", id));
  Motion& m = it->second;
  if (!m.step) {  // nothing to do (a go_to already there), or not run (stopped)
    MotionResult r;
    r.ok = !m.not_run;
    if (m.not_run) r.reason = *m.not_run;
    motions_.erase(it);
    return r;
  }
  const auto r = executor_.wait(*m.step, slice_s);
  if (!r) return std::nullopt;
  m.result.periods += r->periods;
  m.result.energy += r->energy;
  m.result.position_error = r->position_error;
  m.result.heading_error = r->heading_error;
  for (const control::Injection& i : r->injections)
    if (i.kind != "disturb" && !m.result.injected_at) m.result.injected_at = i.t;
  if (r->fault_detected_at) m.result.detected_at = r->fault_detected_at;
  if (r->outcome != control::StepOutcome::kSucceeded) {
    m.result.ok = false;
    m.result.reason = r->reason;
  } else if (!m.pending.empty()) {
    try {
      start_next(m);
      return std::nullopt;
    } catch (const std::runtime_error& e) {  // stopped between two legs of a go_to
      m.result.ok = false;
      m.result.reason = std::string("not run: ") + e.what();
    }
  } else {
    m.result.ok = true;
  }
  if (m.request.kind == MotionKind::kGoTo && m.result.ok) {
    const EelState s = truth().value_or(state());
    m.result.position_error = std::hypot(s.x - m.request.x, s.y - m.request.y);
    m.result.heading_error =
        m.request.heading ? model::wrap_angle(s.theta - *m.request.heading) : 0.0;
  }
  MotionResult out = m.result;
  motions_.erase(it);
  return out;
}

void ExecutorBackend::stop(const std::string& reason) {
  executor_.abort(reason);
  // Until the straightening move has ended (bounded: it lasts at most a few seconds).
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  executor_.wait_for(0.02);
  while (executor_.status().state == control::ExecutorState::kStopping &&
         std::chrono::steady_clock::now() < deadline)
    executor_.wait_for(0.05);
}

void ExecutorBackend::quick_stop(const std::string& reason) {
  executor_.quick_stop(reason);
  executor_.wait_for(0.02);
}

EelState ExecutorBackend::state() {
  const control::CycleSample c = executor_.latest();
  EelState s;
  s.t = c.t;
  s.x = c.z_estimate[0];
  s.y = c.z_estimate[1];
  s.theta = c.z_estimate[2];
  s.px = c.z_estimate[3];
  s.py = c.z_estimate[4];
  s.ptheta = c.z_estimate[5];
  s.shape.assign(c.joints.data(), c.joints.data() + c.joints.size());
  s.covariance.assign(c.covariance.data(), c.covariance.data() + c.covariance.size());
  return s;
}

std::optional<EelState> ExecutorBackend::truth() {
  const control::CycleSample c = executor_.latest();
  if (!c.truth) return std::nullopt;
  EelState s = state();
  s.x = (*c.truth)[0];
  s.y = (*c.truth)[1];
  s.theta = (*c.truth)[2];
  return s;
}

void ExecutorBackend::log(const std::string& level, const std::string& message,
                          const std::string& where) {
  if (log_sink_) log_sink_(level, where.empty() ? message : where + ": " + message);
}

void ExecutorBackend::checkpoint(const std::string& name, const std::string& where) {
  if (log_sink_) log_sink_("checkpoint", where.empty() ? name : where + ": " + name);
}

void ExecutorBackend::inject_fault(const FaultRequest& request) {
  bool known = false;
  for (std::string_view k : sim::fault_kinds()) known = known || k == request.kind;
  if (!known)
    throw std::invalid_argument(fmt::format("sim.fault: kind '{}' is not one of: {}", request.kind,
                                            sim::fault_kind_list()));
  if (!executor_.joints().simulated())
    throw std::logic_error("sim.fault needs the simulated driver (--sim)");
  // Applied by the control cycle at `at` (Executor::schedule_injection), not when the mission
  // next looks: a stepped run may swim a whole step between two looks.
  control::ScheduledInjection s;
  s.at = request.at;
  s.kind = request.kind;
  s.joint = request.joint;
  s.apply = [kind = request.kind, joint = request.joint](sim::SimulatedJointDriver& d) {
    sim::apply_fault(d, static_cast<std::size_t>(joint - 1), kind);
  };
  executor_.schedule_injection(std::move(s));
}

void ExecutorBackend::disturb(const DisturbRequest& d) {
  if (!executor_.joints().simulated())
    throw std::logic_error("sim.disturb needs the simulated driver (--sim)");
  // SI (world frame) to the simulated body's model units.
  const model::Units u = executor_.units();
  const double momentum = u.kilograms_per_unit * u.metres_per_unit / u.seconds_per_unit;
  control::ScheduledInjection s;
  s.at = executor_.now();  // the next control cycle
  s.kind = "disturb";
  s.apply = [d, u, momentum](sim::SimulatedJointDriver& sim) {
    sim::SimulatedEel& body = sim.body();
    if (d.sets_current)
      body.set_current(u.speed_from_si(d.current_x), u.speed_from_si(d.current_y));
    if (d.push_x != 0.0 || d.push_y != 0.0 || d.push_yaw != 0.0)
      body.push(d.push_x / momentum, d.push_y / momentum,
                d.push_yaw / (momentum * u.metres_per_unit));
  };
  executor_.schedule_injection(std::move(s));
}

}  // namespace anguilla::mission
