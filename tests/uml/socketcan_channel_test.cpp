// SocketCanChannel against a real CAN_RAW socket on vcan0. Needs a kernel with CAN (the host
// has none): tests/uml/run runs it inside user-mode Linux. Interface from
// $ANGUILLA_CAN_INTERFACE, default vcan0.
#include "drivers/can/socket_can_channel.h"

#include <net/if.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/can/can_bus_error.h"
#include "runtime/clock/clock.h"

namespace anguilla::can {
namespace {

using namespace std::chrono_literals;

std::string interface_name() {
  const char* env = std::getenv("ANGUILLA_CAN_INTERFACE");
  return env ? env : "vcan0";
}

TEST(SocketCanChannel, RoundTripWithKernelTimestamps) {
  SocketCanChannel a(interface_name()), b(interface_name());
  const Nanoseconds before = SteadyClock().now();
  ASSERT_TRUE(a.send(CanFrame::make(0x181, {0x37, 0x06, 1, 2, 3, 4}))) << a.last_error();
  const auto f = b.receive(1s);
  const Nanoseconds after = SteadyClock().now();
  ASSERT_TRUE(f);
  EXPECT_EQ(*f, CanFrame::make(0x181, {0x37, 0x06, 1, 2, 3, 4}));
  EXPECT_GE(f->timestamp, before - 1ms);  // monotonic, converted from the kernel's stamp
  EXPECT_LE(f->timestamp, after + 1ms);
  EXPECT_FALSE(a.receive(0ns));  // no own frames
}

TEST(SocketCanChannel, ExtendedAndRemoteFramesSurvive) {
  SocketCanChannel a(interface_name()), b(interface_name());
  CanFrame ext = CanFrame::make(0, {9});
  ext.is_extended = true;
  ext.id = 0x1ABCDE12;
  ASSERT_TRUE(a.send(ext));
  CanFrame rtr;
  rtr.id = 0x701;
  rtr.is_remote = true;
  ASSERT_TRUE(a.send(rtr));
  const auto f1 = b.receive(1s);
  const auto f2 = b.receive(1s);
  ASSERT_TRUE(f1 && f2);
  EXPECT_EQ(*f1, ext);
  EXPECT_TRUE(f2->is_remote);
  EXPECT_EQ(f2->id, 0x701u);
}

TEST(SocketCanChannel, FiltersSelectFrames) {
  SocketCanChannel a(interface_name()), b(interface_name());
  b.set_filters({{0x180, 0x780}});
  a.send(CanFrame::make(0x080, {}));
  a.send(CanFrame::make(0x605, {0x40, 0, 0, 0, 0, 0, 0, 0}));
  a.send(CanFrame::make(0x184, {1}));
  const auto f = b.receive(1s);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->id, 0x184u);
  EXPECT_FALSE(b.receive(20ms));
  b.set_filters({});
  a.send(CanFrame::make(0x080, {}));
  EXPECT_TRUE(b.receive(1s));
}

TEST(SocketCanChannel, SendOnADownInterfaceFailsAtOnceNamingTheError) {
  // tests/uml/guest creates vcan1 and leaves it down.
  if (if_nametoindex("vcan1") == 0) GTEST_SKIP() << "no vcan1";
  SocketCanChannel down("vcan1");
  const std::vector<CanFrame> batch{CanFrame::make(0x205, {0x0F, 0, 0, 0, 0, 0}),
                                    CanFrame::make(0x080, {})};
  EXPECT_EQ(down.send_batch(batch), 0u);  // ENETDOWN is fatal: nothing carried over
  EXPECT_NE(down.last_error().find("Network is down"), std::string::npos) << down.last_error();
  EXPECT_EQ(down.tx_carried_over(), 0u);
}

TEST(SocketCanChannel, FramesDroppedByAFullReceiveQueueAreCounted) {
  SocketCanChannel a(interface_name()), b(interface_name());
  // b does not read while a floods: its receive queue (SO_RCVBUF) overflows.
  std::vector<CanFrame> burst(32, CanFrame::make(0x181, {1, 2, 3, 4, 5, 6, 7, 8}));
  for (int k = 0; k < 400; ++k) a.send_batch(burst);
  std::size_t received = 0;
  while (b.receive(0ns)) ++received;
  // The kernel stamps each queued frame with the drops before it: one more frame reports all.
  ASSERT_TRUE(a.send(CanFrame::make(0x182, {})));
  ASSERT_TRUE(b.receive(1s));
  ++received;
  EXPECT_GT(b.rx_dropped(), 0u) << received << " frames received";
  EXPECT_EQ(received + b.rx_dropped(), 400u * 32u + 1u - a.tx_carried_over());
}

TEST(SocketCanChannel, ReceiveTimesOutWithoutTraffic) {
  SocketCanChannel a(interface_name());
  const Nanoseconds t0 = SteadyClock().now();
  EXPECT_FALSE(a.receive(30ms));
  EXPECT_GE(SteadyClock().now() - t0, 30ms);
}

TEST(SocketCanChannel, ErrorFramesAreDeliveredThroughTheErrorFilter) {
  // vcan has no controller to raise bus-off; a frame carrying CAN_ERR_FLAG sent on vcan is
  // delivered like one to sockets whose CAN_RAW_ERR_FILTER accepts its class.
  SocketCanChannel a(interface_name()), b(interface_name());
  CanBusError off;
  off.bus_off = true;
  ASSERT_TRUE(a.send(encode_bus_error(off))) << a.last_error();
  const auto f = b.receive(1s);
  ASSERT_TRUE(f);
  ASSERT_TRUE(f->is_error);
  EXPECT_TRUE(decode_bus_error(*f).bus_off);
}

TEST(SocketCanChannel, UnknownInterfaceIsNamedInTheError) {
  try {
    SocketCanChannel c("nocan7");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nocan7"), std::string::npos) << e.what();
  }
}

TEST(SocketCanChannel, InvalidFrameIsRefusedNotSent) {
  SocketCanChannel a(interface_name()), b(interface_name());
  CanFrame bad;
  bad.dlc = 12;
  EXPECT_FALSE(a.send(bad));
  EXPECT_NE(a.last_error().find("dlc = 12"), std::string::npos);
  EXPECT_FALSE(b.receive(20ms));
}

}  // namespace
}  // namespace anguilla::can
