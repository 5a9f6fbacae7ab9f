#pragma once
/// \file
/// Decoding of CAN error frames into what a caller acts on (bus-off, error-passive, ...).
///
/// The encoding is Linux SocketCAN's (<linux/can/error.h>): the error class is in the
/// identifier (CAN_ERR_TX_TIMEOUT 0x001, CAN_ERR_LOSTARB 0x002, CAN_ERR_CRTL 0x004,
/// CAN_ERR_PROT 0x008, CAN_ERR_TRX 0x010, CAN_ERR_ACK 0x020, CAN_ERR_BUSOFF 0x040,
/// CAN_ERR_BUSERROR 0x080, CAN_ERR_RESTARTED 0x100), controller details in data[1]
/// (CAN_ERR_CRTL_RX/TX_WARNING 0x04/0x08, RX/TX_PASSIVE 0x10/0x20, ACTIVE 0x40). The
/// VirtualCanBus uses the same encoding so that fault tests exercise the same decoder.

#include <cstdint>
#include <string>

#include "drivers/can/can_frame.h"

namespace anguilla::can {

namespace can_error_class {
inline constexpr std::uint32_t kTxTimeout = 0x001;
inline constexpr std::uint32_t kLostArbitration = 0x002;
inline constexpr std::uint32_t kController = 0x004;
inline constexpr std::uint32_t kProtocol = 0x008;
inline constexpr std::uint32_t kTransceiver = 0x010;
inline constexpr std::uint32_t kNoAck = 0x020;
inline constexpr std::uint32_t kBusOff = 0x040;
inline constexpr std::uint32_t kBusError = 0x080;
inline constexpr std::uint32_t kRestarted = 0x100;
/// Every class (the CAN_RAW_ERR_FILTER mask SocketCanChannel installs).
inline constexpr std::uint32_t kAll = 0x1FFFFFFF;
}  // namespace can_error_class

namespace can_error_controller {
inline constexpr std::uint8_t kRxWarning = 0x04;
inline constexpr std::uint8_t kTxWarning = 0x08;
inline constexpr std::uint8_t kRxPassive = 0x10;
inline constexpr std::uint8_t kTxPassive = 0x20;
inline constexpr std::uint8_t kActive = 0x40;
}  // namespace can_error_controller

struct CanBusError {
  bool bus_off = false;
  bool error_passive = false;       ///< rx or tx error counter >= 128
  bool error_warning = false;       ///< rx or tx error counter >= 96
  bool controller_problem = false;  ///< any CAN_ERR_CRTL report
  bool protocol_violation = false;
  bool no_ack = false;
  bool restarted = false;
  std::uint32_t error_class = 0;  ///< the raw class bits

  /// "bus-off, error-passive" etc.
  std::string to_string() const;
};

/// Decodes an error frame (frame.is_error must be true; throws std::invalid_argument otherwise).
CanBusError decode_bus_error(const CanFrame& frame);
/// The error frame a controller reports for `error` (used by VirtualCanBus fault injection).
CanFrame encode_bus_error(const CanBusError& error);

}  // namespace anguilla::can
