#include "drivers/can/canopen_frames.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace anguilla::can::canopen {
namespace {

TEST(CobId, SplitsFunctionAndNode) {
  EXPECT_EQ(split_cob_id(0x000).function, cob::kNmt);
  EXPECT_EQ(split_cob_id(0x080).node, 0);
  EXPECT_EQ(split_cob_id(0x083).function, cob::kEmcy);
  EXPECT_EQ(split_cob_id(0x083).node, 3);
  EXPECT_EQ(split_cob_id(0x284).function, cob::kTpdo2);
  EXPECT_EQ(split_cob_id(0x77F).node, 127);
}

TEST(Nmt, EncodesCommandAndNodeAndRoundTrips) {
  const CanFrame f = encode_nmt(NmtCommand::kStart, 3);
  EXPECT_EQ(f.to_string(), "000#0103");
  EXPECT_EQ(encode_nmt(NmtCommand::kResetCommunication, 0).to_string(), "000#8200");
  const auto r = decode_nmt(f);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->command, NmtCommand::kStart);
  EXPECT_EQ(r->node, 3);
  EXPECT_THROW(encode_nmt(NmtCommand::kStop, 128), std::invalid_argument);
}

TEST(Nmt, MalformedFramesAreRejected) {
  std::string why;
  EXPECT_FALSE(decode_nmt(CanFrame::make(0x000, {0x01}), &why));
  EXPECT_NE(why.find("1 data bytes"), std::string::npos);
  EXPECT_FALSE(decode_nmt(CanFrame::make(0x000, {0x07, 0x01}), &why));
  EXPECT_NE(why.find("0x07"), std::string::npos);
  EXPECT_FALSE(decode_nmt(CanFrame::make(0x000, {0x01, 0x80})));
  CanFrame rtr = CanFrame::make(0x000, {0x01, 0x01});
  rtr.is_remote = true;
  EXPECT_FALSE(decode_nmt(rtr));
}

TEST(Heartbeat, BootUpAndStatesRoundTrip) {
  EXPECT_EQ(encode_heartbeat(5, NmtState::kBootUp).to_string(), "705#00");
  for (NmtState s :
       {NmtState::kBootUp, NmtState::kStopped, NmtState::kOperational, NmtState::kPreOperational}) {
    const auto hb = decode_heartbeat(encode_heartbeat(9, s));
    ASSERT_TRUE(hb);
    EXPECT_EQ(hb->node, 9);
    EXPECT_EQ(hb->state, s);
  }
  EXPECT_FALSE(decode_heartbeat(CanFrame::make(0x705, {0x05, 0x00})));
  EXPECT_FALSE(decode_heartbeat(CanFrame::make(0x705, {0x33})));
  EXPECT_FALSE(decode_heartbeat(CanFrame::make(0x700, {0x05})));
  EXPECT_FALSE(decode_heartbeat(CanFrame::make(0x185, {0x05})));
}

TEST(Sync, HasNoData) {
  EXPECT_EQ(encode_sync().to_string(), "080#");
  EXPECT_TRUE(is_sync(encode_sync()));
  EXPECT_FALSE(is_sync(CanFrame::make(0x081, {})));
  EXPECT_FALSE(is_sync(CanFrame::make(0x080, {1, 2})));
}

TEST(Emcy, RoundTripsAndDescribesCodes) {
  Emergency e;
  e.node = 2;
  e.error_code = emcy_code::kFollowingError;
  e.error_register = 0x21;
  e.manufacturer = {1, 2, 3, 4, 5};
  const CanFrame f = encode_emcy(e);
  EXPECT_EQ(f.to_string(), "082#1186210102030405");
  const auto d = decode_emcy(f);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->node, 2);
  EXPECT_EQ(d->error_code, 0x8611);
  EXPECT_EQ(d->error_register, 0x21);
  EXPECT_EQ(d->manufacturer[4], 5);
  EXPECT_EQ(describe_emcy_code(0x8611), "following error");
  EXPECT_EQ(describe_emcy_code(0x3110), "mains over-voltage");
  EXPECT_EQ(describe_emcy_code(0x3210), "DC-link over-voltage");
  EXPECT_EQ(describe_emcy_code(0x4201), "temperature (0x4201)");
  std::string why;
  EXPECT_FALSE(decode_emcy(CanFrame::make(0x082, {0x11, 0x86, 0x21}), &why));
  EXPECT_NE(why.find("3 data bytes"), std::string::npos);
  EXPECT_FALSE(decode_emcy(CanFrame::make(0x080, {0, 0, 0, 0, 0, 0, 0, 0})));
}

TEST(Pdo, ControlStatusAndVelocityRoundTripLittleEndian) {
  const CanFrame rpdo = encode_control_pdo(1, {0x000F, -2});
  EXPECT_EQ(rpdo.to_string(), "201#0F00FEFFFFFF");
  const auto c = decode_control_pdo(rpdo, 1);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->controlword, 0x000F);
  EXPECT_EQ(c->target_position, -2);

  const CanFrame tpdo1 = encode_status_pdo(4, {0x1637, 100000});
  EXPECT_EQ(tpdo1.to_string(), "184#3716A0860100");
  const auto s = decode_status_pdo(tpdo1, 4);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->statusword, 0x1637);
  EXPECT_EQ(s->position_actual, 100000);

  const CanFrame tpdo2 = encode_velocity_pdo(4, {-1000});
  EXPECT_EQ(tpdo2.to_string(), "284#18FCFFFF");
  const auto v = decode_velocity_pdo(tpdo2, 4);
  ASSERT_TRUE(v);
  EXPECT_EQ(v->velocity_actual, -1000);
}

TEST(Pdo, WrongLengthOrNodeIsRejected) {
  std::string why;
  EXPECT_FALSE(decode_status_pdo(CanFrame::make(0x184, {0x37, 0x16, 0xA0, 0x86, 0x01}), 4, &why));
  EXPECT_NE(why.find("5 data bytes, expected 6"), std::string::npos);
  EXPECT_FALSE(decode_status_pdo(encode_status_pdo(3, {}), 4));
  EXPECT_FALSE(decode_control_pdo(CanFrame::make(0x201, {0x0F, 0, 0, 0, 0, 0, 0}), 1));
  EXPECT_FALSE(decode_velocity_pdo(CanFrame::make(0x284, {0, 0, 0, 0, 0}), 4));
}

}  // namespace
}  // namespace anguilla::can::canopen
