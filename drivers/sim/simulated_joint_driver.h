#pragma once
/// \file
/// SimulatedJointDriver: the simulated REEL II joint hardware on a CanChannel: N
/// SimulatedDrives (one per joint, node ids from configuration) plus the SimulatedEel they
/// move. It stands in for the robot, in-process on a VirtualCanBus with a SteppedClock
/// (deterministic, faster than real time) or as its own process on vcan0/can0
/// (`anguilla sim --can vcan0`, run_realtime()).
///
/// Every servo period (default 1 ms) step() handles the frames received so far (a SYNC is
/// answered at once), advances the servos (and, every servo_steps_per_body_step periods, the
/// body), and sends what the drives produced.
///
/// Example (in-process):
///   SteppedClock clock;  VirtualCanBus bus(clock);
///   auto sim_channel = bus.open("sim");
///   SimulatedJointDriver sim(*sim_channel, clock, SimulatedJointDriverConfig{});
///   sim.power_on();
///   ... each control period: master.cycle(); sim.run_for(clock, 5ms);
///   sim.drive(2).set_stuck(true);              // fault injection
///   BodyPose truth = sim.body_pose();          // ground truth for tests

#include <atomic>
#include <cstdint>
#include <functional>
#include <vector>

#include "drivers/can/can_channel.h"
#include "drivers/can/joint_scaling.h"
#include "drivers/sim/servo_axis.h"
#include "drivers/sim/simulated_drive.h"
#include "drivers/sim/simulated_eel.h"
#include "runtime/clock/clock.h"

namespace anguilla::sim {

struct SimulatedJointDriverConfig {
  std::vector<int> node_ids{1, 2, 3, 4};  ///< joint k is driven by node_ids[k]
  ServoParameters servo;
  can::JointScaling scaling;  ///< must match the master's
  EncoderModel encoder;
  model::EelParameters body = default_plant_parameters();
  can::Nanoseconds servo_period{1'000'000};  ///< 1 ms
  /// The body is integrated (one RK4 step, the joints moving linearly between the servo
  /// positions at its ends) every `servo_steps_per_body_step` servo periods. 5 (a 200 Hz
  /// control period) agrees with 1 to ~2e-6 m over a gait period at a fifth of the cost
  /// (simulated_eel_test); the drives and their servos always run every servo period.
  int servo_steps_per_body_step = 1;
  /// The servo_steps_per_body_step of a physics period: the nearest whole number of servo
  /// periods, 1 to kMaxServoStepsPerBodyStep (a physics period shorter than the servo period
  /// integrates every servo step). The robot file's sim.physics_period_s and `anguilla sim
  /// --servo-period-us` both go through it.
  static int servo_steps_for(double physics_period_s, double servo_period_s);
  static constexpr int kMaxServoStepsPerBodyStep = 1000;
  std::uint64_t seed = 1;  ///< encoder noise draws (per drive: seed + k)
  /// Seconds per model time unit of `body` (runtime/model/units.h): the body is integrated in
  /// model time, dt / seconds_per_unit per servo period; its poses are in model lengths.
  double seconds_per_unit = 1.0;
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

class SimulatedJointDriver {
 public:
  SimulatedJointDriver(can::CanChannel& channel, const Clock& clock,
                       const SimulatedJointDriverConfig& config);

  /// Every drive sends its boot-up message.
  void power_on();
  /// Handles every frame due now.
  void poll();
  /// One servo period at the clock's current time: poll, servos, body, transmit.
  void step();
  /// Stepped clock only: step() and advance the clock, servo period by servo period, for
  /// `duration` (rounded down to whole servo periods).
  void run_for(SteppedClock& clock, can::Nanoseconds duration);
  /// Real time (SteadyClock): step() every servo period, answering frames as they arrive,
  /// until `stop` becomes true. `after_step` (optional) runs in the same thread after each
  /// step with the step's time: the place to inject faults or read the pose without data races.
  void run_realtime(const std::atomic<bool>& stop,
                    const std::function<void(can::Nanoseconds now)>& after_step = {});

  std::size_t joint_count() const { return drives_.size(); }
  SimulatedDrive& drive(std::size_t k) { return drives_.at(k); }
  const SimulatedDrive& drive(std::size_t k) const { return drives_.at(k); }
  BodyPose body_pose() const { return eel_.pose(); }
  const SimulatedEel& body() const { return eel_; }
  /// The body, for disturbances (SimulatedEel::set_current, push).
  SimulatedEel& body() { return eel_; }
  std::vector<double> joint_positions() const;
  /// Frames the channel refused to send.
  std::uint64_t send_failures() const { return send_failures_; }
  /// Servo steps taken (simulated time = steps * servo period).
  std::uint64_t steps() const { return steps_; }
  /// Times run_realtime() fell more than 1 s behind and dropped steps.
  std::uint64_t resyncs() const { return resyncs_; }

  /// Joint k's drive sends EMCY `code` now (and enters fault if enter_fault).
  void inject_emergency(std::size_t k, std::uint16_t code, bool enter_fault);

 private:
  void flush();
  void read_positions(std::vector<double>& q) const;  ///< q = every drive's position
  /// Hands `f` to every drive as received at `at` and sends their answers.
  void deliver(const can::CanFrame& f, can::Nanoseconds at);
  void advance(can::Nanoseconds now);  ///< servos and body by one servo period, then transmit

  can::CanChannel& channel_;
  const Clock& clock_;
  SimulatedJointDriverConfig config_;
  std::vector<SimulatedDrive> drives_;
  SimulatedEel eel_;
  std::vector<can::CanFrame> out_;
  std::vector<double> positions_;  ///< advance()'s joint angles, kept to reuse its capacity
  std::uint64_t send_failures_ = 0;
  std::uint64_t steps_ = 0;
  std::uint64_t resyncs_ = 0;
  int servo_steps_since_body_ = 0;  ///< servo periods the body has not been advanced over
};

}  // namespace anguilla::sim
