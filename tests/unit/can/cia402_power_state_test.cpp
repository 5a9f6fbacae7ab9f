#include "drivers/can/cia402_power_state.h"

#include <gtest/gtest.h>

namespace anguilla::can::cia402 {
namespace {

constexpr PowerState kAll[] = {PowerState::kNotReadyToSwitchOn,  PowerState::kSwitchOnDisabled,
                               PowerState::kReadyToSwitchOn,     PowerState::kSwitchedOn,
                               PowerState::kOperationEnabled,    PowerState::kQuickStopActive,
                               PowerState::kFaultReactionActive, PowerState::kFault};

TEST(PowerState, StatuswordRoundTripsForEveryState) {
  for (PowerState s : kAll) {
    const auto decoded =
        decode_statusword(encode_statusword(s) | statusword::kRemote | statusword::kTargetReached);
    ASSERT_TRUE(decoded) << to_string(s);
    EXPECT_EQ(*decoded, s);
  }
  EXPECT_EQ(decode_statusword(0x0637), PowerState::kOperationEnabled);  // a typical drive
  EXPECT_EQ(decode_statusword(0x0250), PowerState::kSwitchOnDisabled);
  EXPECT_FALSE(decode_statusword(0x0001));  // undefined pattern
}

TEST(PowerState, ControlwordCommands) {
  EXPECT_EQ(decode_controlword(0x06, 0), Command::kShutdown);
  EXPECT_EQ(decode_controlword(0x07, 0), Command::kSwitchOn);
  EXPECT_EQ(decode_controlword(0x0F, 0), Command::kEnableOperation);
  EXPECT_EQ(decode_controlword(0x00, 0), Command::kDisableVoltage);
  EXPECT_EQ(decode_controlword(0x0B, 0), Command::kQuickStop);
  EXPECT_EQ(decode_controlword(0x80, 0x00), Command::kFaultReset);
  EXPECT_FALSE(decode_controlword(0x80, 0x80));  // no edge, no reset
}

TEST(PowerState, TransitionsFollowCiA402) {
  using S = PowerState;
  using C = Command;
  EXPECT_EQ(apply_command(S::kSwitchOnDisabled, C::kShutdown), S::kReadyToSwitchOn);         // T2
  EXPECT_EQ(apply_command(S::kReadyToSwitchOn, C::kSwitchOn), S::kSwitchedOn);               // T3
  EXPECT_EQ(apply_command(S::kSwitchedOn, C::kEnableOperation), S::kOperationEnabled);       // T4
  EXPECT_EQ(apply_command(S::kOperationEnabled, C::kSwitchOn), S::kSwitchedOn);              // T5
  EXPECT_EQ(apply_command(S::kSwitchedOn, C::kShutdown), S::kReadyToSwitchOn);               // T6
  EXPECT_EQ(apply_command(S::kReadyToSwitchOn, C::kDisableVoltage), S::kSwitchOnDisabled);   // T7
  EXPECT_EQ(apply_command(S::kOperationEnabled, C::kShutdown), S::kReadyToSwitchOn);         // T8
  EXPECT_EQ(apply_command(S::kOperationEnabled, C::kDisableVoltage), S::kSwitchOnDisabled);  // T9
  EXPECT_EQ(apply_command(S::kSwitchedOn, C::kQuickStop), S::kSwitchOnDisabled);             // T10
  EXPECT_EQ(apply_command(S::kOperationEnabled, C::kQuickStop), S::kQuickStopActive);        // T11
  EXPECT_EQ(apply_command(S::kQuickStopActive, C::kDisableVoltage), S::kSwitchOnDisabled);   // T12
  EXPECT_EQ(apply_command(S::kFault, C::kFaultReset), S::kSwitchOnDisabled);                 // T15
  EXPECT_EQ(apply_command(S::kQuickStopActive, C::kEnableOperation), S::kOperationEnabled);  // T16
  // Fault is left only by fault reset; switch on disabled ignores enable.
  for (C c : {C::kShutdown, C::kSwitchOn, C::kEnableOperation, C::kDisableVoltage, C::kQuickStop})
    EXPECT_EQ(apply_command(S::kFault, c), S::kFault) << to_string(c);
  EXPECT_EQ(apply_command(S::kSwitchOnDisabled, C::kEnableOperation), S::kSwitchOnDisabled);
}

/// Plays the drive side: applies next_controlword(goal) `steps` times from `start`.
PowerState run_towards(PowerState start, PowerGoal goal, bool fault_reset, int steps = 8) {
  PowerState s = start;
  std::uint16_t cw = 0;
  for (int step = 0; step < steps; ++step) {
    const std::uint16_t next = next_controlword(s, goal, fault_reset, cw);
    if (const auto c = decode_controlword(next, cw)) s = apply_command(s, *c);
    cw = next;
  }
  return s;
}

TEST(PowerState, MasterControlwordsReachOperationEnabledFromEveryNonFaultState) {
  // Goal "enabled" is only ever set by an explicit enable(); faults need a reset first.
  for (PowerState start : kAll) {
    if (start == PowerState::kNotReadyToSwitchOn || start == PowerState::kFaultReactionActive ||
        start == PowerState::kFault)
      continue;
    EXPECT_EQ(run_towards(start, PowerGoal::kOperationEnabled, false),
              PowerState::kOperationEnabled)
        << "from " << to_string(start);
  }
  EXPECT_EQ(run_towards(PowerState::kFault, PowerGoal::kOperationEnabled, false),
            PowerState::kFault);
}

TEST(PowerState, FaultResetWithGoalDisabledEndsInSwitchOnDisabled) {
  // Cia402Master::fault_reset() sets the goal to disabled: the reset drive stays off.
  EXPECT_EQ(run_towards(PowerState::kFault, PowerGoal::kDisabled, true),
            PowerState::kSwitchOnDisabled);
}

TEST(PowerState, QuickStopGoalHoldsADriveThatDroppedOut) {
  // The goal a drive gets after leaving operation enabled on its own keeps it down.
  for (PowerState start : {PowerState::kQuickStopActive, PowerState::kSwitchOnDisabled,
                           PowerState::kReadyToSwitchOn, PowerState::kSwitchedOn}) {
    const PowerState end = run_towards(start, PowerGoal::kQuickStop, false);
    EXPECT_NE(end, PowerState::kOperationEnabled) << "from " << to_string(start);
    EXPECT_TRUE(end == PowerState::kQuickStopActive || end == PowerState::kSwitchOnDisabled)
        << "from " << to_string(start) << " to " << to_string(end);
  }
}

TEST(PowerState, FaultStaysWithoutResetAndQuickStopGoalStops) {
  EXPECT_EQ(next_controlword(PowerState::kFault, PowerGoal::kOperationEnabled, false, 0),
            controlword::kDisableVoltage);
  EXPECT_EQ(next_controlword(PowerState::kFault, PowerGoal::kOperationEnabled, true, 0),
            controlword::kFaultReset);
  EXPECT_EQ(next_controlword(PowerState::kFault, PowerGoal::kOperationEnabled, true, 0x80), 0);
  const std::uint16_t qs =
      next_controlword(PowerState::kOperationEnabled, PowerGoal::kQuickStop, false, 0x0F);
  EXPECT_EQ(apply_command(PowerState::kOperationEnabled, *decode_controlword(qs, 0x0F)),
            PowerState::kQuickStopActive);
}

}  // namespace
}  // namespace anguilla::can::cia402
