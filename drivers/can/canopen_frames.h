#pragma once
/// \file
/// CiA 301 frames other than SDO (see sdo_frames.h): COB-IDs of the predefined connection
/// set, NMT, heartbeat / boot-up, SYNC, EMCY and the process data objects the CiA 402 master
/// uses in cyclic synchronous position mode:
///   RPDO1 (0x200 + node, master -> drive): controlword 0x6040 (u16), target position 0x607A
///                                           (i32, counts)                        6 bytes
///   TPDO1 (0x180 + node, drive -> master): statusword 0x6041 (u16), position actual 0x6064
///                                           (i32, counts)                        6 bytes
///   TPDO2 (0x280 + node, drive -> master): velocity actual 0x606C (i32, counts/s) 4 bytes
/// All multi-byte fields are little-endian (CiA 301). Node ids are 1..127.
///
/// Decoders return std::nullopt for a frame that is not a well-formed instance of the message
/// (wrong COB-ID, wrong length, RTR, error frame, reserved values) and, if `why` is given,
/// store the reason there; they never throw on wire data.

#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "drivers/can/can_frame.h"

namespace anguilla::can::canopen {

inline constexpr int kMinNodeId = 1;
inline constexpr int kMaxNodeId = 127;
/// Throws std::invalid_argument naming the value if `node` is not in 1..127.
void check_node_id(int node);

/// Function codes of the predefined connection set (COB-ID = base + node id).
namespace cob {
inline constexpr std::uint32_t kNmt = 0x000;
inline constexpr std::uint32_t kSync = 0x080;
inline constexpr std::uint32_t kEmcy = 0x080;       ///< + node
inline constexpr std::uint32_t kTpdo1 = 0x180;      ///< + node
inline constexpr std::uint32_t kRpdo1 = 0x200;      ///< + node
inline constexpr std::uint32_t kTpdo2 = 0x280;      ///< + node
inline constexpr std::uint32_t kSdoTx = 0x580;      ///< + node, server (drive) -> client
inline constexpr std::uint32_t kSdoRx = 0x600;      ///< + node, client -> server (drive)
inline constexpr std::uint32_t kHeartbeat = 0x700;  ///< + node
}  // namespace cob

/// The function code (COB-ID base) and node id of a standard identifier, node 0 for the
/// broadcast objects NMT and SYNC.
struct CobIdParts {
  std::uint32_t function = 0;
  int node = 0;
};
CobIdParts split_cob_id(std::uint32_t id);

// --- NMT -----------------------------------------------------------------------------------

enum class NmtCommand : std::uint8_t {
  kStart = 0x01,
  kStop = 0x02,
  kEnterPreOperational = 0x80,
  kResetNode = 0x81,
  kResetCommunication = 0x82,
};
const char* to_string(NmtCommand c);

struct NmtRequest {
  NmtCommand command;
  int node;  ///< 0 = every node
};
CanFrame encode_nmt(NmtCommand command, int node);
std::optional<NmtRequest> decode_nmt(const CanFrame& f, std::string* why = nullptr);

/// NMT state as a node reports it in its heartbeat (0x00 is the boot-up message).
enum class NmtState : std::uint8_t {
  kBootUp = 0x00,
  kStopped = 0x04,
  kOperational = 0x05,
  kPreOperational = 0x7F,
};
const char* to_string(NmtState s);

struct Heartbeat {
  int node;
  NmtState state;
};
CanFrame encode_heartbeat(int node, NmtState state);

/// One heartbeat consumer entry (0x1016:01..): bits 16..23 the producer's node id, bits 0..15
/// its timeout [ms] (0 = not monitored), bits 24..31 reserved (0).
constexpr std::uint32_t heartbeat_consumer_entry(int producer_node, std::uint32_t time_ms) {
  return (static_cast<std::uint32_t>(producer_node & 0x7F) << 16) | (time_ms & 0xFFFF);
}
/// CiA 402 abort connection option code (0x6007): the drive's reaction to a communication
/// loss (heartbeat consumer timeout, NMT leaving operational).
inline constexpr std::uint16_t kAbortConnectionNoAction = 0;
inline constexpr std::uint16_t kAbortConnectionFault = 1;
inline constexpr std::uint16_t kAbortConnectionDisableVoltage = 2;
inline constexpr std::uint16_t kAbortConnectionQuickStop = 3;
std::optional<Heartbeat> decode_heartbeat(const CanFrame& f, std::string* why = nullptr);

// --- SYNC ----------------------------------------------------------------------------------

/// SYNC without counter (0 data bytes).
CanFrame encode_sync();
bool is_sync(const CanFrame& f);

// --- EMCY ----------------------------------------------------------------------------------

/// Emergency object: error code (CiA 301 table 21 / CiA 402 codes), error register 0x1001
/// and five manufacturer-specific bytes. Error code 0x0000 means "error reset / no error".
struct Emergency {
  int node = 0;
  std::uint16_t error_code = 0;
  std::uint8_t error_register = 0;
  std::array<std::uint8_t, 5> manufacturer{};
};
CanFrame encode_emcy(const Emergency& e);
std::optional<Emergency> decode_emcy(const CanFrame& f, std::string* why = nullptr);
/// Human description of an EMCY error code (its class, or the exact CiA 402 meaning).
std::string describe_emcy_code(std::uint16_t code);

namespace emcy_code {
inline constexpr std::uint16_t kNoError = 0x0000;
inline constexpr std::uint16_t kGeneric = 0x1000;
inline constexpr std::uint16_t kOverCurrent = 0x2310;
inline constexpr std::uint16_t kMainsOverVoltage = 0x3110;
inline constexpr std::uint16_t kDcLinkOverVoltage = 0x3210;
inline constexpr std::uint16_t kDriveTemperature = 0x4310;
inline constexpr std::uint16_t kHeartbeatError = 0x8130;
inline constexpr std::uint16_t kFollowingError = 0x8611;
}  // namespace emcy_code

// --- PDOs (cyclic synchronous position mode) ------------------------------------------------

struct ControlPdo {  ///< RPDO1
  std::uint16_t controlword = 0;
  std::int32_t target_position = 0;  ///< counts
};
struct StatusPdo {  ///< TPDO1
  std::uint16_t statusword = 0;
  std::int32_t position_actual = 0;  ///< counts
};
struct VelocityPdo {                 ///< TPDO2
  std::int32_t velocity_actual = 0;  ///< counts/s
};

CanFrame encode_control_pdo(int node, const ControlPdo& pdo);
std::optional<ControlPdo> decode_control_pdo(const CanFrame& f, int node,
                                             std::string* why = nullptr);
CanFrame encode_status_pdo(int node, const StatusPdo& pdo);
std::optional<StatusPdo> decode_status_pdo(const CanFrame& f, int node, std::string* why = nullptr);
CanFrame encode_velocity_pdo(int node, const VelocityPdo& pdo);
std::optional<VelocityPdo> decode_velocity_pdo(const CanFrame& f, int node,
                                               std::string* why = nullptr);

// --- little-endian helpers (shared with sdo_frames) ----------------------------------------
void put_u16(std::uint8_t* p, std::uint16_t v);
void put_u32(std::uint8_t* p, std::uint32_t v);
std::uint16_t get_u16(const std::uint8_t* p);
std::uint32_t get_u32(const std::uint8_t* p);

}  // namespace anguilla::can::canopen
