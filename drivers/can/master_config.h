#pragma once
/// \file
/// Configuration of the CiA 402 master: which drives (node ids) actuate which joints, the
/// control rate, supervision timeouts, joint units and limits, and the start-up SDO writes
/// derived from it.
///
/// Joint k of the model (runtime/model order: phi1, phi2, phi4, phi5 for REEL II) is driven
/// by drives[k]. Angles are radians, times are nanoseconds on the master's Clock.
///
/// Example (REEL II, drives 1..4 at 200 Hz):
///   MasterConfig config = MasterConfig::with_nodes({1, 2, 3, 4});
///   config.validate();   // throws std::invalid_argument naming the offending field

#include <chrono>
#include <cstdint>
#include <utility>
#include <vector>

#include "drivers/can/can_frame.h"
#include "drivers/can/joint_scaling.h"
#include "drivers/can/sdo_frames.h"

namespace anguilla::can {

using namespace std::chrono_literals;

struct DriveConfig {
  int node_id = 1;  ///< CANopen node id, 1..127, unique on the bus
  JointScaling scaling;
  double min_position_rad = -1.4;  ///< software position limit, written to 0x607D:01
  double max_position_rad = 1.4;   ///< software position limit, written to 0x607D:02
};

struct MasterConfig {
  std::vector<DriveConfig> drives;
  Nanoseconds control_period = 5ms;            ///< SYNC period; also 0x60C2 (interpolation)
  Nanoseconds heartbeat_producer_time = 50ms;  ///< written to each drive's 0x1017 [ms]
  Nanoseconds heartbeat_timeout = 150ms;       ///< consumer: no heartbeat for this long = lost
  /// The master's own node id: it produces a heartbeat on 0x700 + id (NMT state
  /// operational) so the drives can detect a lost master. 127 (0x7F), the top of the node id
  /// range, keeps clear of drives numbered from 1; it must not be a drive's id.
  int master_node_id = 0x7F;
  Nanoseconds master_heartbeat_time = 50ms;  ///< master heartbeat period (sent by cycle())
  /// Written to each drive's 0x1016:01 (heartbeat consumer: master node id, time [ms]) with
  /// 0x6007 = 3 (abort connection option: quick stop): a drive that hears no master
  /// heartbeat for this long quick-stops and sends EMCY 0x8130. Must exceed
  /// master_heartbeat_time + control_period (the heartbeat goes out with a cycle).
  Nanoseconds drive_heartbeat_consumer_time = 200ms;
  Nanoseconds sdo_timeout = 100ms;  ///< per expedited transfer
  Nanoseconds boot_timeout = 3s;    ///< from start() to each node's boot-up
  /// Largest joint speed the master commands [rad/s]: target steps are clamped to
  /// max_joint_velocity * control_period per SYNC, so a jump in the setpoints never
  /// becomes a jump of the joint. Must stay below the drives' own speed limit, or a long
  /// legal move lags until the drive's following-error monitor faults: the default keeps a
  /// margin below the simulated servo's 3 rad/s (drivers/sim/servo_axis.h; checked by
  /// tests/integration/joints_over_virtual_can_test.cpp).
  double max_joint_velocity = 2.5;
  /// |commanded - actual| above this [rad] while operation enabled is reported (0 = off).
  double following_error_limit = 0.3;

  /// Drives with default settings for the given node ids, in joint order.
  static MasterConfig with_nodes(const std::vector<int>& node_ids);
  /// Throws std::invalid_argument naming the field and its value.
  void validate() const;
};

/// One expedited SDO write of the start-up sequence.
struct StartupWrite {
  canopen::OdAddress address;
  std::uint32_t value = 0;
  int size = 4;  ///< bytes
};

/// The start-up writes for drive `drive` in order: the PDO layout of pdo_mapping.h (RPDO1,
/// TPDO1, TPDO2: disable, transmission type 1, mapping, enable), then 0x6060 = 8 (cyclic
/// synchronous position), 0x60C2:01/02 interpolation period (mantissa, exponent: period =
/// m * 10^e s), 0x607D:01/02 position limits [counts], 0x1017 heartbeat producer time [ms],
/// 0x6007 = 3 (quick stop on communication loss), 0x1016:01 heartbeat consumer of the master
/// ((master node id << 16) | time [ms]).
std::vector<StartupWrite> startup_writes(const MasterConfig& config, int drive);

/// Interpolation period as (mantissa, exponent) with period = mantissa * 10^exponent s,
/// mantissa 1..255, exponent -3..-6. Throws std::invalid_argument if no such pair exists.
std::pair<std::uint8_t, std::int8_t> interpolation_period(Nanoseconds period);

}  // namespace anguilla::can
