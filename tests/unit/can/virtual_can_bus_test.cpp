#include "drivers/can/virtual_can_bus.h"

#include <chrono>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace anguilla::can {
namespace {

using namespace std::chrono_literals;

TEST(VirtualCanBus, EveryOtherEndpointSeesAFrameButNotTheSender) {
  SteppedClock clock(1s);
  VirtualCanBus bus(clock);
  auto a = bus.open("a"), b = bus.open("b"), c = bus.open("c");
  ASSERT_TRUE(a->send(CanFrame::make(0x123, {1, 2})));
  const auto fb = b->receive(0ns);
  const auto fc = c->receive(0ns);
  ASSERT_TRUE(fb && fc);
  EXPECT_EQ(*fb, CanFrame::make(0x123, {1, 2}));
  EXPECT_EQ(fb->timestamp, 1s);
  EXPECT_FALSE(a->receive(0ns));
  EXPECT_FALSE(b->receive(0ns));
  EXPECT_EQ(bus.frames_sent(), 1u);
}

TEST(VirtualCanBus, FramesArriveInSendOrder) {
  SteppedClock clock;
  VirtualCanBus bus(clock);
  auto a = bus.open("a"), b = bus.open("b");
  for (std::uint8_t i = 0; i < 10; ++i) a->send(CanFrame::make(0x100 + i, {i}));
  for (std::uint8_t i = 0; i < 10; ++i) EXPECT_EQ(b->receive(0ns)->data[0], i);
}

TEST(VirtualCanBus, FiltersSelectButErrorFramesAlwaysPass) {
  SteppedClock clock;
  VirtualCanBus bus(clock);
  auto a = bus.open("a"), b = bus.open("b");
  b->set_filters({{0x180, 0x780}});
  a->send(CanFrame::make(0x080, {}));
  a->send(CanFrame::make(0x183, {1}));
  CanBusError passive;
  passive.error_passive = true;
  bus.inject_error("b", passive);
  const auto f1 = b->receive(0ns);
  ASSERT_TRUE(f1);
  EXPECT_EQ(f1->id, 0x183u);
  const auto f2 = b->receive(0ns);
  ASSERT_TRUE(f2);
  EXPECT_TRUE(f2->is_error);
  EXPECT_TRUE(decode_bus_error(*f2).error_passive);
  EXPECT_FALSE(a->receive(0ns));  // injected into b only
  EXPECT_THROW(bus.inject_error("nobody", passive), std::invalid_argument);
}

TEST(VirtualCanBus, LossAndDelay) {
  SteppedClock clock;
  VirtualCanBus bus(clock, {1.0, 0ns, 7});
  auto a = bus.open("a"), b = bus.open("b");
  EXPECT_TRUE(a->send(CanFrame::make(0x1, {})));  // the sender cannot tell
  EXPECT_FALSE(b->receive(0ns));
  EXPECT_EQ(bus.frames_lost(), 1u);
  bus.set_loss_probability(0.0);
  bus.set_delay(3ms);
  a->send(CanFrame::make(0x2, {}));
  clock.advance(2ms);
  EXPECT_FALSE(b->receive(0ns));
  clock.advance(1ms);
  const auto f = b->receive(0ns);
  ASSERT_TRUE(f);
  EXPECT_EQ(f->timestamp, 3ms);
  EXPECT_THROW(bus.set_loss_probability(1.5), std::invalid_argument);
  EXPECT_THROW(bus.set_delay(-1ms), std::invalid_argument);
}

TEST(VirtualCanBus, PartialLossIsSeededAndRepeatable) {
  auto run = [] {
    SteppedClock clock;
    VirtualCanBus bus(clock, {0.3, 0ns, 42});
    auto a = bus.open("a"), b = bus.open("b");
    std::uint64_t received = 0;
    for (int i = 0; i < 1000; ++i) {
      a->send(CanFrame::make(0x10, {}));
      received += b->receive(0ns).has_value();
    }
    return received;
  };
  const auto n = run();
  EXPECT_EQ(n, run());
  EXPECT_GT(n, 600u);
  EXPECT_LT(n, 800u);
}

TEST(VirtualCanBus, InvalidFramesAreRefused) {
  SteppedClock clock;
  VirtualCanBus bus(clock);
  auto a = bus.open("a"), b = bus.open("b");
  CanFrame f;
  f.id = 0x900;
  EXPECT_FALSE(a->send(f));
  EXPECT_NE(a->last_error().find("0x900"), std::string::npos);
  EXPECT_FALSE(b->receive(0ns));
}

TEST(VirtualCanBus, SteadyClockReceiveWaitsForAnotherThread) {
  SteadyClock clock;
  VirtualCanBus bus(clock);
  auto a = bus.open("a"), b = bus.open("b");
  std::thread sender([&] {
    std::this_thread::sleep_for(20ms);
    a->send(CanFrame::make(0x55, {5}));
  });
  const auto f = b->receive(60s);  // the sender's 20 ms make it wait; 60 s bound a loaded host
  sender.join();
  ASSERT_TRUE(f);
  EXPECT_EQ(f->data[0], 5);
  EXPECT_FALSE(b->receive(1ms));  // and a timeout returns nothing
}

TEST(VirtualCanBus, EndpointsMayOutliveTheBusObject) {
  SteppedClock clock;
  std::unique_ptr<CanChannel> a, b;
  {
    VirtualCanBus bus(clock);
    a = bus.open("a");
    b = bus.open("b");
  }
  a->send(CanFrame::make(0x1, {}));
  EXPECT_TRUE(b->receive(0ns));
}

}  // namespace
}  // namespace anguilla::can
