#include "drivers/sim/in_process_joints.h"

namespace anguilla::sim {

namespace {
SimulatedJointDriverConfig matching_sim(const InProcessJointsConfig& c) {
  SimulatedJointDriverConfig s = c.sim;
  s.node_ids.clear();
  for (const can::DriveConfig& d : c.master.drives) s.node_ids.push_back(d.node_id);
  if (!c.master.drives.empty()) s.scaling = c.master.drives.front().scaling;
  return s;
}
}  // namespace

InProcessJoints::InProcessJoints(const InProcessJointsConfig& config)
    : bus(clock, config.bus),
      master_channel(bus.open("master")),
      sim_channel(bus.open("sim")),
      sim(*sim_channel, clock, matching_sim(config)),
      master(*master_channel, clock, config.master) {
  sim.power_on();
}

void InProcessJoints::cycle() {
  master.cycle();
  sim.run_for(clock, master.config().control_period);
}

bool InProcessJoints::bring_up(int max_cycles) {
  master.start();
  master.enable();
  for (int k = 0; k < max_cycles; ++k) {
    cycle();
    if (master.all_operation_enabled()) return true;
  }
  return false;
}

}  // namespace anguilla::sim
