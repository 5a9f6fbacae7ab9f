#include "drivers/can/canopen_frames.h"

#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::can::canopen {

namespace {

bool fail(std::string* why, std::string reason) {
  if (why) *why = std::move(reason);
  return false;
}

/// Common checks: a standard data frame with the given COB-ID and exactly `dlc` bytes.
bool check_frame(const CanFrame& f, std::uint32_t id, int dlc, const char* what, std::string* why) {
  if (f.is_error || f.is_remote || f.is_extended)
    return fail(why, fmt::format("{}: {} is not a standard data frame", what, f.to_string()));
  if (f.id != id)
    return fail(why, fmt::format("{}: COB-ID 0x{:03X}, expected 0x{:03X}", what, f.id, id));
  if (f.dlc != dlc)
    return fail(why, fmt::format("{}: {} data bytes, expected {} (COB-ID 0x{:03X})", what, f.dlc,
                                 dlc, f.id));
  return true;
}

CanFrame frame(std::uint32_t id, std::uint8_t dlc) {
  CanFrame f;
  f.id = id;
  f.dlc = dlc;
  return f;
}

}  // namespace

void put_u16(std::uint8_t* p, std::uint16_t v) {
  p[0] = static_cast<std::uint8_t>(v);
  p[1] = static_cast<std::uint8_t>(v >> 8);
}
void put_u32(std::uint8_t* p, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * i));
}
std::uint16_t get_u16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>(p[0] | (p[1] << 8));
}
std::uint32_t get_u32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | (static_cast<std::uint32_t>(p[1]) << 8) |
         (static_cast<std::uint32_t>(p[2]) << 16) | (static_cast<std::uint32_t>(p[3]) << 24);
}

void check_node_id(int node) {
  if (node < kMinNodeId || node > kMaxNodeId)
    throw std::invalid_argument(fmt::format("CANopen node id {} not in 1..127", node));
}

CobIdParts split_cob_id(std::uint32_t id) {
  if (id == cob::kNmt || id == cob::kSync) return {id, 0};
  return {id & 0x780, static_cast<int>(id & 0x7F)};
}

const char* to_string(NmtCommand c) {
  switch (c) {
    case NmtCommand::kStart:
      return "start";
    case NmtCommand::kStop:
      return "stop";
    case NmtCommand::kEnterPreOperational:
      return "enter pre-operational";
    case NmtCommand::kResetNode:
      return "reset node";
    case NmtCommand::kResetCommunication:
      return "reset communication";
  }
  return "unknown NMT command";
}

CanFrame encode_nmt(NmtCommand command, int node) {
  if (node != 0) check_node_id(node);
  CanFrame f = frame(cob::kNmt, 2);
  f.data[0] = static_cast<std::uint8_t>(command);
  f.data[1] = static_cast<std::uint8_t>(node);
  return f;
}

std::optional<NmtRequest> decode_nmt(const CanFrame& f, std::string* why) {
  if (!check_frame(f, cob::kNmt, 2, "NMT", why)) return std::nullopt;
  const std::uint8_t c = f.data[0];
  if (c != 0x01 && c != 0x02 && c != 0x80 && c != 0x81 && c != 0x82) {
    fail(why, fmt::format("NMT: unknown command specifier 0x{:02X}", c));
    return std::nullopt;
  }
  if (f.data[1] > kMaxNodeId) {
    fail(why, fmt::format("NMT: node id {} > 127", f.data[1]));
    return std::nullopt;
  }
  return NmtRequest{static_cast<NmtCommand>(c), f.data[1]};
}

const char* to_string(NmtState s) {
  switch (s) {
    case NmtState::kBootUp:
      return "boot-up";
    case NmtState::kStopped:
      return "stopped";
    case NmtState::kOperational:
      return "operational";
    case NmtState::kPreOperational:
      return "pre-operational";
  }
  return "unknown NMT state";
}

CanFrame encode_heartbeat(int node, NmtState state) {
  check_node_id(node);
  CanFrame f = frame(cob::kHeartbeat + static_cast<std::uint32_t>(node), 1);
  f.data[0] = static_cast<std::uint8_t>(state);
  return f;
}

std::optional<Heartbeat> decode_heartbeat(const CanFrame& f, std::string* why) {
  const CobIdParts parts = split_cob_id(f.id);
  if (parts.function != cob::kHeartbeat || parts.node == 0) {
    fail(why, fmt::format("heartbeat: COB-ID 0x{:03X} is not 0x701..0x77F", f.id));
    return std::nullopt;
  }
  if (!check_frame(f, f.id, 1, "heartbeat", why)) return std::nullopt;
  const std::uint8_t s = f.data[0] & 0x7F;  // bit 7 is the node-guarding toggle
  if (s != 0x00 && s != 0x04 && s != 0x05 && s != 0x7F) {
    fail(why, fmt::format("heartbeat of node {}: unknown NMT state 0x{:02X}", parts.node, s));
    return std::nullopt;
  }
  return Heartbeat{parts.node, static_cast<NmtState>(s)};
}

CanFrame encode_sync() { return frame(cob::kSync, 0); }

bool is_sync(const CanFrame& f) {
  return !f.is_error && !f.is_remote && !f.is_extended && f.id == cob::kSync && f.dlc <= 1;
}

CanFrame encode_emcy(const Emergency& e) {
  check_node_id(e.node);
  CanFrame f = frame(cob::kEmcy + static_cast<std::uint32_t>(e.node), 8);
  put_u16(&f.data[0], e.error_code);
  f.data[2] = e.error_register;
  for (int i = 0; i < 5; ++i) f.data[3 + i] = e.manufacturer[i];
  return f;
}

std::optional<Emergency> decode_emcy(const CanFrame& f, std::string* why) {
  const CobIdParts parts = split_cob_id(f.id);
  if (parts.function != cob::kEmcy || parts.node == 0) {
    fail(why, fmt::format("EMCY: COB-ID 0x{:03X} is not 0x081..0x0FF", f.id));
    return std::nullopt;
  }
  if (!check_frame(f, f.id, 8, "EMCY", why)) return std::nullopt;
  Emergency e;
  e.node = parts.node;
  e.error_code = get_u16(&f.data[0]);
  e.error_register = f.data[2];
  for (int i = 0; i < 5; ++i) e.manufacturer[i] = f.data[3 + i];
  return e;
}

std::string describe_emcy_code(std::uint16_t code) {
  switch (code) {
    case emcy_code::kNoError:
      return "error reset or no error";
    case emcy_code::kOverCurrent:
      return "continuous over-current";
    case emcy_code::kMainsOverVoltage:
      return "mains over-voltage";
    case emcy_code::kDcLinkOverVoltage:
      return "DC-link over-voltage";
    case emcy_code::kDriveTemperature:
      return "drive temperature";
    case 0x8110:
      return "CAN overrun (objects lost)";
    case 0x8120:
      return "CAN in error passive mode";
    case emcy_code::kHeartbeatError:
      return "life guard or heartbeat error";
    case 0x8140:
      return "recovered from bus-off";
    case emcy_code::kFollowingError:
      return "following error";
    default:
      break;
  }
  switch (code >> 12) {
    case 0x1:
      return fmt::format("generic error (0x{:04X})", code);
    case 0x2:
      return fmt::format("current (0x{:04X})", code);
    case 0x3:
      return fmt::format("voltage (0x{:04X})", code);
    case 0x4:
      return fmt::format("temperature (0x{:04X})", code);
    case 0x5:
      return fmt::format("device hardware (0x{:04X})", code);
    case 0x6:
      return fmt::format("device software (0x{:04X})", code);
    case 0x7:
      return fmt::format("additional modules (0x{:04X})", code);
    case 0x8:
      return fmt::format("monitoring (0x{:04X})", code);
    case 0x9:
      return fmt::format("external error (0x{:04X})", code);
    case 0xF:
      return fmt::format("device specific (0x{:04X})", code);
    default:
      return fmt::format("unknown error code 0x{:04X}", code);
  }
}

CanFrame encode_control_pdo(int node, const ControlPdo& pdo) {
  check_node_id(node);
  CanFrame f = frame(cob::kRpdo1 + static_cast<std::uint32_t>(node), 6);
  put_u16(&f.data[0], pdo.controlword);
  put_u32(&f.data[2], static_cast<std::uint32_t>(pdo.target_position));
  return f;
}

std::optional<ControlPdo> decode_control_pdo(const CanFrame& f, int node, std::string* why) {
  if (!check_frame(f, cob::kRpdo1 + static_cast<std::uint32_t>(node), 6, "RPDO1", why))
    return std::nullopt;
  return ControlPdo{get_u16(&f.data[0]), static_cast<std::int32_t>(get_u32(&f.data[2]))};
}

CanFrame encode_status_pdo(int node, const StatusPdo& pdo) {
  check_node_id(node);
  CanFrame f = frame(cob::kTpdo1 + static_cast<std::uint32_t>(node), 6);
  put_u16(&f.data[0], pdo.statusword);
  put_u32(&f.data[2], static_cast<std::uint32_t>(pdo.position_actual));
  return f;
}

std::optional<StatusPdo> decode_status_pdo(const CanFrame& f, int node, std::string* why) {
  if (!check_frame(f, cob::kTpdo1 + static_cast<std::uint32_t>(node), 6, "TPDO1", why))
    return std::nullopt;
  return StatusPdo{get_u16(&f.data[0]), static_cast<std::int32_t>(get_u32(&f.data[2]))};
}

CanFrame encode_velocity_pdo(int node, const VelocityPdo& pdo) {
  check_node_id(node);
  CanFrame f = frame(cob::kTpdo2 + static_cast<std::uint32_t>(node), 4);
  put_u32(&f.data[0], static_cast<std::uint32_t>(pdo.velocity_actual));
  return f;
}

std::optional<VelocityPdo> decode_velocity_pdo(const CanFrame& f, int node, std::string* why) {
  if (!check_frame(f, cob::kTpdo2 + static_cast<std::uint32_t>(node), 4, "TPDO2", why))
    return std::nullopt;
  return VelocityPdo{static_cast<std::int32_t>(get_u32(&f.data[0]))};
}

}  // namespace anguilla::can::canopen
