// The master against a hand-played drive (the test's own endpoint on a VirtualCanBus).
#include "drivers/can/cia402_master.h"

#include <chrono>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/virtual_can_bus.h"

namespace anguilla::can {
namespace {

using namespace std::chrono_literals;
namespace co = canopen;
using Kind = MasterEvent::Kind;

constexpr std::uint16_t kOperationEnabled = 0x0637;
constexpr std::uint16_t kQuickStopActive = 0x0217;
constexpr std::uint16_t kSwitchOnDisabled = 0x0250;
constexpr std::uint16_t kFault = 0x0208;

class MasterTest : public ::testing::Test {
 protected:
  MasterTest()
      : bus(clock),
        master_end(bus.open("master")),
        drive(bus.open("drive")),
        master(*master_end, clock, MasterConfig::with_nodes({5})) {}

  std::vector<CanFrame> drain() {
    std::vector<CanFrame> out;
    while (auto f = drive->receive(0ns)) out.push_back(*f);
    return out;
  }
  void cycle() {
    master.cycle();
    clock.advance(5ms);
  }
  /// Plays a drive that accepts every SDO and reports CSP, until NMT start.
  void configure() {
    master.start();
    drain();
    drive->send(co::encode_heartbeat(5, co::NmtState::kBootUp));
    for (int c = 0; c < 40; ++c) {
      cycle();
      for (const CanFrame& f : drain()) {
        if (f.id == 0x605) {
          const auto req = co::decode_sdo_request(f, 5);
          ASSERT_TRUE(req);
          if (req->kind == co::SdoRequest::Kind::kDownload) {
            writes.push_back(req->address.index);
            drive->send(co::encode_sdo_download_done(5, req->address));
          } else {
            drive->send(co::encode_sdo_upload_data(5, req->address, 8, 1));
          }
        }
        if (f.id == 0x000 && f.data[0] == 0x01) return;  // NMT start
      }
    }
    FAIL() << "no NMT start";
  }
  /// The drive reports `statusword`; returns the controlword of the RPDO1 the master answers
  /// with in the next cycle (-1 if none).
  int controlword_after(std::uint16_t statusword) {
    drive->send(co::encode_status_pdo(5, {statusword, 0}));
    cycle();
    int cw = -1;
    for (const CanFrame& f : drain())
      if (f.id == 0x205)
        if (const auto rpdo = co::decode_control_pdo(f, 5)) cw = rpdo->controlword;
    return cw;
  }
  /// configure(), enable() and the drive reporting operation enabled, answered with "enable
  /// operation"; the events so far are taken. Call it inside ASSERT_NO_FATAL_FAILURE.
  void operation_enabled() {
    ASSERT_NO_FATAL_FAILURE(configure());
    master.enable();
    ASSERT_EQ(controlword_after(kOperationEnabled), 0x000F);
    master.take_events();
  }
  bool has_event(Kind kind) {
    for (const MasterEvent& e : master.take_events())
      if (e.kind == kind) return true;
    return false;
  }

  SteppedClock clock;
  VirtualCanBus bus;
  std::unique_ptr<CanChannel> master_end, drive;
  Cia402Master master;
  std::vector<std::uint16_t> writes;
};

TEST_F(MasterTest, StartResetsEachNodesCommunication) {
  master.start();
  const auto frames = drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].to_string(), "000#8205");
}

TEST_F(MasterTest, SendsNmtCommandsAndReportsANodeLeavingOperational) {
  configure();
  drive->send(co::encode_status_pdo(5, {0x0250, 0}));
  cycle();
  ASSERT_EQ(master.joint(0).phase, NodePhase::kOperational);
  drain();
  master.send_nmt(co::NmtCommand::kEnterPreOperational, 5);
  const auto frames = drain();
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].to_string(), "000#8005");
  drive->send(co::encode_heartbeat(5, co::NmtState::kPreOperational));
  cycle();
  EXPECT_TRUE(has_event(Kind::kUnexpectedNmtState));
  EXPECT_THROW(master.send_nmt(co::NmtCommand::kStop, 200), std::invalid_argument);
}

TEST_F(MasterTest, ConfiguresInOrderThenStartsTheNode) {
  configure();
  ASSERT_EQ(writes.size(), 28u);
  EXPECT_EQ(writes[0], 0x1400);
  EXPECT_EQ(writes[7], 0x1800);
  EXPECT_EQ(writes[14], 0x1801);
  EXPECT_EQ(
      std::vector<std::uint16_t>(writes.begin() + 20, writes.end()),
      (std::vector<std::uint16_t>{0x6060, 0x60C2, 0x60C2, 0x607D, 0x607D, 0x1017, 0x6007, 0x1016}));
  EXPECT_EQ(master.joint(0).phase, NodePhase::kStarting);
  EXPECT_TRUE(has_event(Kind::kConfigured));
}

TEST_F(MasterTest, HoldsTargetAtActualPositionUntilOperationEnabled) {
  configure();
  master.set_target_positions(std::vector<double>{1.0});
  master.enable();
  const std::int32_t actual = master.config().drives[0].scaling.to_counts(0.3);
  drive->send(co::encode_status_pdo(5, {0x0250, actual}));  // switch on disabled
  cycle();
  bool saw_rpdo = false;
  for (const CanFrame& f : drain()) {
    if (f.id != 0x205) continue;
    const auto rpdo = co::decode_control_pdo(f, 5);
    ASSERT_TRUE(rpdo);
    EXPECT_EQ(rpdo->controlword, 0x0006);  // shutdown: towards ready to switch on
    EXPECT_EQ(rpdo->target_position, actual);
    saw_rpdo = true;
  }
  EXPECT_TRUE(saw_rpdo);
  EXPECT_EQ(master.joint(0).phase, NodePhase::kOperational);
}

TEST_F(MasterTest, SdoAbortFailsStartUpWithTheCode) {
  master.start();
  drain();
  drive->send(co::encode_heartbeat(5, co::NmtState::kBootUp));
  cycle();
  std::vector<CanFrame> requests;
  for (const CanFrame& f : drain())
    if (f.id == 0x605) requests.push_back(f);
  ASSERT_EQ(requests.size(), 1u);  // one transfer in flight
  const auto request = co::decode_sdo_request(requests[0], 5);
  ASSERT_TRUE(request);
  EXPECT_EQ(request->address.index, 0x1400);  // the PDO layout comes first
  drive->send(co::encode_sdo_server_abort(5, request->address, co::sdo_abort::kValueRange));
  cycle();
  bool aborted = false, failed = false;
  for (const MasterEvent& e : master.take_events()) {
    if (e.kind == Kind::kSdoAborted) {
      aborted = true;
      EXPECT_EQ(e.sdo_abort_code, co::sdo_abort::kValueRange);
      EXPECT_NE(e.message.find("value range of parameter exceeded"), std::string::npos);
      EXPECT_TRUE(e.message.find("0x1400:01") != std::string::npos) << e.message;
    }
    failed |= e.kind == Kind::kStartupFailed && e.requires_safe_stop();
  }
  EXPECT_TRUE(aborted);
  EXPECT_TRUE(failed);
  EXPECT_EQ(master.joint(0).phase, NodePhase::kFailed);
}

TEST_F(MasterTest, ModeDisplayOtherThanCspFailsStartUp) {
  master.start();
  drain();
  drive->send(co::encode_heartbeat(5, co::NmtState::kBootUp));
  for (int c = 0; c < 40; ++c) {
    cycle();
    for (const CanFrame& f : drain()) {
      const auto req = co::decode_sdo_request(f, 5);
      if (!req) continue;
      drive->send(req->kind == co::SdoRequest::Kind::kDownload
                      ? co::encode_sdo_download_done(5, req->address)
                      : co::encode_sdo_upload_data(5, req->address, 1, 1));  // profile position
    }
  }
  EXPECT_EQ(master.joint(0).phase, NodePhase::kFailed);
}

TEST_F(MasterTest, NoBootUpFailsAfterTheBootTimeout) {
  master.start();
  for (int c = 0; c < 590; ++c) cycle();  // 2.95 s < 3 s
  EXPECT_FALSE(has_event(Kind::kStartupFailed));
  for (int c = 0; c < 20; ++c) cycle();
  EXPECT_EQ(master.joint(0).phase, NodePhase::kFailed);
}

TEST_F(MasterTest, MalformedAndUnexpectedFramesAreCountedAndIgnored) {
  configure();
  drive->send(co::encode_status_pdo(5, {0x0637, 1000}));
  cycle();
  const double position = master.joint(0).position;
  ASSERT_TRUE(master.joint(0).has_position);
  const auto rejected = master.counters().frames_rejected;
  const auto unexpected = master.counters().frames_unexpected;
  drive->send(CanFrame::make(0x185, {0x37, 0x06, 0xFF, 0xFF, 0xFF}));  // TPDO1 one byte short
  drive->send(CanFrame::make(0x285, {1, 2, 3}));                       // TPDO2 short
  drive->send(co::encode_sdo_download_done(5, {0x6060, 0}));           // SDO out of order
  drive->send(CanFrame::make(0x705, {0x42}));                          // heartbeat, bad state
  drive->send(CanFrame::make(0x085, {1, 2}));                          // EMCY short
  drive->send(co::encode_status_pdo(5, {0x0001, 999999}));             // undefined statusword
  drive->send(co::encode_status_pdo(9, {0x0637, 999999}));             // node we do not own
  drive->send(CanFrame::make(0x123, {1}));                             // no CANopen object
  cycle();
  EXPECT_EQ(master.counters().frames_rejected, rejected + 6);
  EXPECT_EQ(master.counters().frames_unexpected, unexpected + 2);
  EXPECT_EQ(master.joint(0).position, position);
  EXPECT_TRUE(has_event(Kind::kFrameRejected));
}

TEST_F(MasterTest, SilentOperationalDriveIsReportedByTheNextCycle) {
  configure();
  drive->send(co::encode_status_pdo(5, {0x0637, 0}));
  cycle();  // operational; this cycle's SYNC is not answered
  master.take_events();
  cycle();
  bool missing = false;
  for (const MasterEvent& e : master.take_events()) missing |= e.kind == Kind::kFeedbackMissing;
  EXPECT_TRUE(missing);
  EXPECT_EQ(master.joint(0).missed_syncs, 1);
}

TEST_F(MasterTest, BadSetpointsAreRefusedNamingTheValue) {
  EXPECT_THROW(master.set_target_positions(std::vector<double>{1.0, 2.0}), std::invalid_argument);
  try {
    master.set_target_positions(std::vector<double>{std::nan("")});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("joint 0 target nan"), std::string::npos) << e.what();
  }
}

TEST_F(MasterTest, DriveLeavingOperationEnabledOnItsOwnIsHeldStoppedUntilEnable) {
  ASSERT_NO_FATAL_FAILURE(operation_enabled());
  // The drive drops to quick stop active by itself (local quick stop input, STO, ...).
  EXPECT_EQ(controlword_after(kQuickStopActive), cia402::controlword::kQuickStop);
  bool reported = false;
  for (const MasterEvent& e : master.take_events()) {
    if (e.kind != Kind::kLeftOperationEnabled) continue;
    reported = true;
    EXPECT_TRUE(e.requires_safe_stop()) << e.message;
    EXPECT_EQ(e.node, 5);
    EXPECT_EQ(e.power_state, cia402::PowerState::kQuickStopActive);
    EXPECT_NE(e.message.find("quick stop active"), std::string::npos) << e.message;
  }
  EXPECT_TRUE(reported);
  // Not driven back up, whatever it reports next.
  for (int c = 0; c < 5; ++c) EXPECT_EQ(controlword_after(kQuickStopActive), 0x0002);
  for (int c = 0; c < 5; ++c) EXPECT_EQ(controlword_after(kSwitchOnDisabled), 0x0002);
  // An explicit enable() starts it again from the bottom.
  master.enable();
  EXPECT_EQ(controlword_after(kSwitchOnDisabled), cia402::controlword::kShutdown);
}

TEST_F(MasterTest, DriveDroppingToSwitchOnDisabledIsReportedAndNotReEnabled) {
  ASSERT_NO_FATAL_FAILURE(operation_enabled());
  EXPECT_NE(controlword_after(kSwitchOnDisabled), cia402::controlword::kShutdown);
  EXPECT_TRUE(has_event(Kind::kLeftOperationEnabled));
  for (int c = 0; c < 5; ++c) EXPECT_NE(controlword_after(kSwitchOnDisabled), 0x0006);
}

TEST_F(MasterTest, CommandedQuickStopIsNoDropOut) {
  ASSERT_NO_FATAL_FAILURE(operation_enabled());
  master.quick_stop();
  EXPECT_EQ(controlword_after(kQuickStopActive), 0x0002);
  EXPECT_FALSE(has_event(Kind::kLeftOperationEnabled));
}

TEST_F(MasterTest, FaultResetLeavesTheDriveDisabledUntilEnable) {
  ASSERT_NO_FATAL_FAILURE(operation_enabled());
  EXPECT_EQ(controlword_after(kFault), 0x0000);
  EXPECT_TRUE(has_event(Kind::kDriveFault));
  master.fault_reset();
  EXPECT_EQ(controlword_after(kFault), cia402::controlword::kFaultReset);
  for (int c = 0; c < 5; ++c) EXPECT_EQ(controlword_after(kSwitchOnDisabled), 0x0000);
  master.enable();
  EXPECT_EQ(controlword_after(kSwitchOnDisabled), cia402::controlword::kShutdown);
}

TEST_F(MasterTest, StalledMasterLowersGoalsInsteadOfEnablingOnStaleStates) {
  ASSERT_NO_FATAL_FAILURE(operation_enabled());
  ASSERT_EQ(controlword_after(kOperationEnabled), 0x000F);
  master.take_events();
  // No cycle() for longer than the drives wait for the master's heartbeat: they may have
  // quick-stopped, and 0x000F would re-enable them (T16) before the master sees it.
  clock.advance(master.config().drive_heartbeat_consumer_time);
  cycle();
  bool stalled = false;
  for (const MasterEvent& e : master.take_events())
    if (e.kind == Kind::kMasterStalled) stalled = e.requires_safe_stop();
  EXPECT_TRUE(stalled);
  int cw = -1;
  for (const CanFrame& f : drain())
    if (f.id == 0x205) cw = co::decode_control_pdo(f, 5)->controlword;
  EXPECT_EQ(cw, cia402::controlword::kQuickStop);
  EXPECT_EQ(controlword_after(kQuickStopActive), 0x0002);
  EXPECT_FALSE(has_event(Kind::kMasterStalled));  // once per stall
  master.enable();
  EXPECT_EQ(controlword_after(kQuickStopActive), 0x0000);  // from the bottom again
}

TEST_F(MasterTest, ProducesItsHeartbeatEveryMasterHeartbeatTime) {
  configure();
  drain();
  int beats = 0;
  for (int c = 0; c < 40; ++c) {  // 200 ms
    cycle();
    for (const CanFrame& f : drain()) {
      if (f.id != 0x77F) continue;
      ++beats;
      EXPECT_EQ(f.to_string(), "77F#05");
    }
  }
  EXPECT_EQ(beats, 4);  // every 50 ms
}

TEST_F(MasterTest, HeartbeatErrorEmcyLowersThatDrivesGoalBeforeItsStatuswordArrives) {
  ASSERT_NO_FATAL_FAILURE(operation_enabled());
  co::Emergency em;
  em.node = 5;
  em.error_code = co::emcy_code::kHeartbeatError;
  em.error_register = 0x11;
  drive->send(co::encode_emcy(em));
  // Its last statusword still says operation enabled; 0x000F would re-enable it (T16).
  EXPECT_EQ(controlword_after(kOperationEnabled), cia402::controlword::kQuickStop);
}

}  // namespace
}  // namespace anguilla::can
