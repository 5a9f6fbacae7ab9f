#include "drivers/can/can_frame.h"

#include <stdexcept>

#include <gtest/gtest.h>

#include "drivers/can/can_bus_error.h"

namespace anguilla::can {
namespace {

TEST(CanFrame, MakeCopiesBytesAndPrintsLikeCandump) {
  const CanFrame f = CanFrame::make(0x181, {0x37, 0x02, 0x10, 0x27, 0x00, 0x00});
  EXPECT_EQ(f.dlc, 6);
  EXPECT_EQ(f.data[3], 0x27);
  EXPECT_EQ(f.to_string(), "181#370210270000");
}

TEST(CanFrame, InvalidFramesAreRefusedNamingTheValue) {
  EXPECT_THROW(CanFrame::make(0x800, {}), std::invalid_argument);
  EXPECT_THROW(CanFrame::make(0x100, {1, 2, 3, 4, 5, 6, 7, 8, 9}), std::invalid_argument);
  CanFrame f;
  f.dlc = 9;
  try {
    f.validate();
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("dlc = 9"), std::string::npos);
  }
  f.dlc = 0;
  f.is_extended = true;
  f.id = 0x1FFFFFFF;
  EXPECT_NO_THROW(f.validate());
}

TEST(CanFrame, EqualityIgnoresTimestampAndUnusedBytes) {
  CanFrame a = CanFrame::make(0x080, {});
  CanFrame b = a;
  b.timestamp = Nanoseconds{5};
  b.data[7] = 0xFF;
  EXPECT_EQ(a, b);
  b.dlc = 1;
  EXPECT_FALSE(a == b);
}

TEST(CanBusError, DecodesSocketCanErrorClasses) {
  CanFrame f;
  f.is_error = true;
  f.id = can_error_class::kBusOff;
  f.dlc = 8;
  CanBusError e = decode_bus_error(f);
  EXPECT_TRUE(e.bus_off);
  EXPECT_FALSE(e.error_passive);
  f.id = can_error_class::kController;
  f.data[1] = can_error_controller::kTxPassive;
  e = decode_bus_error(f);
  EXPECT_TRUE(e.error_passive);
  EXPECT_FALSE(e.bus_off);
  EXPECT_EQ(e.to_string(), "error-passive");
  EXPECT_THROW(decode_bus_error(CanFrame::make(0x40, {})), std::invalid_argument);
}

TEST(CanBusError, EncodeDecodeRoundTrip) {
  CanBusError in;
  in.bus_off = true;
  in.error_warning = true;
  const CanBusError out = decode_bus_error(encode_bus_error(in));
  EXPECT_TRUE(out.bus_off);
  EXPECT_TRUE(out.error_warning);
  EXPECT_FALSE(out.error_passive);
  EXPECT_EQ(out.to_string(), "bus-off, error-warning");
}

}  // namespace
}  // namespace anguilla::can
