#pragma once
/// \file
/// The simulated driver's fault kinds, in one place for `anguilla sim --fault` and the mission
/// test API's sim.fault{kind=, joint=, at=}:
///   drop-heartbeat  the drive stops sending its heartbeat
///   stuck           the joint stops moving (the servo holds it)
///   refuse-sdo      SDO requests are aborted
///   bus-off         the drive leaves the bus (sends nothing)
///   corrupt         its next 10 frames are corrupted
///   emcy            an EMCY (drive temperature), no fault
///   fault           an EMCY (over-current) and the drive enters fault

#include <span>
#include <string>
#include <string_view>

#include "drivers/sim/simulated_joint_driver.h"

namespace anguilla::sim {

std::span<const std::string_view> fault_kinds();
/// "drop-heartbeat, stuck, ..." for messages.
std::string fault_kind_list();
/// Applies fault `kind` to joint `joint` (0-based). Throws std::invalid_argument naming an
/// unknown kind or joint.
void apply_fault(SimulatedJointDriver& driver, std::size_t joint, std::string_view kind);

}  // namespace anguilla::sim
