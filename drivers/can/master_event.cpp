#include "drivers/can/master_event.h"

namespace anguilla::can {

bool MasterEvent::requires_safe_stop() const {
  using K = Kind;
  switch (kind) {
    case K::kStartupFailed:
    case K::kHeartbeatLost:
    case K::kFeedbackMissing:
    case K::kDriveFault:
    case K::kFollowingError:
    case K::kSendFailed:
    case K::kUnexpectedNmtState:
    case K::kLeftOperationEnabled:
    case K::kMasterStalled:
      return true;
    case K::kEmergency:
      return !emergency || emergency->error_code != canopen::emcy_code::kNoError;
    case K::kBusError:
      return bus_error && (bus_error->bus_off || bus_error->error_passive);
    default:
      return false;
  }
}

const char* to_string(MasterEvent::Kind kind) {
  using K = MasterEvent::Kind;
  switch (kind) {
    case K::kBootUp:
      return "boot-up";
    case K::kConfigured:
      return "configured";
    case K::kNodeOperational:
      return "node operational";
    case K::kStartupFailed:
      return "start-up failed";
    case K::kSdoAborted:
      return "SDO aborted";
    case K::kSdoTimedOut:
      return "SDO timed out";
    case K::kSdoCompleted:
      return "SDO completed";
    case K::kHeartbeatLost:
      return "heartbeat lost";
    case K::kHeartbeatResumed:
      return "heartbeat resumed";
    case K::kUnexpectedNmtState:
      return "unexpected NMT state";
    case K::kFeedbackMissing:
      return "feedback missing";
    case K::kFeedbackResumed:
      return "feedback resumed";
    case K::kEmergency:
      return "emergency";
    case K::kPowerStateChanged:
      return "power state changed";
    case K::kLeftOperationEnabled:
      return "left operation enabled";
    case K::kDriveFault:
      return "drive fault";
    case K::kFollowingError:
      return "following error";
    case K::kMasterStalled:
      return "master stalled";
    case K::kBusError:
      return "bus error";
    case K::kSendFailed:
      return "send failed";
    case K::kFrameRejected:
      return "frame rejected";
  }
  return "unknown";
}

}  // namespace anguilla::can
