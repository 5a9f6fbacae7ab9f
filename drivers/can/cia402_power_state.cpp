#include "drivers/can/cia402_power_state.h"

namespace anguilla::can::cia402 {

const char* to_string(PowerState s) {
  switch (s) {
    case PowerState::kNotReadyToSwitchOn:
      return "not ready to switch on";
    case PowerState::kSwitchOnDisabled:
      return "switch on disabled";
    case PowerState::kReadyToSwitchOn:
      return "ready to switch on";
    case PowerState::kSwitchedOn:
      return "switched on";
    case PowerState::kOperationEnabled:
      return "operation enabled";
    case PowerState::kQuickStopActive:
      return "quick stop active";
    case PowerState::kFaultReactionActive:
      return "fault reaction active";
    case PowerState::kFault:
      return "fault";
  }
  return "unknown";
}

const char* to_string(Command c) {
  switch (c) {
    case Command::kShutdown:
      return "shutdown";
    case Command::kSwitchOn:
      return "switch on";
    case Command::kEnableOperation:
      return "enable operation";
    case Command::kDisableVoltage:
      return "disable voltage";
    case Command::kQuickStop:
      return "quick stop";
    case Command::kFaultReset:
      return "fault reset";
  }
  return "unknown";
}

std::optional<PowerState> decode_statusword(std::uint16_t sw) {
  switch (sw & 0x4F) {
    case 0x00:
      return PowerState::kNotReadyToSwitchOn;
    case 0x40:
      return PowerState::kSwitchOnDisabled;
    case 0x0F:
      return PowerState::kFaultReactionActive;
    case 0x08:
      return PowerState::kFault;
    default:
      break;
  }
  switch (sw & 0x6F) {
    case 0x21:
      return PowerState::kReadyToSwitchOn;
    case 0x23:
      return PowerState::kSwitchedOn;
    case 0x27:
      return PowerState::kOperationEnabled;
    case 0x07:
      return PowerState::kQuickStopActive;
    default:
      return std::nullopt;
  }
}

std::uint16_t encode_statusword(PowerState s) {
  using namespace statusword;
  switch (s) {
    case PowerState::kNotReadyToSwitchOn:
      return 0x0000;
    case PowerState::kSwitchOnDisabled:
      return 0x0040;
    case PowerState::kReadyToSwitchOn:
      return 0x0021 | kVoltageEnabled;
    case PowerState::kSwitchedOn:
      return 0x0023 | kVoltageEnabled;
    case PowerState::kOperationEnabled:
      return 0x0027 | kVoltageEnabled;
    case PowerState::kQuickStopActive:
      return 0x0007 | kVoltageEnabled;
    case PowerState::kFaultReactionActive:
      return 0x000F | kVoltageEnabled;
    case PowerState::kFault:
      return 0x0008;
  }
  return 0;
}

std::optional<Command> decode_controlword(std::uint16_t cw, std::uint16_t previous_cw) {
  if ((cw & 0x80) && !(previous_cw & 0x80)) return Command::kFaultReset;
  if (cw & 0x80) return std::nullopt;  // bit 7 held: no new command until it is released
  if ((cw & 0x02) == 0x00) return Command::kDisableVoltage;
  if ((cw & 0x06) == 0x02) return Command::kQuickStop;
  if ((cw & 0x07) == 0x06) return Command::kShutdown;
  if ((cw & 0x0F) == 0x07) return Command::kSwitchOn;
  if ((cw & 0x0F) == 0x0F) return Command::kEnableOperation;
  return std::nullopt;
}

std::uint16_t encode_controlword(Command c) {
  switch (c) {
    case Command::kShutdown:
      return controlword::kShutdown;
    case Command::kSwitchOn:
      return controlword::kSwitchOn;
    case Command::kEnableOperation:
      return controlword::kEnableOperation;
    case Command::kDisableVoltage:
      return controlword::kDisableVoltage;
    case Command::kQuickStop:
      return controlword::kQuickStop;
    case Command::kFaultReset:
      return controlword::kFaultReset;
  }
  return 0;
}

PowerState apply_command(PowerState state, Command command) {
  using S = PowerState;
  using C = Command;
  switch (state) {
    case S::kNotReadyToSwitchOn:
      return state;  // T1 is automatic (the drive's self test), not commanded
    case S::kSwitchOnDisabled:
      return command == C::kShutdown ? S::kReadyToSwitchOn : state;  // T2
    case S::kReadyToSwitchOn:
      if (command == C::kSwitchOn) return S::kSwitchedOn;               // T3
      if (command == C::kEnableOperation) return S::kOperationEnabled;  // T3+T4
      if (command == C::kDisableVoltage || command == C::kQuickStop)
        return S::kSwitchOnDisabled;  // T7
      return state;
    case S::kSwitchedOn:
      if (command == C::kEnableOperation) return S::kOperationEnabled;  // T4
      if (command == C::kShutdown) return S::kReadyToSwitchOn;          // T6
      if (command == C::kDisableVoltage || command == C::kQuickStop)
        return S::kSwitchOnDisabled;  // T10
      return state;
    case S::kOperationEnabled:
      if (command == C::kSwitchOn) return S::kSwitchedOn;              // T5 (disable operation)
      if (command == C::kShutdown) return S::kReadyToSwitchOn;         // T8
      if (command == C::kDisableVoltage) return S::kSwitchOnDisabled;  // T9
      if (command == C::kQuickStop) return S::kQuickStopActive;        // T11
      return state;
    case S::kQuickStopActive:
      if (command == C::kDisableVoltage) return S::kSwitchOnDisabled;   // T12
      if (command == C::kEnableOperation) return S::kOperationEnabled;  // T16
      return state;
    case S::kFaultReactionActive:
      return state;  // T14 is automatic once the reaction is done
    case S::kFault:
      return command == C::kFaultReset ? S::kSwitchOnDisabled : state;  // T15
  }
  return state;
}

std::uint16_t next_controlword(PowerState state, PowerGoal goal, bool fault_reset,
                               std::uint16_t previous_cw) {
  using S = PowerState;
  namespace cw = controlword;
  if (state == S::kFault || state == S::kFaultReactionActive) {
    if (!fault_reset || state == S::kFaultReactionActive) return cw::kDisableVoltage;
    return (previous_cw & cw::kFaultReset) ? cw::kDisableVoltage : cw::kFaultReset;
  }
  switch (goal) {
    case PowerGoal::kDisabled:
      return cw::kDisableVoltage;
    case PowerGoal::kQuickStop:
      // From operation enabled the drive ramps down; elsewhere quick stop disables voltage.
      return cw::kQuickStop;
    case PowerGoal::kOperationEnabled:
      switch (state) {
        case S::kNotReadyToSwitchOn:
        case S::kSwitchOnDisabled:
          return cw::kShutdown;
        case S::kReadyToSwitchOn:
          return cw::kSwitchOn;
        case S::kSwitchedOn:
        case S::kOperationEnabled:
          return cw::kEnableOperation;
        case S::kQuickStopActive:
          return cw::kDisableVoltage;  // restart from the bottom
        default:
          return cw::kDisableVoltage;
      }
  }
  return cw::kDisableVoltage;
}

}  // namespace anguilla::can::cia402
