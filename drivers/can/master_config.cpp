#include "drivers/can/master_config.h"

#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/object_dictionary.h"
#include "drivers/can/pdo_mapping.h"

namespace anguilla::can {

namespace od = canopen::od;

MasterConfig MasterConfig::with_nodes(const std::vector<int>& node_ids) {
  MasterConfig c;
  for (int id : node_ids) {
    DriveConfig d;
    d.node_id = id;
    c.drives.push_back(d);
  }
  return c;
}

void MasterConfig::validate() const {
  if (drives.empty()) throw std::invalid_argument("master config: no drives configured");
  std::set<int> seen;
  for (std::size_t k = 0; k < drives.size(); ++k) {
    const DriveConfig& d = drives[k];
    canopen::check_node_id(d.node_id);
    if (!seen.insert(d.node_id).second)
      throw std::invalid_argument(fmt::format("master config: node id {} used twice", d.node_id));
    d.scaling.validate();
    for (const double limit : {d.min_position_rad, d.max_position_rad}) {
      try {
        d.scaling.to_counts(limit);
      } catch (const std::invalid_argument& e) {
        throw std::invalid_argument(fmt::format(
            "master config: joint {} (node {}) position limit: {}", k, d.node_id, e.what()));
      }
    }
    if (!(d.min_position_rad < d.max_position_rad))
      throw std::invalid_argument(
          fmt::format("master config: joint {} position limits [{}, {}] rad are empty", k,
                      d.min_position_rad, d.max_position_rad));
  }
  if (control_period < 100us || control_period > 1s)
    throw std::invalid_argument(fmt::format(
        "master config: control period {} ns not in [100 us, 1 s]", control_period.count()));
  interpolation_period(control_period);
  const auto hb_ms = std::chrono::duration_cast<std::chrono::milliseconds>(heartbeat_producer_time);
  if (hb_ms.count() < 1 || hb_ms.count() > 65535 || hb_ms != heartbeat_producer_time)
    throw std::invalid_argument(fmt::format(
        "master config: heartbeat producer time {} ns must be whole milliseconds in 1..65535",
        heartbeat_producer_time.count()));
  if (heartbeat_timeout <= heartbeat_producer_time)
    throw std::invalid_argument(
        fmt::format("master config: heartbeat timeout {} ms must exceed the producer time {} ms",
                    heartbeat_timeout.count() / 1'000'000, hb_ms.count()));
  canopen::check_node_id(master_node_id);
  if (seen.count(master_node_id))
    throw std::invalid_argument(
        fmt::format("master config: master node id {} is also a drive's node id", master_node_id));
  if (master_heartbeat_time <= Nanoseconds{0})
    throw std::invalid_argument(fmt::format(
        "master config: master heartbeat time {} ns must be > 0", master_heartbeat_time.count()));
  const auto consumer_ms =
      std::chrono::duration_cast<std::chrono::milliseconds>(drive_heartbeat_consumer_time);
  if (consumer_ms.count() < 1 || consumer_ms.count() > 65535 ||
      consumer_ms != drive_heartbeat_consumer_time)
    throw std::invalid_argument(fmt::format(
        "master config: drive heartbeat consumer time {} ns must be whole milliseconds in "
        "1..65535",
        drive_heartbeat_consumer_time.count()));
  if (drive_heartbeat_consumer_time <= master_heartbeat_time + control_period)
    throw std::invalid_argument(fmt::format(
        "master config: drive heartbeat consumer time {} ms must exceed the master heartbeat "
        "time {} ms plus the control period {} ms",
        consumer_ms.count(), master_heartbeat_time.count() / 1'000'000,
        control_period.count() / 1'000'000.0));
  if (sdo_timeout <= Nanoseconds{0} || boot_timeout <= Nanoseconds{0})
    throw std::invalid_argument("master config: SDO and boot timeouts must be positive");
  if (!(max_joint_velocity > 0.0))
    throw std::invalid_argument(
        fmt::format("master config: max joint velocity {} rad/s must be > 0", max_joint_velocity));
  if (!(following_error_limit >= 0.0))
    throw std::invalid_argument(fmt::format(
        "master config: following error limit {} rad must be >= 0", following_error_limit));
}

std::pair<std::uint8_t, std::int8_t> interpolation_period(Nanoseconds period) {
  std::int64_t unit_ns = 1'000'000;  // 10^-3 s
  for (int e = -3; e >= -6; --e, unit_ns /= 10) {
    if (period.count() % unit_ns != 0) continue;
    const std::int64_t m = period.count() / unit_ns;
    if (m >= 1 && m <= 255) return {static_cast<std::uint8_t>(m), static_cast<std::int8_t>(e)};
    if (m > 255) break;
  }
  throw std::invalid_argument(
      fmt::format("interpolation period {} ns is not m * 10^e s with m in 1..255, e in -3..-6",
                  period.count()));
}

std::vector<StartupWrite> startup_writes(const MasterConfig& config, int drive) {
  const DriveConfig& d = config.drives.at(static_cast<std::size_t>(drive));
  const auto [mantissa, exponent] = interpolation_period(config.control_period);
  std::int32_t lo = d.scaling.to_counts(d.min_position_rad);
  std::int32_t hi = d.scaling.to_counts(d.max_position_rad);
  if (lo > hi) std::swap(lo, hi);  // negative counts_per_radian
  const auto hb_ms = static_cast<std::uint32_t>(config.heartbeat_producer_time.count() / 1'000'000);
  std::vector<StartupWrite> w;
  // PDO layout (CiA 301): disable, transmission type, clear mapping, entries, count, enable.
  const auto node = static_cast<std::uint32_t>(d.node_id);
  for (const canopen::PdoLayout& pdo : canopen::csp_pdo_layout()) {
    const std::uint32_t cob_id = pdo.cob_base + node;
    w.push_back({{pdo.communication_index, od::kPdoCobId}, cob_id | canopen::kPdoDisabledBit, 4});
    w.push_back(
        {{pdo.communication_index, od::kPdoTransmissionType}, canopen::kSynchronousEverySync, 1});
    w.push_back({{pdo.mapping_index, od::kCount}, 0, 1});
    for (std::size_t i = 0; i < pdo.entries.size(); ++i)
      w.push_back({{pdo.mapping_index, static_cast<std::uint8_t>(i + 1)}, pdo.entries[i], 4});
    w.push_back(
        {{pdo.mapping_index, od::kCount}, static_cast<std::uint32_t>(pdo.entries.size()), 1});
    w.push_back({{pdo.communication_index, od::kPdoCobId}, cob_id, 4});
  }
  w.push_back({{od::kModesOfOperation, 0},
               static_cast<std::uint8_t>(od::kModeCyclicSynchronousPosition),
               1});
  w.push_back({{od::kInterpolationTimePeriod, od::kInterpolationMantissa}, mantissa, 1});
  w.push_back({{od::kInterpolationTimePeriod, od::kInterpolationExponent},
               static_cast<std::uint8_t>(exponent),
               1});
  w.push_back(
      {{od::kSoftwarePositionLimit, od::kPositionLimitMin}, static_cast<std::uint32_t>(lo), 4});
  w.push_back(
      {{od::kSoftwarePositionLimit, od::kPositionLimitMax}, static_cast<std::uint32_t>(hi), 4});
  w.push_back({{od::kHeartbeatProducer, 0}, hb_ms, 2});
  // The drive watches the master: quick stop (0x6007 = 3) if its heartbeat stops.
  w.push_back({{od::kAbortConnectionOption, 0}, canopen::kAbortConnectionQuickStop, 2});
  const auto consumer_ms =
      static_cast<std::uint32_t>(config.drive_heartbeat_consumer_time.count() / 1'000'000);
  w.push_back({{od::kHeartbeatConsumer, od::kFirstConsumer},
               canopen::heartbeat_consumer_entry(config.master_node_id, consumer_ms),
               4});
  return w;
}

}  // namespace anguilla::can
