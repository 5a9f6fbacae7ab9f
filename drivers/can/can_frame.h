#pragma once
/// \file
/// A classic CAN 2.0 frame (at most 8 data bytes) as the drivers see it, independent of the
/// transport (SocketCAN or the in-process VirtualCanBus).
///
/// Conventions:
/// - `id` is the 11-bit (standard) or 29-bit (extended) identifier, without flag bits.
/// - Error frames (`is_error`) carry the Linux SocketCAN error class in `id` (the CAN_ERR_*
///   bits of <linux/can/error.h>, e.g. 0x40 = bus-off) and its details in `data`; see
///   can_bus_error.h for the decoded form.
/// - `timestamp` is the reception time on the monotonic clock of the receiving side (the
///   Clock of a VirtualCanBus, CLOCK_MONOTONIC for SocketCanChannel) in nanoseconds; zero for
///   frames that were never received.

#include <array>
#include <chrono>
#include <cstdint>
#include <initializer_list>
#include <string>

namespace anguilla::can {

/// Monotonic time in nanoseconds since an unspecified epoch (the clock's).
using Nanoseconds = std::chrono::nanoseconds;

inline constexpr std::uint32_t kMaxStandardId = 0x7FF;
inline constexpr std::uint32_t kMaxExtendedId = 0x1FFFFFFF;

struct CanFrame {
  std::uint32_t id = 0;      ///< identifier (11 or 29 bits), or error class if is_error
  std::uint8_t dlc = 0;      ///< number of data bytes, 0..8
  bool is_extended = false;  ///< 29-bit identifier
  bool is_remote = false;    ///< remote transmission request (no data)
  bool is_error = false;     ///< error frame reported by the controller/driver
  std::array<std::uint8_t, 8> data{};
  Nanoseconds timestamp{0};  ///< reception time, monotonic clock

  /// A standard-identifier data frame with the given bytes (at most 8; throws otherwise).
  static CanFrame make(std::uint32_t id, std::initializer_list<std::uint8_t> bytes);
  /// Throws std::invalid_argument naming the offending field if the frame is not a valid
  /// classic CAN frame (dlc > 8, id out of range for its format).
  void validate() const;
  /// candump-like text: "181#0F0210270000" (error frames: "ERR 040#...").
  std::string to_string() const;
};

bool operator==(const CanFrame& a, const CanFrame& b);  ///< ignores timestamps

}  // namespace anguilla::can
