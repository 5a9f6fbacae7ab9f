#include "drivers/can/can_bus_error.h"

#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::can {

std::string CanBusError::to_string() const {
  std::string s;
  auto add = [&s](bool flag, const char* what) {
    if (!flag) return;
    if (!s.empty()) s += ", ";
    s += what;
  };
  add(bus_off, "bus-off");
  add(error_passive, "error-passive");
  add(error_warning, "error-warning");
  add(controller_problem && !error_passive && !error_warning, "controller problem");
  add(protocol_violation, "protocol violation");
  add(no_ack, "no ACK");
  add(restarted, "controller restarted");
  if (s.empty()) s = fmt::format("error class 0x{:03X}", error_class);
  return s;
}

CanBusError decode_bus_error(const CanFrame& frame) {
  if (!frame.is_error)
    throw std::invalid_argument(
        fmt::format("decode_bus_error: frame {} is not an error frame", frame.to_string()));
  namespace ec = can_error_class;
  namespace ctl = can_error_controller;
  CanBusError e;
  e.error_class = frame.id;
  e.bus_off = frame.id & ec::kBusOff;
  e.controller_problem = frame.id & ec::kController;
  e.protocol_violation = frame.id & ec::kProtocol;
  e.no_ack = frame.id & ec::kNoAck;
  e.restarted = frame.id & ec::kRestarted;
  if (e.controller_problem && frame.dlc >= 2) {
    const std::uint8_t c = frame.data[1];
    e.error_passive = c & (ctl::kRxPassive | ctl::kTxPassive);
    e.error_warning = c & (ctl::kRxWarning | ctl::kTxWarning);
  }
  return e;
}

CanFrame encode_bus_error(const CanBusError& error) {
  namespace ec = can_error_class;
  namespace ctl = can_error_controller;
  CanFrame f;
  f.is_error = true;
  f.dlc = 8;
  if (error.bus_off) f.id |= ec::kBusOff;
  if (error.protocol_violation) f.id |= ec::kProtocol;
  if (error.no_ack) f.id |= ec::kNoAck;
  if (error.restarted) f.id |= ec::kRestarted;
  if (error.error_passive || error.error_warning || error.controller_problem) {
    f.id |= ec::kController;
    if (error.error_passive) f.data[1] |= ctl::kRxPassive | ctl::kTxPassive;
    if (error.error_warning) f.data[1] |= ctl::kRxWarning | ctl::kTxWarning;
  }
  return f;
}

}  // namespace anguilla::can
