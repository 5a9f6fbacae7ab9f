#include "drivers/sim/drive_object_dictionary.h"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/object_dictionary.h"
#include "drivers/can/pdo_mapping.h"

namespace anguilla::sim {

namespace co = can::canopen;
namespace od = can::canopen::od;
namespace abort = can::canopen::sdo_abort;

namespace {
constexpr std::int64_t kI32Min = std::numeric_limits<std::int32_t>::min();
constexpr std::int64_t kI32Max = std::numeric_limits<std::int32_t>::max();

std::int64_t as_number(std::uint32_t raw, int size, bool is_signed) {
  if (!is_signed) return raw;
  if (size == 1) return static_cast<std::int8_t>(raw);
  if (size == 2) return static_cast<std::int16_t>(raw);
  return static_cast<std::int32_t>(raw);
}
}  // namespace

DriveObjectDictionary::DriveObjectDictionary(int node) : node_(node) {
  add(od::kDeviceType, 0, 4, false, false, od::kDeviceTypeServoDrive, 0, 0);
  add(od::kErrorRegister, 0, 1, false, false, 0, 0, 0);
  add(od::kHeartbeatConsumer, 0, 1, false, false, 1, 0, 0);
  add(od::kHeartbeatConsumer, od::kFirstConsumer, 4, true, false, 0, 0,
      0x007FFFFF);  // reserved bits 24..31 must be 0
  add(od::kHeartbeatProducer, 0, 2, true, false, 0, 0, 65535);
  add(od::kIdentity, 0, 1, false, false, 1, 0, 0);
  add(od::kIdentity, 1, 4, false, false, 0x00A6A6A6, 0, 0);  // simulated vendor
  add(od::kErrorCode, 0, 2, false, false, 0, 0, 0);
  add(od::kAbortConnectionOption, 0, 2, true, true, co::kAbortConnectionFault, 0,
      3);  // CiA 402 default: fault
  add(od::kControlword, 0, 2, true, false, 0, 0, 0xFFFF);
  add(od::kStatusword, 0, 2, false, false, 0, 0, 0);
  add(od::kModesOfOperation, 0, 1, true, true, 0, od::kModeCyclicSynchronousPosition,
      od::kModeCyclicSynchronousPosition);
  add(od::kModesOfOperationDisplay, 0, 1, false, true, 0, 0, 0);
  add(od::kPositionActual, 0, 4, false, true, 0, 0, 0);
  add(od::kFollowingErrorWindow, 0, 4, true, false, 0x7FFFFFFF, 0, 0xFFFFFFFF);
  add(od::kVelocityActual, 0, 4, false, true, 0, 0, 0);
  add(od::kTargetPosition, 0, 4, true, true, 0, kI32Min, kI32Max);
  add(od::kSoftwarePositionLimit, 0, 1, false, false, 2, 0, 0);
  add(od::kSoftwarePositionLimit, od::kPositionLimitMin, 4, true, true,
      static_cast<std::uint32_t>(kI32Min), kI32Min, kI32Max);
  add(od::kSoftwarePositionLimit, od::kPositionLimitMax, 4, true, true,
      static_cast<std::uint32_t>(kI32Max), kI32Min, kI32Max);
  add(od::kInterpolationTimePeriod, 0, 1, false, false, 2, 0, 0);
  add(od::kInterpolationTimePeriod, od::kInterpolationMantissa, 1, true, false, 1, 1, 255);
  add(od::kInterpolationTimePeriod, od::kInterpolationExponent, 1, true, true,
      static_cast<std::uint8_t>(-3), -6, -3);
  for (const co::PdoLayout& pdo : co::csp_pdo_layout()) {
    const bool tpdo = pdo.communication_index >= od::kTpdo1Communication;
    add(pdo.communication_index, 0, 1, false, false, 2, 0, 0);
    add(pdo.communication_index, od::kPdoCobId, 4, true, false,
        pdo.cob_base + static_cast<std::uint32_t>(node), 0, 0xFFFFFFFF);
    // TPDOs: only synchronous every SYNC is emulated; RPDOs take any type (CSP applies at SYNC).
    add(pdo.communication_index, od::kPdoTransmissionType, 1, true, false,
        co::kSynchronousEverySync, tpdo ? 1 : 0, tpdo ? 1 : 255);
    const auto count = static_cast<std::uint32_t>(pdo.entries.size());
    add(pdo.mapping_index, od::kCount, 1, true, false, count, 0, 8);
    for (std::size_t i = 0; i < pdo.entries.size(); ++i)
      add(pdo.mapping_index, static_cast<std::uint8_t>(i + 1), 4, true, false, pdo.entries[i], 0,
          0xFFFFFFFF);
  }
  defaults_ = entries_;
}

std::uint32_t DriveObjectDictionary::pdo_write_abort_code(co::OdAddress a,
                                                          std::uint32_t value) const {
  for (const co::PdoLayout& pdo : co::csp_pdo_layout()) {
    const bool enabled = pdo_enabled(pdo.communication_index);
    if (a.index == pdo.communication_index && a.subindex == od::kPdoCobId) {
      if ((value & 0x7FF) != pdo.cob_base + static_cast<std::uint32_t>(node_) ||
          (value & 0x7FFFF800) != 0)
        return abort::kValueRange;
      const bool enabling = !(value & co::kPdoDisabledBit);
      if (enabling && get(pdo.mapping_index, od::kCount) != pdo.entries.size())
        return abort::kCannotStoreDeviceState;
      return 0;
    }
    if (a.index != pdo.mapping_index) continue;
    if (enabled) return abort::kCannotStoreDeviceState;
    if (a.subindex == od::kCount) {
      if (value == 0) return 0;
      if (value != pdo.entries.size()) return abort::kCannotMap;
      for (std::size_t i = 0; i < pdo.entries.size(); ++i)
        if (get(pdo.mapping_index, static_cast<std::uint8_t>(i + 1)) != pdo.entries[i])
          return abort::kCannotMap;
      return 0;
    }
    if (get(pdo.mapping_index, od::kCount) != 0) return abort::kCannotStoreDeviceState;
    if (a.subindex > pdo.entries.size() || value != pdo.entries[a.subindex - 1u])
      return abort::kCannotMap;
    return 0;
  }
  return 0;
}

bool DriveObjectDictionary::pdo_enabled(std::uint16_t communication_index) const {
  return !(get(communication_index, od::kPdoCobId) & co::kPdoDisabledBit);
}

void DriveObjectDictionary::add(std::uint16_t index, std::uint8_t sub, int size, bool writable,
                                bool is_signed, std::uint32_t value, std::int64_t min,
                                std::int64_t max) {
  const std::uint32_t k = key(index, sub);
  const auto it = entries_.begin() + (lower(entries_, k) - entries_.cbegin());
  const Entry entry{size, writable, is_signed, min, max, value};
  if (it != entries_.end() && it->first == k)
    it->second = entry;
  else
    entries_.insert(it, {k, entry});
}

DriveObjectDictionary::Entries::const_iterator DriveObjectDictionary::lower(
    const Entries& entries, std::uint32_t k) {
  return std::lower_bound(entries.begin(), entries.end(), k,
                          [](const auto& e, std::uint32_t x) { return e.first < x; });
}

const DriveObjectDictionary::Entry* DriveObjectDictionary::find(const Entries& entries,
                                                                std::uint32_t k) {
  const auto it = lower(entries, k);
  return it != entries.end() && it->first == k ? &it->second : nullptr;
}

std::uint32_t DriveObjectDictionary::read(can::canopen::OdAddress a, std::uint32_t* value,
                                          int* size) const {
  const Entry* e = find(key(a.index, a.subindex));
  if (e == nullptr) {
    const auto any = lower(entries_, key(a.index, 0));
    const bool index_exists = any != entries_.end() && (any->first >> 8) == a.index;
    return index_exists ? abort::kNoSubindex : abort::kNoObject;
  }
  *value = e->value;
  *size = e->size;
  return 0;
}

std::uint32_t DriveObjectDictionary::write(can::canopen::OdAddress a, std::uint32_t value,
                                           int size) {
  Entry* found = find(key(a.index, a.subindex));
  if (found == nullptr) {
    std::uint32_t v = 0;
    int s = 0;
    return read(a, &v, &s);
  }
  Entry& e = *found;
  if (!e.writable) return abort::kReadOnly;
  if (size != e.size) return abort::kLengthMismatch;
  const std::int64_t n = as_number(value, size, e.is_signed);
  if (n < e.min || n > e.max) return abort::kValueRange;
  e.value = value;
  return 0;
}

std::uint32_t DriveObjectDictionary::get(std::uint16_t index, std::uint8_t sub) const {
  const Entry* e = find(key(index, sub));
  if (e == nullptr)
    throw std::out_of_range(
        fmt::format("object dictionary: no object 0x{:04X}:{:02X}", index, sub));
  return e->value;
}

void DriveObjectDictionary::set(std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
  Entry* e = find(key(index, sub));
  if (e == nullptr)
    throw std::out_of_range(
        fmt::format("object dictionary: no object 0x{:04X}:{:02X}", index, sub));
  e->value = value;
}

void DriveObjectDictionary::reset_communication() {
  // Both tables hold the same keys in the same order (nothing adds entries after construction).
  for (std::size_t i = 0; i < defaults_.size(); ++i) {
    const std::uint32_t k = defaults_[i].first;
    if ((k >> 8) >= od::kFirstCommunicationObject && (k >> 8) <= od::kLastCommunicationObject)
      entries_[i].second = defaults_[i].second;
  }
}

}  // namespace anguilla::sim
