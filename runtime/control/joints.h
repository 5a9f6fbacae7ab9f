#pragma once
/// \file
/// Joints: the CiA 402 master and what is behind it, for the control loop.
///
/// - SimulatedJoints (`--sim --fast`): master and simulated drives in-process on a
///   VirtualCanBus under a SteppedClock (sim::InProcessJoints): deterministic, as fast as the
///   CPU allows; after_cycle() runs the drives and the eel physics for one control period.
/// - RealtimeSimulatedJoints (`--sim`): the same on a SteadyClock, the simulated driver in a
///   thread of its own (run_realtime), so the loop meets real time like on the robot.
/// - SocketCanJoints (`--can IFACE`): the master on SocketCAN (real drives, or
///   `anguilla sim --can vcan0` in another process).
/// truth() is the simulated body's pose where there is one (the run log's "truth").

#include <atomic>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "drivers/can/cia402_master.h"
#include "drivers/can/master_config.h"
#include "drivers/sim/in_process_joints.h"
#include "drivers/sim/simulated_joint_driver.h"
#include "runtime/clock/clock.h"

namespace anguilla::control {

class Joints {
 public:
  virtual ~Joints() = default;
  virtual can::Cia402Master& master() = 0;
  virtual const Clock& clock() const = 0;
  virtual bool stepped() const = 0;
  /// Stepped backends: advance the drives (and body) by one control period.
  virtual void after_cycle() {}
  /// Ground truth of the simulated body (nullopt on hardware).
  virtual std::optional<sim::BodyPose> truth() const { return std::nullopt; }
  /// The simulated driver, for fault injection (nullptr on hardware). Stepped backends only
  /// may touch it from the control thread; the real-time one through with_simulator().
  virtual sim::SimulatedJointDriver* simulator() { return nullptr; }
  /// Runs `fn` on the simulated driver between two of its servo steps (any backend with a
  /// simulator; false without one).
  virtual bool with_simulator(const std::function<void(sim::SimulatedJointDriver&)>& fn) = 0;
  /// Whether there is a simulated driver behind the master (with_simulator() takes work).
  virtual bool simulated() const = 0;
};

class SimulatedJoints final : public Joints {
 public:
  explicit SimulatedJoints(const sim::InProcessJointsConfig& config);
  can::Cia402Master& master() override { return joints_.master; }
  const Clock& clock() const override { return joints_.clock; }
  bool stepped() const override { return true; }
  void after_cycle() override;
  std::optional<sim::BodyPose> truth() const override { return joints_.sim.body_pose(); }
  sim::SimulatedJointDriver* simulator() override { return &joints_.sim; }
  bool with_simulator(const std::function<void(sim::SimulatedJointDriver&)>& fn) override;
  bool simulated() const override { return true; }

 private:
  sim::InProcessJoints joints_;
};

class RealtimeSimulatedJoints final : public Joints {
 public:
  RealtimeSimulatedJoints(const can::MasterConfig& master,
                          const sim::SimulatedJointDriverConfig& sim);
  ~RealtimeSimulatedJoints() override;
  can::Cia402Master& master() override { return *master_; }
  const Clock& clock() const override { return clock_; }
  bool stepped() const override { return false; }
  std::optional<sim::BodyPose> truth() const override;
  bool with_simulator(const std::function<void(sim::SimulatedJointDriver&)>& fn) override;
  bool simulated() const override { return true; }

 private:
  SteadyClock clock_;
  can::VirtualCanBus bus_;
  std::unique_ptr<can::CanChannel> master_channel_, sim_channel_;
  std::unique_ptr<sim::SimulatedJointDriver> sim_;
  std::unique_ptr<can::Cia402Master> master_;
  mutable std::mutex mutex_;  // guards truth_ and pending_
  sim::BodyPose truth_;
  std::vector<std::function<void(sim::SimulatedJointDriver&)>> pending_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

class SocketCanJoints final : public Joints {
 public:
  SocketCanJoints(const std::string& interface, const can::MasterConfig& master);
  can::Cia402Master& master() override { return *master_; }
  const Clock& clock() const override { return clock_; }
  bool stepped() const override { return false; }
  bool with_simulator(const std::function<void(sim::SimulatedJointDriver&)>&) override {
    return false;
  }
  bool simulated() const override { return false; }

 private:
  SteadyClock clock_;
  std::unique_ptr<can::CanChannel> channel_;
  std::unique_ptr<can::Cia402Master> master_;
};

}  // namespace anguilla::control
