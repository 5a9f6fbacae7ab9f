#include "runtime/bus/latest_slot.h"

#include <atomic>
#include <chrono>
#include <memory>
#include <thread>
#include <utility>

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

// A displaced sample is freed after the slot's lock is released: its destructor (a large
// sample's free()) never holds up the other side. The destructor asks another thread to read
// the slot and waits for it: under the lock that thread could not finish.
TEST(LatestSlot, FreesADisplacedValueOutsideTheLock) {
  struct Probe;
  LatestSlot<Probe>* slot_of_probes = nullptr;
  std::atomic<int> freed_outside{0}, freed_inside{0};
  // Like a sample with a buffer: assigning over one frees what it held, right there.
  struct Probe {
    LatestSlot<Probe>** slot = nullptr;
    std::atomic<int>* outside = nullptr;
    std::atomic<int>* inside = nullptr;
    Probe() = default;
    Probe(LatestSlot<Probe>** s, std::atomic<int>* o, std::atomic<int>* i)
        : slot(s), outside(o), inside(i) {}
    Probe(Probe&& other) noexcept { take(other); }
    Probe& operator=(Probe&& other) noexcept {
      free();
      take(other);
      return *this;
    }
    ~Probe() { free(); }
    void take(Probe& other) {
      slot = std::exchange(other.slot, nullptr);
      outside = other.outside;
      inside = other.inside;
    }
    void free() {
      if (slot == nullptr || *slot == nullptr) return;
      // Detached: under the lock (the bug) the reader finishes only once put() returns.
      auto read = std::make_shared<std::atomic<bool>>(false);
      std::thread([read, s = *slot] {
        (void)s->has_value();
        *read = true;
      }).detach();
      // Bounded generously: without the bug the reader ends at once, however loaded the host.
      const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
      while (!*read && std::chrono::steady_clock::now() < deadline) std::this_thread::yield();
      (*read ? *outside : *inside) += 1;
      slot = nullptr;
    }
  };
  LatestSlot<Probe> slot;
  slot_of_probes = &slot;
  slot.put(Probe(&slot_of_probes, &freed_outside, &freed_inside));
  slot.put(Probe(&slot_of_probes, &freed_outside, &freed_inside));  // displaces the first
  EXPECT_EQ(freed_inside.load(), 0);
  EXPECT_EQ(freed_outside.load(), 1);
  slot_of_probes = nullptr;  // the one left in the slot is freed without probing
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
