#pragma once
/// \file
/// The object dictionary subset a simulated CiA 402 drive serves over SDO.
///
/// | object    | type | access | meaning                                         |
/// |-----------|------|--------|-------------------------------------------------|
/// | 0x1000:00 | u32  | ro     | device type 0x00020192 (CiA 402, servo drive)   |
/// | 0x1001:00 | u8   | ro     | error register                                  |
/// | 0x1016:01 | u32  | rw     | heartbeat consumer: producer id << 16 | time [ms] |
/// | 0x1017:00 | u16  | rw     | heartbeat producer time [ms], 0 = off           |
/// | 0x1018:01 | u32  | ro     | vendor id                                        |
/// | 0x603F:00 | u16  | ro     | last error code                                  |
/// | 0x6007:00 | i16  | rw     | abort connection option (0..3, default 1 fault)  |
/// | 0x6040:00 | u16  | rw     | controlword                                      |
/// | 0x6041:00 | u16  | ro     | statusword                                       |
/// | 0x6060:00 | i8   | rw     | modes of operation (only 8, CSP, is accepted)    |
/// | 0x6061:00 | i8   | ro     | modes of operation display                       |
/// | 0x6064:00 | i32  | ro     | position actual [counts]                         |
/// | 0x6065:00 | u32  | rw     | following error window [counts]                  |
/// | 0x606C:00 | i32  | ro     | velocity actual [counts/s]                       |
/// | 0x607A:00 | i32  | rw     | target position [counts]                         |
/// | 0x607D:01/02 | i32 | rw   | software position limits min / max [counts]      |
/// | 0x60C2:01 | u8   | rw     | interpolation period mantissa                    |
/// | 0x60C2:02 | i8   | rw     | interpolation period exponent (-6..-3)           |
/// | 0x1400:01/02, 0x1800:01/02, 0x1801:01/02 | u32/u8 | rw | PDO COB-ID, transmission type |
/// | 0x1600, 0x1A00, 0x1A01 :00..02 | u8/u32 | rw | PDO mapping (count, entries)          |
/// Sub-index 0 of 0x1016, 0x1018, 0x607D, 0x60C2 reads the highest sub-index (ro). The PDO objects
/// default to the layout of drivers/can/pdo_mapping.h, enabled; SimulatedDrive enforces the
/// CiA 301 rules for changing them (pdo_write_abort_code).
///
/// read() / write() return 0 or the CiA 301 abort code (no object 0x06020000, no sub-index
/// 0x06090011, read only 0x06010002, length mismatch 0x06070010, value range 0x06090030).

#include <cstdint>
#include <utility>
#include <vector>

#include "drivers/can/sdo_frames.h"

namespace anguilla::sim {

class DriveObjectDictionary {
 public:
  /// The dictionary of node `node` (its PDO COB-IDs default to base + node).
  explicit DriveObjectDictionary(int node);

  /// SDO upload: value (zero-extended) and its size in bytes.
  std::uint32_t read(can::canopen::OdAddress a, std::uint32_t* value, int* size) const;
  /// SDO download of `size` bytes.
  std::uint32_t write(can::canopen::OdAddress a, std::uint32_t value, int size);

  /// The drive's own access (no access or range checks); throws std::out_of_range for an
  /// object not in the dictionary.
  std::uint32_t get(std::uint16_t index, std::uint8_t sub = 0) const;
  void set(std::uint16_t index, std::uint8_t sub, std::uint32_t value);
  /// Restores the communication objects (0x1000..0x1FFF: heartbeat off, PDO layout) to their
  /// defaults, as NMT reset communication does.
  void reset_communication();
  /// 0 if a download of `value` to `a` respects the CiA 301 PDO rules for this drive, else
  /// the abort code: mapping changes only while the PDO is disabled and its count is 0
  /// (0x08000022), only the entries of pdo_mapping.h (0x06040041), enabling only with the
  /// full mapping (0x08000022), COB-IDs only base + node (0x06090030).
  std::uint32_t pdo_write_abort_code(can::canopen::OdAddress a, std::uint32_t value) const;
  /// True if the PDO with communication index `communication_index` is enabled.
  bool pdo_enabled(std::uint16_t communication_index) const;

 private:
  struct Entry {
    int size;
    bool writable;
    bool is_signed;
    std::int64_t min, max;  ///< accepted range for writes
    std::uint32_t value;
  };
  static std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
    return (std::uint32_t{index} << 8) | sub;
  }
  void add(std::uint16_t index, std::uint8_t sub, int size, bool writable, bool is_signed,
           std::uint32_t value, std::int64_t min, std::int64_t max);
  using Entries = std::vector<std::pair<std::uint32_t, Entry>>;  ///< sorted by key
  /// The entry with key k, or nullptr (a binary search: a drive reads several objects every
  /// servo period, and a flat table costs a fraction of a node-based map's lookups).
  /// The first entry whose key is not below k (the one place the sorted order is searched).
  static Entries::const_iterator lower(const Entries& entries, std::uint32_t k);
  static const Entry* find(const Entries& entries, std::uint32_t k);
  Entry* find(std::uint32_t k) { return const_cast<Entry*>(find(entries_, k)); }
  const Entry* find(std::uint32_t k) const { return find(entries_, k); }
  Entries entries_;
  Entries defaults_;
  int node_;
};

}  // namespace anguilla::sim
