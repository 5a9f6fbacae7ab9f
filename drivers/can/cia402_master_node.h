#pragma once
/// \file
/// Private to the Cia402Master implementation (cia402_master.cpp, cia402_master_frames.cpp):
/// the master's per-node bookkeeping.

#include "drivers/can/cia402_master.h"
#include "drivers/can/sdo_client.h"

namespace anguilla::can {

struct Cia402Master::Node {
  std::size_t joint;
  int id;
  SdoClient sdo;
  Nanoseconds deadline{0};  ///< boot-up deadline while awaiting it
  bool heartbeat_monitored = false;
  Nanoseconds last_heartbeat{0};
  bool answered_sync = true;  ///< TPDO1 received since the last SYNC
  Nanoseconds latency{0};     ///< SYNC -> TPDO1 of the last answered SYNC
  bool following_error = false;
  std::uint16_t last_controlword = 0;
  /// What the master wants this drive to be in: enable(), disable(), quick_stop() and
  /// fault_reset() set every node's goal; a drive leaving operation enabled on its own has
  /// its goal lowered to quick stop (fault: disabled) until the next enable().
  cia402::PowerGoal goal = cia402::PowerGoal::kDisabled;
};

}  // namespace anguilla::can
