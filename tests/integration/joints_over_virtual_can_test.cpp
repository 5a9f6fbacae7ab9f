// The CiA 402 master brings four simulated drives to operation enabled over a VirtualCanBus
// and streams a travelling-wave gait; the joints track it and the simulated eel swims.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <gtest/gtest.h>

#include "drivers/sim/in_process_joints.h"
#include "tests/support/gait_reference.h"

namespace anguilla {
namespace {

using namespace std::chrono_literals;
using can::MasterEvent;

TEST(JointsOverVirtualCan, BringsFourDrivesToOperationEnabled) {
  sim::InProcessJoints joints;
  ASSERT_TRUE(joints.bring_up(200));
  int boot_ups = 0, configured = 0;
  for (const MasterEvent& e : joints.master.take_events()) {
    EXPECT_FALSE(e.requires_safe_stop()) << e.message;
    boot_ups += e.kind == MasterEvent::Kind::kBootUp;
    configured += e.kind == MasterEvent::Kind::kConfigured;
  }
  EXPECT_GE(boot_ups, 4);
  EXPECT_EQ(configured, 4);
  const can::DriveConfig& d = joints.master.config().drives[0];
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& od = joints.sim.drive(k).object_dictionary();
    EXPECT_EQ(od.get(0x6060), 8u);
    EXPECT_EQ(od.get(0x6061), 8u);
    EXPECT_EQ(od.get(0x60C2, 1), 5u);  // 5 * 10^-3 s
    EXPECT_EQ(static_cast<std::int8_t>(od.get(0x60C2, 2)), -3);
    EXPECT_EQ(od.get(0x1017), 50u);  // ms
    EXPECT_EQ(static_cast<std::int32_t>(od.get(0x607D, 1)),
              d.scaling.to_counts(d.min_position_rad));
    EXPECT_EQ(static_cast<std::int32_t>(od.get(0x607D, 2)),
              d.scaling.to_counts(d.max_position_rad));
    for (std::uint16_t pdo : {0x1400, 0x1800, 0x1801}) EXPECT_TRUE(od.pdo_enabled(pdo));
    EXPECT_EQ(od.get(0x1A00, 2), 0x60640020u);
    EXPECT_EQ(joints.sim.drive(k).power_state(), can::cia402::PowerState::kOperationEnabled);
    EXPECT_EQ(joints.sim.drive(k).nmt_state(), can::canopen::NmtState::kOperational);
  }
  EXPECT_EQ(joints.master.counters().frames_rejected, 0u);
}

TEST(JointsOverVirtualCan, StreamedGaitIsTrackedAndTheEelSwims) {
  sim::InProcessJoints joints;
  ASSERT_TRUE(joints.bring_up());
  const double period = 0.005;
  const int cycles = static_cast<int>(4.0 * 2.0 * M_PI / period);  // four gait periods
  double worst_feedback_error = 0.0, worst_truth_error = 0.0;
  for (int c = 0; c < cycles; ++c) {
    const double t = c * period;
    joints.master.set_target_positions(testing::travelling_wave_joint_angles(t));
    joints.cycle();
    for (const MasterEvent& e : joints.master.take_events())
      ASSERT_FALSE(e.requires_safe_stop()) << e.message;
    if (t < 1.0) continue;  // slewing onto the gait from rest
    // Feedback answers the SYNC of this cycle; it tracks the gait a period or two behind.
    const auto lagged = testing::travelling_wave_joint_angles(t - period);
    for (std::size_t k = 0; k < 4; ++k) {
      worst_feedback_error =
          std::max(worst_feedback_error, std::abs(joints.master.joint(k).position - lagged[k]));
      worst_truth_error =
          std::max(worst_truth_error, std::abs(joints.sim.drive(k).position() - lagged[k]));
    }
  }
  std::printf(
      "worst tracking error: feedback %.5f rad, true joint %.5f rad; pose (%.3f, %.3f, %.3f)\n",
      worst_feedback_error, worst_truth_error, joints.sim.body_pose().x, joints.sim.body_pose().y,
      joints.sim.body_pose().theta);
  // Gait speed <= pi/6 rad/s; a 15 Hz servo lags it by well under 0.02 rad.
  EXPECT_LT(worst_feedback_error, 0.02);
  EXPECT_LT(worst_truth_error, 0.02);
  EXPECT_TRUE(joints.master.all_operation_enabled());
  // A head-to-tail travelling wave swims the body towards -x of its frame (eel_parameters.h).
  const sim::BodyPose pose = joints.sim.body_pose();
  EXPECT_LT(pose.x, -0.05) << "x = " << pose.x << ", y = " << pose.y;
  EXPECT_EQ(joints.master.counters().frames_rejected, 0u);
}

TEST(JointsOverVirtualCan, SdoRequestsWhileOperational) {
  sim::InProcessJoints joints;
  ASSERT_TRUE(joints.bring_up());
  joints.master.request_sdo(1, can::SdoTransfer::upload({0x1000, 0}));
  joints.master.request_sdo(1, can::SdoTransfer::download({0x6065, 0}, 1234, 4));
  joints.master.request_sdo(2, can::SdoTransfer::upload({0x2000, 0}));
  EXPECT_THROW(joints.master.request_sdo(4, can::SdoTransfer::upload({0x1000, 0})),
               std::invalid_argument);
  bool device_type = false, written = false, aborted = false;
  for (int c = 0; c < 10; ++c) {
    joints.cycle();
    for (const MasterEvent& e : joints.master.take_events()) {
      if (e.kind == MasterEvent::Kind::kSdoCompleted && e.address.index == 0x1000) {
        EXPECT_EQ(e.node, 2);
        EXPECT_EQ(e.sdo_value, 0x00020192u);
        device_type = true;
      }
      written |= e.kind == MasterEvent::Kind::kSdoCompleted && e.address.index == 0x6065;
      if (e.kind == MasterEvent::Kind::kSdoAborted) {
        EXPECT_EQ(e.sdo_abort_code, can::canopen::sdo_abort::kNoObject);
        aborted = true;
      }
    }
  }
  EXPECT_TRUE(device_type && written && aborted);
  EXPECT_EQ(joints.sim.drive(1).object_dictionary().get(0x6065), 1234u);
  EXPECT_TRUE(joints.master.all_operation_enabled());  // SDO traffic does not disturb the PDOs
}

TEST(JointsOverVirtualCan, JointsHoldStillUntilEnabledAndNeverJump) {
  sim::InProcessJoints joints;
  joints.master.start();
  joints.master.set_target_positions(std::vector<double>{1.0, -1.0, 1.0, -1.0});
  for (int c = 0; c < 100; ++c) joints.cycle();  // configured and operational, not enabled
  ASSERT_TRUE(joints.master.all_operational());
  for (std::size_t k = 0; k < 4; ++k) EXPECT_EQ(joints.sim.drive(k).position(), 0.0);
  joints.master.enable();
  double previous = 0.0, fastest = 0.0;
  for (int c = 0; c < 200; ++c) {
    joints.cycle();
    fastest =
        std::max(fastest, std::abs(joints.master.joint(0).commanded_position - previous) / 0.005);
    previous = joints.master.joint(0).commanded_position;
  }
  EXPECT_LE(fastest, joints.master.config().max_joint_velocity + 1e-9);
  EXPECT_NEAR(joints.sim.drive(0).position(), 1.0, 0.01);
  EXPECT_NEAR(joints.sim.drive(1).position(), -1.0, 0.01);
}

TEST(JointsOverVirtualCan, QuickStopHoldsEveryJoint) {
  sim::InProcessJoints joints;
  ASSERT_TRUE(joints.bring_up());
  for (int c = 0; c < 300; ++c) {
    joints.master.set_target_positions(testing::travelling_wave_joint_angles(c * 0.005, 2.0));
    joints.cycle();
  }
  joints.master.quick_stop();
  for (int c = 0; c < 60; ++c) joints.cycle();
  const auto held = joints.sim.joint_positions();
  for (int c = 0; c < 100; ++c) {
    joints.master.set_target_positions(testing::travelling_wave_joint_angles(1.5 + c * 0.005, 2.0));
    joints.cycle();
  }
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(joints.master.joint(k).power_state, can::cia402::PowerState::kQuickStopActive);
    EXPECT_NEAR(joints.sim.drive(k).position(), held[k], 1e-6);
    EXPECT_NEAR(joints.sim.drive(k).velocity(), 0.0, 1e-6);
  }
}

TEST(JointsOverVirtualCan, MasterSpeedLimitDefaultStaysBelowTheDrives) {
  EXPECT_LT(can::MasterConfig{}.max_joint_velocity, sim::ServoParameters{}.max_velocity);
}

TEST(JointsOverVirtualCan, FullRangeMoveAtTheMastersSpeedLimitDoesNotFault) {
  // With a master slewing faster than the drive can follow, this legal move lags until the
  // drive's following-error monitor faults it.
  sim::InProcessJoints joints;
  ASSERT_TRUE(joints.bring_up());
  const auto& d = joints.master.config().drives[0];
  for (const double goal : {d.min_position_rad, d.max_position_rad, d.min_position_rad}) {
    joints.master.set_target_positions(std::vector<double>(4, goal));
    for (int c = 0; c < 400; ++c) {
      joints.cycle();
      for (const MasterEvent& e : joints.master.take_events())
        ASSERT_FALSE(e.requires_safe_stop()) << e.message;
    }
    for (std::size_t k = 0; k < 4; ++k) EXPECT_NEAR(joints.sim.drive(k).position(), goal, 0.01);
  }
  EXPECT_TRUE(joints.master.all_operation_enabled());
}

}  // namespace
}  // namespace anguilla
