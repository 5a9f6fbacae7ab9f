#pragma once
/// \file
/// Typed events the CiA 402 master reports to its caller (Cia402Master::take_events()).
/// Each carries the time it was detected (master's Clock), the drive's node id and joint
/// index where one applies, and a message with the offending values.
///
/// requires_safe_stop() says which events mean the runtime must bring the robot to a safe
/// stop (Cia402Master::quick_stop()); the master itself never decides that.

#include <cstdint>
#include <optional>
#include <string>

#include "drivers/can/can_bus_error.h"
#include "drivers/can/can_frame.h"
#include "drivers/can/canopen_frames.h"
#include "drivers/can/cia402_power_state.h"
#include "drivers/can/sdo_frames.h"

namespace anguilla::can {

struct MasterEvent {
  enum class Kind {
    kBootUp,           ///< a node sent its boot-up message
    kConfigured,       ///< start-up SDO writes done, NMT start sent
    kNodeOperational,  ///< first feedback / heartbeat in NMT operational
    kStartupFailed,    ///< no boot-up in time, or an SDO of the start-up failed
    kSdoAborted,       ///< abort code in sdo_abort_code, object in address
    kSdoTimedOut,
    kSdoCompleted,   ///< a request_sdo() transfer finished; read value in sdo_value
    kHeartbeatLost,  ///< no heartbeat for the configured consumer timeout
    kHeartbeatResumed,
    kUnexpectedNmtState,  ///< heartbeat reports a state the master did not command
    kFeedbackMissing,     ///< no TPDO1 answered the last SYNC (drive silent / bus-off / lost)
    kFeedbackResumed,
    kEmergency,          ///< EMCY received, decoded in `emergency`
    kPowerStateChanged,  ///< statusword shows a new state (`power_state`)
    /// The drive left operation enabled on its own (quick stop input, safe torque off,
    /// communication loss reaction, ...) while the master wanted it enabled; the master set
    /// that node's goal to quick stop and re-enables it only on a new enable().
    kLeftOperationEnabled,
    kDriveFault,      ///< drive entered fault reaction / fault
    kFollowingError,  ///< |commanded - actual| above the configured limit
    /// cycle() was not called for so long that the drives may have missed the master's
    /// heartbeat and quick-stopped on their own; every goal is lowered to quick stop (the
    /// master's view of their states is stale) until the next enable().
    kMasterStalled,
    kBusError,       ///< the master's own controller reports `bus_error`
    kSendFailed,     ///< the channel refused a frame (interface down, buffer full)
    kFrameRejected,  ///< malformed or unexpected frame, dropped (message says why)
  };

  Kind kind = Kind::kFrameRejected;
  Nanoseconds time{0};
  int node = 0;    ///< 0 if not about one node
  int joint = -1;  ///< joint index, -1 if not about one joint
  std::optional<canopen::Emergency> emergency;
  std::optional<cia402::PowerState> power_state;
  std::optional<CanBusError> bus_error;
  canopen::OdAddress address;
  std::uint32_t sdo_abort_code = 0;
  std::uint32_t sdo_value = 0;
  std::string message;

  /// True for events after which the joints must be brought to a safe stop: a drive lost,
  /// silent, faulted, leaving operation enabled on its own, a stalled master, raising a (non-reset)
  /// EMCY, following error, start-up failure, bus-off or error-passive, or a frame that could not
  /// be sent.
  bool requires_safe_stop() const;
};

const char* to_string(MasterEvent::Kind kind);

}  // namespace anguilla::can
