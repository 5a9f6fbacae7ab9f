#include "runtime/clock/ring_buffer.h"

#include <algorithm>
#include <deque>
#include <random>
#include <string>

#include <gtest/gtest.h>

namespace anguilla {
namespace {

// Against std::deque, the independent reference: a random mix of pushes, pops, sorted
// inserts and clears, checked element by element after every operation (wrap-around and
// growth while wrapped included).
TEST(RingBuffer, BehavesLikeADeque) {
  std::mt19937 rng(7);
  RingBuffer<std::string> ring;
  std::deque<std::string> ref;
  for (int op = 0; op < 20000; ++op) {
    const int what = static_cast<int>(rng() % 100);
    const std::string v = std::to_string(rng() % 1000);
    if (what < 45) {
      ring.push_back(v);
      ref.push_back(v);
    } else if (what < 85) {
      if (!ref.empty()) {
        ring.pop_front();
        ref.pop_front();
      }
    } else if (what < 99) {
      const std::size_t at = ref.empty() ? 0 : rng() % (ref.size() + 1);
      const auto it = ring.insert(ring.begin() + static_cast<std::ptrdiff_t>(at), v);
      ref.insert(ref.begin() + static_cast<std::ptrdiff_t>(at), v);
      ASSERT_EQ(*it, v);
    } else {
      ring.clear();
      ref.clear();
    }
    ASSERT_EQ(ring.size(), ref.size());
    for (std::size_t i = 0; i < ref.size(); ++i) ASSERT_EQ(ring[i], ref[i]) << op << " " << i;
    if (!ref.empty()) {
      ASSERT_EQ(ring.front(), ref.front());
      ASSERT_EQ(ring.back(), ref.back());
    }
  }
}

TEST(RingBuffer, IteratorsSearchLikeAnyRandomAccessRange) {
  RingBuffer<int> ring;
  for (int k = 0; k < 10; ++k) ring.push_back(k);
  for (int k = 0; k < 7; ++k) ring.pop_front();
  for (int k = 10; k < 30; ++k) ring.push_back(k);  // wraps, then grows
  const RingBuffer<int>& c = ring;
  EXPECT_EQ(*std::lower_bound(c.begin(), c.end(), 15), 15);
  EXPECT_EQ(std::upper_bound(c.begin(), c.end(), 29), c.end());
  EXPECT_EQ(c.end() - c.begin(), 23);
  EXPECT_EQ(c.begin()[3], 10);
}

TEST(RingBuffer, ABoundedQueueStopsGrowing) {
  RingBuffer<int> ring;
  for (int k = 0; k < 5; ++k) ring.push_back(k);
  const std::size_t capacity = ring.capacity();
  for (int k = 0; k < 100000; ++k) {
    ring.push_back(k);
    ring.pop_front();
  }
  EXPECT_EQ(ring.capacity(), capacity);
  EXPECT_EQ(ring.size(), 5u);
  EXPECT_THROW(RingBuffer<int>().pop_front(), std::logic_error);
}

TEST(RingBuffer, ReserveKeepsTheContentsAndStopsGrowth) {
  RingBuffer<int> ring;
  for (int k = 0; k < 16; ++k) ring.push_back(k);
  for (int k = 0; k < 10; ++k) ring.pop_front();
  for (int k = 16; k < 24; ++k) ring.push_back(k);  // wrapped: 10..23
  ring.reserve(1000);
  EXPECT_GE(ring.capacity(), 1000u);
  ASSERT_EQ(ring.size(), 14u);
  for (std::size_t i = 0; i < ring.size(); ++i) EXPECT_EQ(ring[i], static_cast<int>(10 + i));
  const std::size_t capacity = ring.capacity();
  for (int k = 0; k < 900; ++k) ring.push_back(k);
  EXPECT_EQ(ring.capacity(), capacity);
  ring.reserve(10);  // never shrinks
  EXPECT_EQ(ring.capacity(), capacity);
}

}  // namespace
}  // namespace anguilla
