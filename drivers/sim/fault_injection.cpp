#include "drivers/sim/fault_injection.h"

#include <array>
#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "drivers/can/canopen_frames.h"

namespace anguilla::sim {

namespace {
constexpr std::array<std::string_view, 7> kFaultKinds{
    "drop-heartbeat", "stuck", "refuse-sdo", "bus-off", "corrupt", "emcy", "fault"};
}

std::span<const std::string_view> fault_kinds() { return kFaultKinds; }

std::string fault_kind_list() { return fmt::format("{}", fmt::join(kFaultKinds, ", ")); }

void apply_fault(SimulatedJointDriver& driver, std::size_t joint, std::string_view kind) {
  if (joint >= driver.joint_count())
    throw std::invalid_argument(fmt::format("fault on joint {}: the driver has {} joints",
                                            joint + 1, driver.joint_count()));
  SimulatedDrive& d = driver.drive(joint);
  if (kind == "drop-heartbeat") {
    d.set_heartbeat_dropped(true);
  } else if (kind == "stuck") {
    d.set_stuck(true);
  } else if (kind == "refuse-sdo") {
    d.set_sdo_refused(true);
  } else if (kind == "bus-off") {
    d.set_bus_off(true);
  } else if (kind == "corrupt") {
    d.corrupt_next_frames(10);
  } else if (kind == "emcy") {
    driver.inject_emergency(joint, can::canopen::emcy_code::kDriveTemperature, false);
  } else if (kind == "fault") {
    driver.inject_emergency(joint, can::canopen::emcy_code::kOverCurrent, true);
  } else {
    throw std::invalid_argument(
        fmt::format("unknown fault kind '{}' (one of: {})", kind, fault_kind_list()));
  }
}

}  // namespace anguilla::sim
