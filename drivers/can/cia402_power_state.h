#pragma once
/// \file
/// The CiA 402 power state machine ("device control"), shared by the master (which decodes
/// the statusword 0x6041 and chooses the next controlword 0x6040) and the simulated drives
/// (which apply controlwords and report statuswords).
///
/// States and their statusword patterns (mask, value), bit 0 ready to switch on, 1 switched
/// on, 2 operation enabled, 3 fault, 5 quick stop (0 = quick stop active), 6 switch on
/// disabled:
///   not ready to switch on  0x4F 0x00      switch on disabled     0x4F 0x40
///   ready to switch on      0x6F 0x21      switched on            0x6F 0x23
///   operation enabled       0x6F 0x27      quick stop active      0x6F 0x07
///   fault reaction active   0x4F 0x0F      fault                  0x4F 0x08
/// Controlword commands (mask, value):
///   shutdown 0x87 0x06, switch on 0x8F 0x07, enable operation 0x8F 0x0F,
///   disable voltage 0x82 0x00, quick stop 0x86 0x02, fault reset: bit 7 rising edge.
/// Transitions are CiA 402's T1..T16 (T16, quick stop -> operation enabled, is supported).

#include <cstdint>
#include <optional>

namespace anguilla::can::cia402 {

enum class PowerState {
  kNotReadyToSwitchOn,
  kSwitchOnDisabled,
  kReadyToSwitchOn,
  kSwitchedOn,
  kOperationEnabled,
  kQuickStopActive,
  kFaultReactionActive,
  kFault,
};
const char* to_string(PowerState s);

enum class Command {
  kShutdown,
  kSwitchOn,
  kEnableOperation,  ///< also "disable operation" is kSwitchOn from operation enabled
  kDisableVoltage,
  kQuickStop,
  kFaultReset,
};
const char* to_string(Command c);

namespace controlword {
inline constexpr std::uint16_t kShutdown = 0x0006;
inline constexpr std::uint16_t kSwitchOn = 0x0007;
inline constexpr std::uint16_t kEnableOperation = 0x000F;
inline constexpr std::uint16_t kDisableVoltage = 0x0000;
inline constexpr std::uint16_t kQuickStop = 0x0002;
inline constexpr std::uint16_t kFaultReset = 0x0080;
}  // namespace controlword

namespace statusword {
inline constexpr std::uint16_t kFaultBit = 0x0008;
inline constexpr std::uint16_t kVoltageEnabled = 0x0010;
inline constexpr std::uint16_t kWarning = 0x0080;
inline constexpr std::uint16_t kRemote = 0x0200;
inline constexpr std::uint16_t kTargetReached = 0x0400;
inline constexpr std::uint16_t kFollowsCommand = 0x1000;  ///< CSP: target position used
inline constexpr std::uint16_t kFollowingError = 0x2000;
}  // namespace statusword

/// The state a statusword reports; nullopt for a pattern CiA 402 does not define.
std::optional<PowerState> decode_statusword(std::uint16_t sw);
/// The state bits of a statusword for `s` (voltage-enabled set where it applies; the
/// mode-specific bits 10, 12, 13 are the caller's).
std::uint16_t encode_statusword(PowerState s);

/// The command a controlword carries given the previous controlword (fault reset is a
/// rising edge of bit 7); nullopt for patterns that are no command.
std::optional<Command> decode_controlword(std::uint16_t cw, std::uint16_t previous_cw);
std::uint16_t encode_controlword(Command c);

/// Drive side: the state after applying `command` in `state` (unchanged if the command is
/// not a transition from that state). Fault states are left only by fault reset.
PowerState apply_command(PowerState state, Command command);

/// What the master wants a drive to be in.
enum class PowerGoal {
  kDisabled,          ///< switch on disabled (voltage off)
  kOperationEnabled,  ///< following the target positions
  kQuickStop,         ///< stopped by the drive's quick stop ramp, then held
};

/// Master side: the controlword that moves a drive in `state` one transition towards `goal`.
/// A drive in fault stays there (controlword 0) unless `fault_reset` is true, in which case
/// the controlword alternates 0x0000 / 0x0080 by `previous_cw` to make the rising edge.
std::uint16_t next_controlword(PowerState state, PowerGoal goal, bool fault_reset,
                               std::uint16_t previous_cw);

}  // namespace anguilla::can::cia402
