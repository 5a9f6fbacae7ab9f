#pragma once
/// \file
/// LatestSlot<T>: hands the latest sample from one producer thread (the control loop) to one
/// consumer thread (the bus publisher), dropping older ones. The producer never waits on the
/// consumer's work: both sides only swap a value under a mutex held for a move, never while
/// serialising or writing to DDS.
///
///   slot.put(sample);                    // control loop, every tick
///   if (auto s = slot.take()) write(*s); // publisher thread, at the publish rate

#include <mutex>
#include <optional>
#include <utility>

namespace anguilla::bus {

template <typename T>
class LatestSlot {
 public:
  /// Stores `value`, replacing an untaken one.
  void put(T value) {
    std::lock_guard lock(mutex_);
    value_ = std::move(value);
  }

  /// Stores `value` only if the slot is empty (gives back a taken value that could not be
  /// used without overwriting a newer one).
  void put_if_empty(T value) {
    std::lock_guard lock(mutex_);
    if (!value_) value_ = std::move(value);
  }

  /// The value put since the last take, if any.
  std::optional<T> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(value_, std::nullopt);
  }

 private:
  std::mutex mutex_;
  std::optional<T> value_;
};

}  // namespace anguilla::bus
