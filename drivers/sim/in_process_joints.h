#pragma once
/// \file
/// InProcessJoints: the CiA 402 master and the simulated joint driver wired together on a
/// VirtualCanBus under a SteppedClock, the setup of the integration tests, the benchmarks
/// and the embedded demo. Deterministic: the same calls give the same frames and numbers.
///
/// Example:
///   InProcessJoints joints;                         // REEL II: nodes 1..4, 200 Hz
///   if (!joints.bring_up()) throw ...;              // start + enable, stepped
///   for (...) { joints.master.set_target_positions(r); joints.cycle(); }

#include <memory>

#include "drivers/can/cia402_master.h"
#include "drivers/can/virtual_can_bus.h"
#include "drivers/sim/simulated_joint_driver.h"
#include "runtime/clock/clock.h"

namespace anguilla::sim {

struct InProcessJointsConfig {
  can::MasterConfig master = can::MasterConfig::with_nodes({1, 2, 3, 4});
  SimulatedJointDriverConfig sim;  ///< node ids and scaling are taken from `master`
  can::VirtualCanBusOptions bus;
};

struct InProcessJoints {
  explicit InProcessJoints(const InProcessJointsConfig& config = {});

  /// One control period: master.cycle(), then the drives for one period of stepped time.
  void cycle();
  /// master.start() and enable(), then cycles until every drive is operation enabled.
  /// Returns false if that takes more than max_cycles.
  bool bring_up(int max_cycles = 400);

  SteppedClock clock;
  can::VirtualCanBus bus;
  std::unique_ptr<can::CanChannel> master_channel;  ///< endpoint "master"
  std::unique_ptr<can::CanChannel> sim_channel;     ///< endpoint "sim"
  SimulatedJointDriver sim;
  can::Cia402Master master;
};

}  // namespace anguilla::sim
