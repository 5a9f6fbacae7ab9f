#include "drivers/sim/simulated_joint_driver.h"

#include <cmath>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"

namespace anguilla::sim {

using can::Nanoseconds;

int SimulatedJointDriverConfig::servo_steps_for(double physics_period_s, double servo_period_s) {
  const double steps = std::round(physics_period_s / servo_period_s);
  if (!(steps >= 1.0)) return 1;  // also NaN
  return static_cast<int>(std::min(steps, static_cast<double>(kMaxServoStepsPerBodyStep)));
}

void SimulatedJointDriverConfig::validate() const {
  body.validate();
  if (!(std::isfinite(seconds_per_unit) && seconds_per_unit > 0.0))
    throw std::invalid_argument(fmt::format(
        "simulated joint driver: seconds_per_unit {} must be finite and > 0", seconds_per_unit));
  if (static_cast<int>(node_ids.size()) != body.shape_dim())
    throw std::invalid_argument(fmt::format("simulated joint driver: {} node ids for {} joints",
                                            node_ids.size(), body.shape_dim()));
  std::set<int> seen;
  for (int id : node_ids) {
    can::canopen::check_node_id(id);
    if (!seen.insert(id).second)
      throw std::invalid_argument(fmt::format("simulated joint driver: node id {} used twice", id));
  }
  servo.validate();
  scaling.validate();
  if (servo_steps_per_body_step < 1 || servo_steps_per_body_step > kMaxServoStepsPerBodyStep)
    throw std::invalid_argument(
        fmt::format("simulated joint driver: servo_steps_per_body_step {} not in [1, {}]",
                    servo_steps_per_body_step, kMaxServoStepsPerBodyStep));
  if (servo_period < Nanoseconds{10'000} || servo_period > Nanoseconds{100'000'000})
    throw std::invalid_argument(fmt::format(
        "simulated joint driver: servo period {} ns not in [10 us, 100 ms]", servo_period.count()));
  if (!(encoder.noise_std >= 0.0) || !(encoder.resolution >= 0.0))
    throw std::invalid_argument(
        fmt::format("simulated joint driver: encoder noise {} / resolution {} must be >= 0",
                    encoder.noise_std, encoder.resolution));
}

namespace {
std::vector<double> zeros_for(const SimulatedJointDriverConfig& c) {
  c.validate();
  return std::vector<double>(c.node_ids.size(), 0.0);
}
}  // namespace

SimulatedJointDriver::SimulatedJointDriver(can::CanChannel& channel, const Clock& clock,
                                           const SimulatedJointDriverConfig& config)
    : channel_(channel), clock_(clock), config_(config), eel_(config.body, zeros_for(config)) {
  for (std::size_t k = 0; k < config_.node_ids.size(); ++k)
    drives_.emplace_back(config_.node_ids[k], config_.servo, config_.scaling, config_.encoder,
                         config_.seed + k);
}

void SimulatedJointDriver::flush() {
  if (out_.empty()) return;
  send_failures_ += out_.size() - channel_.send_batch(out_);
  out_.clear();
}

void SimulatedJointDriver::power_on() {
  for (SimulatedDrive& d : drives_) d.power_on(clock_.now(), out_);
  flush();
}

void SimulatedJointDriver::deliver(const can::CanFrame& f, Nanoseconds at) {
  for (SimulatedDrive& d : drives_) d.on_frame(f, at, out_);
  flush();  // answer at once (SYNC -> TPDOs, SDO responses)
}

void SimulatedJointDriver::poll() {
  while (auto f = channel_.receive(Nanoseconds{0})) deliver(*f, clock_.now());
}

void SimulatedJointDriver::step() {
  poll();
  advance(clock_.now());
}

void SimulatedJointDriver::advance(Nanoseconds now) {
  const double dt = std::chrono::duration<double>(config_.servo_period).count();
  for (SimulatedDrive& d : drives_) d.step(now, dt, out_);
  if (++servo_steps_since_body_ == config_.servo_steps_per_body_step) {
    read_positions(positions_);  // reused buffer: no allocation per servo step
    eel_.step(servo_steps_since_body_ * dt / config_.seconds_per_unit, positions_);
    servo_steps_since_body_ = 0;
  }
  flush();
  ++steps_;
}

void SimulatedJointDriver::run_for(SteppedClock& clock, Nanoseconds duration) {
  for (Nanoseconds t{0}; t + config_.servo_period <= duration; t += config_.servo_period) {
    step();
    clock.advance(config_.servo_period);
  }
}

void SimulatedJointDriver::run_realtime(const std::atomic<bool>& stop,
                                        const std::function<void(Nanoseconds)>& after_step) {
  // Servo steps are due at t0 + k T. Frames are answered as they arrive while waiting; a
  // late wake-up runs the steps that are due back to back, so simulated time keeps up with
  // real time on a coarse scheduler (user-mode Linux). Only a stall of more than 1 s drops
  // steps (counted in resyncs()). Clock reads are kept few: under user-mode Linux every
  // system call costs tens of microseconds.
  Nanoseconds next = clock_.now() + config_.servo_period;
  while (!stop.load()) {
    Nanoseconds now = clock_.now();
    while (now < next) {
      const auto f = channel_.receive(next - now);
      if (!f) break;  // the wait reached the tick
      deliver(*f, f->timestamp);
      now = clock_.now();
    }
    now = std::max(now, next);
    advance(next);
    if (after_step) after_step(now);
    next += config_.servo_period;
    if (now - next > Nanoseconds{1'000'000'000}) {
      next = clock_.now() + config_.servo_period;
      ++resyncs_;
    }
  }
}

void SimulatedJointDriver::read_positions(std::vector<double>& q) const {
  q.clear();
  q.reserve(drives_.size());
  for (const SimulatedDrive& d : drives_) q.push_back(d.position());
}

std::vector<double> SimulatedJointDriver::joint_positions() const {
  std::vector<double> q;
  read_positions(q);
  return q;
}

void SimulatedJointDriver::inject_emergency(std::size_t k, std::uint16_t code, bool enter_fault) {
  drives_.at(k).inject_emergency(code, enter_fault, out_);
  flush();
}

}  // namespace anguilla::sim
