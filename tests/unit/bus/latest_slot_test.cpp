#include "runtime/bus/latest_slot.h"

#include <atomic>
#include <thread>

#include <gtest/gtest.h>

namespace anguilla::bus {
namespace {

TEST(LatestSlot, KeepsOnlyTheLatestAndTakesOnce) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.take());
  slot.put(1);
  slot.put(2);
  EXPECT_EQ(slot.take(), 2);
  EXPECT_FALSE(slot.take());
}

TEST(LatestSlot, PutIfEmptyNeverOverwritesANewerValue) {
  LatestSlot<int> slot;
  slot.put(5);
  slot.put_if_empty(4);
  EXPECT_EQ(slot.take(), 5);
  slot.put_if_empty(4);
  EXPECT_EQ(slot.take(), 4);
}

TEST(LatestSlot, ConsumerSeesIncreasingValuesFromAConcurrentProducer) {
  LatestSlot<int> slot;
  constexpr int kCount = 200000;
  std::thread producer([&] {
    for (int i = 1; i <= kCount; ++i) slot.put(i);
  });
  int last = 0;
  while (last < kCount) {
    if (auto v = slot.take()) {
      ASSERT_GT(*v, last);
      last = *v;
    }
  }
  producer.join();
  EXPECT_EQ(last, kCount);
}

}  // namespace
}  // namespace anguilla::bus
