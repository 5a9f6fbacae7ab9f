#include "runtime/mission/mission_backend.h"

#include <stdexcept>

namespace anguilla::mission {

const char* to_string(MotionKind kind) {
  switch (kind) {
    case MotionKind::kForward:
      return "forward";
    case MotionKind::kTurn:
      return "turn";
    case MotionKind::kParallel:
      return "parallel";
    case MotionKind::kHold:
      return "hold";
    case MotionKind::kStop:
      return "stop";
    case MotionKind::kGoTo:
      return "go_to";
    case MotionKind::kWait:
      return "wait";
  }
  return "unknown";
}

void MissionBackend::inject_fault(const FaultRequest& request) {
  throw std::logic_error("sim.fault{kind=\"" + request.kind +
                         "\"} needs the simulated driver (this runtime drives no simulator)");
}

void MissionBackend::disturb(const DisturbRequest&) {
  throw std::logic_error(
      "sim.disturb needs the simulated driver (this runtime drives no simulator)");
}

}  // namespace anguilla::mission
