#include "drivers/sim/simulated_drive.h"

#include <chrono>
#include <cmath>

#include <gtest/gtest.h>

#include "drivers/can/sdo_frames.h"

namespace anguilla::sim {
namespace {

using namespace std::chrono_literals;
namespace co = can::canopen;
using can::CanFrame;
using can::cia402::PowerState;

class DriveTest : public ::testing::Test {
 protected:
  DriveTest() : drive(3, ServoParameters{}, can::JointScaling{}) { drive.power_on(0ns, out); }
  std::vector<CanFrame> feed(const CanFrame& f) {
    out.clear();
    drive.on_frame(f, now, out);
    return out;
  }
  void run(int ms) {
    for (int k = 0; k < ms; ++k) {
      drive.step(now, 1e-3, out);
      now += 1ms;
    }
  }
  void operational_and_enabled() {
    feed(co::encode_sdo_download(3, {0x6060, 0}, 8, 1));
    feed(co::encode_nmt(co::NmtCommand::kStart, 0));
    for (std::uint16_t cw : {0x06, 0x07, 0x0F}) feed(co::encode_control_pdo(3, {cw, 0}));
    ASSERT_EQ(drive.power_state(), PowerState::kOperationEnabled);
  }
  SimulatedDrive drive;
  std::vector<CanFrame> out;
  can::Nanoseconds now{0};
};

TEST_F(DriveTest, BootsUpPreOperational) {
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].to_string(), "703#00");
  EXPECT_EQ(drive.nmt_state(), co::NmtState::kPreOperational);
}

TEST_F(DriveTest, SdoServerAnswersAndAborts) {
  auto r = feed(co::encode_sdo_download(3, {0x1017, 0}, 20, 2));
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].to_string(), "583#6017100000000000");
  r = feed(co::encode_sdo_upload(3, {0x6041, 0}));
  ASSERT_EQ(r.size(), 1u);
  const auto resp = co::decode_sdo_response(r[0], 3);
  ASSERT_TRUE(resp);
  EXPECT_EQ(resp->kind, co::SdoResponse::Kind::kUploadData);
  EXPECT_EQ(resp->value & 0x4F, 0x40u);  // switch on disabled
  r = feed(co::encode_sdo_upload(3, {0x2222, 0}));
  EXPECT_EQ(co::decode_sdo_response(r.at(0), 3)->value, co::sdo_abort::kNoObject);
  CanFrame segmented = co::encode_sdo_upload(3, {0x1008, 0});
  segmented.data[0] = 0x21;
  r = feed(segmented);
  EXPECT_EQ(co::decode_sdo_response(r.at(0), 3)->value, co::sdo_abort::kInvalidCommand);
  EXPECT_TRUE(feed(co::encode_sdo_upload(4, {0x6041, 0})).empty());  // another node's
  drive.set_sdo_refused(true);
  r = feed(co::encode_sdo_download(3, {0x6060, 0}, 8, 1));
  EXPECT_EQ(co::decode_sdo_response(r.at(0), 3)->value, co::sdo_abort::kCannotStoreDeviceState);
}

TEST_F(DriveTest, HeartbeatAtTheConfiguredPeriodUnlessDropped) {
  feed(co::encode_sdo_download(3, {0x1017, 0}, 10, 2));
  out.clear();
  run(100);
  int beats = 0;
  for (const CanFrame& f : out) beats += f.id == 0x703;
  EXPECT_EQ(beats, 10);
  drive.set_heartbeat_dropped(true);
  out.clear();
  run(100);
  EXPECT_TRUE(out.empty());
}

TEST_F(DriveTest, PdosOnlyInOperationalAndSyncAnswersWithFeedback) {
  EXPECT_TRUE(feed(co::encode_sync()).empty());  // pre-operational: no PDOs
  feed(co::encode_control_pdo(3, {0x06, 0}));
  EXPECT_EQ(drive.power_state(), PowerState::kSwitchOnDisabled);  // RPDO ignored
  operational_and_enabled();
  const auto r = feed(co::encode_sync());
  ASSERT_EQ(r.size(), 2u);
  const auto status = co::decode_status_pdo(r[0], 3);
  ASSERT_TRUE(status);
  EXPECT_EQ(can::cia402::decode_statusword(status->statusword), PowerState::kOperationEnabled);
  EXPECT_TRUE(co::decode_velocity_pdo(r[1], 3));
}

TEST_F(DriveTest, TargetsTakeEffectAtSyncAndAreTracked) {
  operational_and_enabled();
  const can::JointScaling s;
  feed(co::encode_control_pdo(3, {0x0F, s.to_counts(0.05)}));
  run(5);
  EXPECT_EQ(drive.position(), 0.0);  // not before the SYNC
  feed(co::encode_sync());
  run(500);
  EXPECT_NEAR(drive.position(), 0.05, 1e-4);
}

TEST_F(DriveTest, MalformedRpdoNeverMovesTheJoint) {
  operational_and_enabled();
  const auto rejected = drive.counters().frames_rejected;
  feed(CanFrame::make(0x203, {0x0F, 0x00, 0xFF, 0xFF, 0x7F}));              // 5 bytes
  feed(CanFrame::make(0x203, {0x0F, 0x00, 0xFF, 0xFF, 0xFF, 0x7F, 0x00}));  // 7 bytes
  feed(CanFrame::make(0x080, {1, 2, 3}));                                   // not a SYNC
  feed(co::encode_sync());
  run(200);
  EXPECT_EQ(drive.position(), 0.0);
  EXPECT_EQ(drive.counters().frames_rejected, rejected + 3);
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled);
}

TEST_F(DriveTest, TargetsAreClampedToThePositionLimits) {
  feed(co::encode_sdo_download(3, {0x607D, 2}, 1000, 4));
  operational_and_enabled();
  feed(co::encode_control_pdo(3, {0x0F, 5000}));
  feed(co::encode_sync());
  run(500);
  EXPECT_NEAR(drive.position(), can::JointScaling{}.to_radians(1000), 1e-4);
}

TEST_F(DriveTest, StuckJointFaultsWithFollowingErrorEmcy) {
  operational_and_enabled();
  drive.set_stuck(true);
  feed(co::encode_control_pdo(3, {0x0F, can::JointScaling{}.to_counts(1.0)}));
  feed(co::encode_sync());
  out.clear();
  run(30);
  EXPECT_EQ(drive.power_state(), PowerState::kFault);
  bool emcy = false;
  for (const CanFrame& f : out)
    if (const auto e = co::decode_emcy(f)) emcy |= e->error_code == co::emcy_code::kFollowingError;
  EXPECT_TRUE(emcy);
  // Fault reset (rising edge of bit 7) back to switch on disabled.
  feed(co::encode_control_pdo(3, {0x00, 0}));
  feed(co::encode_control_pdo(3, {0x80, 0}));
  EXPECT_EQ(drive.power_state(), PowerState::kSwitchOnDisabled);
}

TEST_F(DriveTest, BusOffDriveNeitherSendsNorReceives) {
  operational_and_enabled();
  drive.set_bus_off(true);
  EXPECT_TRUE(feed(co::encode_sync()).empty());
  feed(co::encode_control_pdo(3, {0x00, 0}));
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled);
}

TEST_F(DriveTest, CorruptedFramesAreOneByteShort) {
  operational_and_enabled();
  drive.corrupt_next_frames(1);
  const auto r = feed(co::encode_sync());
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].dlc, 5);
  EXPECT_FALSE(co::decode_status_pdo(r[0], 3));
  EXPECT_TRUE(co::decode_velocity_pdo(r[1], 3));
}

TEST(SimulatedDriveEncoder, QuantisesAndAddsSeededNoise) {
  auto reported = [](const EncoderModel& enc, std::uint64_t seed) {
    SimulatedDrive d(1, ServoParameters{}, can::JointScaling{100000.0, 0}, enc, seed, 0.01234);
    std::vector<CanFrame> out;
    d.power_on(0ns, out);
    d.on_frame(co::encode_nmt(co::NmtCommand::kStart, 1), 0ns, out);
    out.clear();
    std::vector<double> q;
    for (int k = 0; k < 200; ++k) {
      out.clear();
      d.on_frame(co::encode_sync(), 0ns, out);
      q.push_back(can::JointScaling{100000.0, 0}.to_radians(
          co::decode_status_pdo(out.at(0), 1)->position_actual));
    }
    return q;
  };
  for (double q : reported({0.0, 0.005}, 1)) EXPECT_NEAR(q, 0.01, 1e-9);  // 0.01234 -> 0.010
  const auto noisy = reported({0.001, 0.0}, 7);
  EXPECT_EQ(noisy, reported({0.001, 0.0}, 7));  // seeded
  double mean = 0.0, var = 0.0;
  for (double q : noisy) mean += q / noisy.size();
  for (double q : noisy) var += (q - mean) * (q - mean) / noisy.size();
  EXPECT_NEAR(mean, 0.01234, 0.0005);
  EXPECT_NEAR(std::sqrt(var), 0.001, 0.0003);
}

TEST_F(DriveTest, QuickStopsAndSendsEmcyWhenTheMastersHeartbeatStops) {
  operational_and_enabled();
  ASSERT_EQ(
      co::decode_sdo_response(feed(co::encode_sdo_download(3, {0x6007, 0}, 3, 2)).at(0), 3)->kind,
      co::SdoResponse::Kind::kDownloadDone);
  ASSERT_EQ(
      co::decode_sdo_response(feed(co::encode_sdo_download(3, {0x1016, 1}, 0x007F0064, 4)).at(0), 3)
          ->kind,
      co::SdoResponse::Kind::kDownloadDone);  // master 0x7F, 100 ms
  const CanFrame master_heartbeat = co::encode_heartbeat(0x7F, co::NmtState::kOperational);
  for (int k = 0; k < 10; ++k) {  // 200 ms of heartbeats every 20 ms: no reaction
    feed(master_heartbeat);
    run(20);
  }
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled);
  feed(master_heartbeat);
  out.clear();
  run(100);  // silent for exactly the consumer time: still fine
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled);
  run(2);
  EXPECT_EQ(drive.power_state(), PowerState::kQuickStopActive);
  int emcys = 0;
  for (const CanFrame& f : out) {
    if (f.id != 0x083) continue;
    ++emcys;
    const auto e = co::decode_emcy(f);
    ASSERT_TRUE(e);
    EXPECT_EQ(e->error_code, co::emcy_code::kHeartbeatError);
    EXPECT_EQ(e->error_register & 0x10, 0x10);  // communication error
  }
  EXPECT_EQ(emcys, 1);
  out.clear();
  run(300);  // one reaction per loss; the joint holds
  for (const CanFrame& f : out) EXPECT_NE(f.id, 0x083u) << f.to_string();
  EXPECT_NEAR(drive.velocity(), 0.0, 1e-9);
}

TEST_F(DriveTest, ConsumerWatchesOnlyAfterTheFirstHeartbeatAndFaultsByDefault) {
  operational_and_enabled();
  feed(co::encode_sdo_download(3, {0x1016, 1}, 0x007F0064, 4));
  run(500);  // no heartbeat of the master yet: not monitored
  EXPECT_EQ(drive.power_state(), PowerState::kOperationEnabled);
  feed(co::encode_heartbeat(0x7F, co::NmtState::kOperational));
  feed(co::encode_heartbeat(0x05, co::NmtState::kOperational));  // another node: ignored
  run(102);
  EXPECT_EQ(drive.power_state(), PowerState::kFault);  // 0x6007 default 1: fault
  EXPECT_EQ(drive.object_dictionary().get(0x603F), co::emcy_code::kHeartbeatError);
}

TEST_F(DriveTest, ConsumerAndAbortOptionObjectsRefuseBadValues) {
  auto code = [&](co::OdAddress a, std::uint32_t v, int size) {
    const auto r = co::decode_sdo_response(feed(co::encode_sdo_download(3, a, v, size)).at(0), 3);
    return r->kind == co::SdoResponse::Kind::kAbort ? r->value : 0u;
  };
  EXPECT_EQ(code({0x6007, 0}, 4, 2), co::sdo_abort::kValueRange);
  EXPECT_EQ(code({0x1016, 1}, 0x017F0064, 4), co::sdo_abort::kValueRange);  // reserved bits
  EXPECT_EQ(code({0x1016, 0}, 2, 1), co::sdo_abort::kReadOnly);
  EXPECT_EQ(code({0x6007, 0}, 2, 2), 0u);
}

}  // namespace
}  // namespace anguilla::sim
