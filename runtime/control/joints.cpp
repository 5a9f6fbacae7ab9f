#include "runtime/control/joints.h"

#include "drivers/can/socket_can_channel.h"
#include "drivers/can/virtual_can_bus.h"
#include "runtime/control/realtime_priority.h"

namespace anguilla::control {

SimulatedJoints::SimulatedJoints(const sim::InProcessJointsConfig& config) : joints_(config) {}

void SimulatedJoints::after_cycle() {
  joints_.sim.run_for(joints_.clock, joints_.master.config().control_period);
}

bool SimulatedJoints::with_simulator(const std::function<void(sim::SimulatedJointDriver&)>& fn) {
  fn(joints_.sim);
  return true;
}

namespace {
sim::SimulatedJointDriverConfig matching(const can::MasterConfig& master,
                                         sim::SimulatedJointDriverConfig s) {
  s.node_ids.clear();
  for (const can::DriveConfig& d : master.drives) s.node_ids.push_back(d.node_id);
  if (!master.drives.empty()) s.scaling = master.drives.front().scaling;
  return s;
}
}  // namespace

RealtimeSimulatedJoints::RealtimeSimulatedJoints(const can::MasterConfig& master,
                                                 const sim::SimulatedJointDriverConfig& sim)
    : bus_(clock_),
      master_channel_(bus_.open("master")),
      sim_channel_(bus_.open("sim")),
      sim_(std::make_unique<sim::SimulatedJointDriver>(*sim_channel_, clock_,
                                                       matching(master, sim))),
      master_(std::make_unique<can::Cia402Master>(*master_channel_, clock_, master)) {
  truth_ = sim_->body_pose();
  sim_->power_on();
  thread_ = std::thread([this] {
    // Like the robot's drives, the simulated ones must not be starved by the host.
    try_realtime_priority(85, "simulated joint driver");
    sim_->run_realtime(stop_, [this](Nanoseconds) {
      std::vector<std::function<void(sim::SimulatedJointDriver&)>> todo;
      {
        std::lock_guard lock(mutex_);
        truth_ = sim_->body_pose();
        todo.swap(pending_);
      }
      for (auto& fn : todo) fn(*sim_);
    });
  });
}

RealtimeSimulatedJoints::~RealtimeSimulatedJoints() {
  stop_ = true;
  thread_.join();
}

std::optional<sim::BodyPose> RealtimeSimulatedJoints::truth() const {
  std::lock_guard lock(mutex_);
  return truth_;
}

bool RealtimeSimulatedJoints::with_simulator(
    const std::function<void(sim::SimulatedJointDriver&)>& fn) {
  std::lock_guard lock(mutex_);
  pending_.push_back(fn);
  return true;
}

SocketCanJoints::SocketCanJoints(const std::string& interface, const can::MasterConfig& master)
    : channel_(std::make_unique<can::SocketCanChannel>(interface)),
      master_(std::make_unique<can::Cia402Master>(*channel_, clock_, master)) {}

}  // namespace anguilla::control
