#pragma once
/// \file
/// The PDO layout of cyclic synchronous position mode (canopen_frames.h), as CiA 301
/// communication (0x1400 / 0x1800 + n) and mapping (0x1600 / 0x1A00 + n) parameters. The
/// master writes it at start-up (so a drive's vendor default mapping does not matter); the
/// simulated drives accept exactly this layout.
///
/// Mapping entries are (index << 16) | (subindex << 8) | bit length, e.g. 0x60400010 maps
/// the 16-bit controlword 0x6040:00. A PDO is disabled while bit 31 of its COB-ID (sub 1)
/// is set; its mapping may only change while disabled with sub 0 = 0 (CiA 301 7.5.2.36).
/// Transmission type (sub 2) 1: synchronous, every SYNC.

#include <array>
#include <cstdint>
#include <vector>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/object_dictionary.h"

namespace anguilla::can::canopen {

inline constexpr std::uint32_t kPdoDisabledBit = 0x80000000;
inline constexpr std::uint8_t kSynchronousEverySync = 1;

constexpr std::uint32_t map_entry(std::uint16_t index, std::uint8_t sub, std::uint8_t bits) {
  return (std::uint32_t{index} << 16) | (std::uint32_t{sub} << 8) | bits;
}

struct PdoLayout {
  const char* name;
  std::uint16_t communication_index;  ///< 0x1400 + n (RPDO) or 0x1800 + n (TPDO)
  std::uint16_t mapping_index;        ///< 0x1600 + n or 0x1A00 + n
  std::uint32_t cob_base;             ///< COB-ID = cob_base + node id
  std::vector<std::uint32_t> entries;
};

/// RPDO1 (controlword, target position), TPDO1 (statusword, position actual), TPDO2
/// (velocity actual), in that order.
inline const std::array<PdoLayout, 3>& csp_pdo_layout() {
  static const std::array<PdoLayout, 3> layout{{
      {"RPDO1",
       od::kRpdo1Communication,
       od::kRpdo1Mapping,
       cob::kRpdo1,
       {map_entry(od::kControlword, 0, 16), map_entry(od::kTargetPosition, 0, 32)}},
      {"TPDO1",
       od::kTpdo1Communication,
       od::kTpdo1Mapping,
       cob::kTpdo1,
       {map_entry(od::kStatusword, 0, 16), map_entry(od::kPositionActual, 0, 32)}},
      {"TPDO2",
       od::kTpdo2Communication,
       od::kTpdo2Mapping,
       cob::kTpdo2,
       {map_entry(od::kVelocityActual, 0, 32)}},
  }};
  return layout;
}

}  // namespace anguilla::can::canopen
