#include "runtime/mission/mission_types.h"

namespace anguilla::mission {

const char* to_string(OutcomeStatus status) {
  switch (status) {
    case OutcomeStatus::kCompleted:
      return "completed";
    case OutcomeStatus::kFailed:
      return "failed";
    case OutcomeStatus::kAborted:
      return "aborted";
  }
  return "?";
}

const char* to_string(EngineStatus::State state) {
  switch (state) {
    case EngineStatus::State::kIdle:
      return "idle";
    case EngineStatus::State::kRunning:
      return "running";
    case EngineStatus::State::kPaused:
      return "paused";
    case EngineStatus::State::kSucceeded:
      return "succeeded";
    case EngineStatus::State::kFailed:
      return "failed";
    case EngineStatus::State::kAborted:
      return "aborted";
  }
  return "?";
}

}  // namespace anguilla::mission
