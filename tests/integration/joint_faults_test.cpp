// Every fault the simulated joint driver can inject is reported by the master in time.
#include <chrono>
#include <cmath>
#include <functional>
#include <optional>

#include <gtest/gtest.h>

#include "drivers/sim/in_process_joints.h"
#include "tests/support/gait_reference.h"

namespace anguilla {
namespace {

using namespace std::chrono_literals;
using can::MasterEvent;
using Kind = MasterEvent::Kind;

class JointFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(joints.bring_up());
    for (int c = 0; c < 100; ++c) gait_cycle();
    for (const MasterEvent& e : joints.master.take_events())
      ASSERT_FALSE(e.requires_safe_stop()) << e.message;
  }
  void gait_cycle() {
    joints.master.set_target_positions(testing::travelling_wave_joint_angles(t_));
    joints.cycle();
    t_ += 0.005;
  }
  /// Runs gait cycles until an event of `kind` (for `node`, 0 = any) appears; returns the
  /// time from `since` to its detection, or nullopt after max_cycles.
  std::optional<can::Nanoseconds> detect(Kind kind, int node, can::Nanoseconds since,
                                         int max_cycles = 400) {
    for (int c = 0; c < max_cycles; ++c) {
      gait_cycle();
      for (const MasterEvent& e : joints.master.take_events()) {
        if (e.kind == kind && (node == 0 || e.node == node)) {
          if (kind != Kind::kFeedbackResumed) {
            EXPECT_TRUE(e.requires_safe_stop()) << e.message;
          }
          return e.time - since;
        }
      }
    }
    return std::nullopt;
  }
  const can::Nanoseconds period = 5ms;
  sim::InProcessJoints joints;
  double t_ = 0.0;
};

TEST_F(JointFaults, DroppedHeartbeatIsReportedAfterTheConsumerTimeout) {
  const can::Nanoseconds t0 = joints.clock.now();
  joints.sim.drive(1).set_heartbeat_dropped(true);
  const auto dt = detect(Kind::kHeartbeatLost, 2, t0);
  ASSERT_TRUE(dt.has_value());
  const can::Nanoseconds timeout = joints.master.config().heartbeat_timeout;
  EXPECT_GT(*dt, timeout - joints.master.config().heartbeat_producer_time);
  EXPECT_LE(*dt, timeout + period);
}

TEST_F(JointFaults, EmergencyIsReportedWithinOneControlPeriod) {
  const can::Nanoseconds t0 = joints.clock.now();
  joints.sim.inject_emergency(2, can::canopen::emcy_code::kDriveTemperature, false);
  for (int c = 0; c < 2; ++c) {
    gait_cycle();
    for (const MasterEvent& e : joints.master.take_events()) {
      if (e.kind != Kind::kEmergency) continue;
      ASSERT_TRUE(e.emergency.has_value());
      EXPECT_EQ(e.node, 3);
      EXPECT_EQ(e.emergency->error_code, can::canopen::emcy_code::kDriveTemperature);
      EXPECT_LE(e.time - t0, period);
      return;
    }
  }
  FAIL() << "no EMCY event";
}

TEST_F(JointFaults, DriveFaultIsReportedAndCanBeReset) {
  const can::Nanoseconds t0 = joints.clock.now();
  joints.sim.inject_emergency(0, can::canopen::emcy_code::kOverCurrent, true);
  const auto dt = detect(Kind::kDriveFault, 1, t0);
  ASSERT_TRUE(dt.has_value());
  // The EMCY arrives by the next cycle; the fault statusword answers the SYNC sent then.
  EXPECT_LE(*dt, 2 * period);
  joints.master.quick_stop();
  for (int c = 0; c < 20; ++c) gait_cycle();
  joints.master.fault_reset();
  joints.master.enable();
  for (int c = 0; c < 20 && !joints.master.all_operation_enabled(); ++c) gait_cycle();
  EXPECT_TRUE(joints.master.all_operation_enabled());
}

TEST_F(JointFaults, StuckJointIsReportedAsFollowingError) {
  joints.sim.drive(3).set_stuck(true);
  const can::Nanoseconds t0 = joints.clock.now();
  // Within one gait period (1300 cycles of 5 ms > 2 pi s) the stuck joint's setpoint moves a
  // whole wave amplitude (pi/6 = 0.52 rad) away from where it stuck, whatever the phase.
  const auto dt = detect(Kind::kFollowingError, 4, t0, 1300);
  ASSERT_TRUE(dt.has_value());
  // The error grows at the gait's speed (<= pi/6 rad/s): 0.3 rad takes at least 0.57 s.
  EXPECT_GT(*dt, 300ms);
  const auto& j = joints.master.joint(3);
  EXPECT_LE(std::abs(j.commanded_position - j.position),
            joints.master.config().following_error_limit +
                joints.master.config().max_joint_velocity * 0.005);
}

TEST_F(JointFaults, RefusedSdoFailsStartUpOfThatNodeOnly) {
  joints.sim.drive(2).set_sdo_refused(true);
  joints.master.start();
  bool aborted = false, failed = false;
  for (int c = 0; c < 100; ++c) {
    joints.cycle();
    for (const MasterEvent& e : joints.master.take_events()) {
      if (e.kind == Kind::kSdoAborted && e.node == 3) {
        aborted = true;
        EXPECT_EQ(e.sdo_abort_code, can::canopen::sdo_abort::kCannotStoreDeviceState);
        EXPECT_EQ(e.address.index, 0x1400);  // the first start-up write
      }
      failed |= e.kind == Kind::kStartupFailed && e.node == 3;
      if (e.kind == Kind::kStartupFailed) {
        EXPECT_EQ(e.node, 3) << e.message;
      }
    }
  }
  EXPECT_TRUE(aborted);
  EXPECT_TRUE(failed);
  EXPECT_EQ(joints.master.joint(2).phase, can::NodePhase::kFailed);
  EXPECT_EQ(joints.master.joint(0).phase, can::NodePhase::kOperational);
}

TEST_F(JointFaults, UnansweredSdoTimesOut) {
  joints.sim.drive(0).set_sdo_refused(false, /*silent=*/true);
  joints.master.start();
  std::optional<can::Nanoseconds> request_sent, timed_out;
  for (int c = 0; c < 100; ++c) {
    joints.cycle();
    for (const MasterEvent& e : joints.master.take_events()) {
      if (e.kind == Kind::kBootUp && e.node == 1 && !request_sent) request_sent = e.time;
      if (e.kind == Kind::kSdoTimedOut) {
        EXPECT_EQ(e.node, 1);
        EXPECT_EQ(e.sdo_abort_code, can::canopen::sdo_abort::kTimeout);
        timed_out = e.time;
      }
    }
  }
  ASSERT_TRUE(request_sent && timed_out);
  // The request goes out in the cycle after the boot-up; detected within a period of the timeout.
  const can::Nanoseconds timeout = joints.master.config().sdo_timeout;
  EXPECT_GE(*timed_out - *request_sent, timeout);
  EXPECT_LE(*timed_out - *request_sent, timeout + 2 * period);
  EXPECT_EQ(joints.master.joint(0).phase, can::NodePhase::kFailed);
  EXPECT_EQ(joints.master.joint(1).phase, can::NodePhase::kOperational);  // the others go on
}

TEST_F(JointFaults, BusOffDriveIsReportedWithinOneControlPeriod) {
  const can::Nanoseconds t0 = joints.clock.now();
  joints.sim.drive(1).set_bus_off(true);
  const auto dt = detect(Kind::kFeedbackMissing, 2, t0);
  ASSERT_TRUE(dt.has_value());
  EXPECT_LE(*dt, period);
}

TEST_F(JointFaults, MasterBusOffIsReportedWithinOneControlPeriod) {
  const can::Nanoseconds t0 = joints.clock.now();
  can::CanBusError off;
  off.bus_off = true;
  joints.bus.inject_error("master", off);
  const auto dt = detect(Kind::kBusError, 0, t0);
  ASSERT_TRUE(dt.has_value());
  EXPECT_LE(*dt, period);
  EXPECT_TRUE(joints.master.bus_off());
}

TEST_F(JointFaults, CorruptFramesAreRejectedAndNeverMoveAJoint) {
  const double before = joints.master.joint(0).position;
  const auto rejected_before = joints.master.counters().frames_rejected;
  joints.sim.drive(0).corrupt_next_frames(2);  // the next TPDO1 and TPDO2, one byte short
  const can::Nanoseconds t0 = joints.clock.now();
  const auto dt = detect(Kind::kFeedbackMissing, 1, t0);
  ASSERT_TRUE(dt.has_value());
  EXPECT_LE(*dt, 2 * period);
  EXPECT_EQ(joints.master.counters().frames_rejected, rejected_before + 2);
  // The corrupt frames left no trace: feedback is the last valid one, within the distance
  // the joint travels in two periods at gait speed, and resumes with the next valid frames.
  EXPECT_NEAR(joints.master.joint(0).position, before, 0.02);
  ASSERT_TRUE(detect(Kind::kFeedbackResumed, 1, t0).has_value());
  EXPECT_NEAR(joints.master.joint(0).position, joints.sim.drive(0).position(), 0.01);
}

TEST_F(JointFaults, LostAndDelayedFramesAreReportedAsMissingFeedback) {
  joints.bus.set_loss_probability(1.0);
  auto dt = detect(Kind::kFeedbackMissing, 0, joints.clock.now());
  ASSERT_TRUE(dt.has_value());
  EXPECT_LE(*dt, 2 * period);
  joints.bus.set_loss_probability(0.0);
  ASSERT_TRUE(detect(Kind::kFeedbackResumed, 0, joints.clock.now()).has_value());
  joints.bus.set_delay(7ms);  // longer than a control period
  dt = detect(Kind::kFeedbackMissing, 0, joints.clock.now());
  ASSERT_TRUE(dt.has_value());
  EXPECT_LE(*dt, 2 * period);
}

TEST_F(JointFaults, MasterThatStopsCyclingQuickStopsEveryDrive) {
  // The drives consume the master's heartbeat (0x1016:01, 0x6007 = 3 written at start-up).
  const can::MasterConfig& config = joints.master.config();
  const can::Nanoseconds t0 = joints.clock.now();
  std::optional<can::Nanoseconds> stopped;
  for (int c = 0; c < 100 && !stopped; ++c) {
    joints.sim.run_for(joints.clock, period);  // the master is stuck: no cycle()
    bool all = true;
    for (std::size_t k = 0; k < 4; ++k)
      all &= joints.sim.drive(k).power_state() == can::cia402::PowerState::kQuickStopActive;
    if (all) stopped = joints.clock.now() - t0;
  }
  ASSERT_TRUE(stopped.has_value()) << "drives still enabled with no master";
  // The last master heartbeat went out at most one heartbeat period before t0.
  EXPECT_GT(*stopped, config.drive_heartbeat_consumer_time - config.master_heartbeat_time);
  EXPECT_LE(*stopped, config.drive_heartbeat_consumer_time + period);
  joints.sim.run_for(joints.clock, 100ms);
  const auto held = joints.sim.joint_positions();
  joints.sim.run_for(joints.clock, 200ms);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(joints.sim.drive(k).position(), held[k], 1e-9) << "joint " << k;
    EXPECT_NEAR(joints.sim.drive(k).velocity(), 0.0, 1e-9) << "joint " << k;
  }
  // The master, back, knows it stalled and hears why from each drive (EMCY 0x8130); it does
  // not re-enable them by itself.
  int emcys = 0, stalls = 0;
  for (int c = 0; c < 10; ++c) {
    gait_cycle();
    for (const MasterEvent& e : joints.master.take_events()) {
      if (e.kind == Kind::kEmergency &&
          e.emergency->error_code == can::canopen::emcy_code::kHeartbeatError) {
        EXPECT_TRUE(e.requires_safe_stop());
        ++emcys;
      }
      if (e.kind == Kind::kMasterStalled) {
        EXPECT_TRUE(e.requires_safe_stop());
        ++stalls;
      }
    }
  }
  EXPECT_EQ(emcys, 4);
  EXPECT_EQ(stalls, 1);
  for (std::size_t k = 0; k < 4; ++k)
    EXPECT_EQ(joints.sim.drive(k).power_state(), can::cia402::PowerState::kQuickStopActive);
  joints.master.enable();
  for (int c = 0; c < 40 && !joints.master.all_operation_enabled(); ++c) gait_cycle();
  EXPECT_TRUE(joints.master.all_operation_enabled());
}

}  // namespace
}  // namespace anguilla
