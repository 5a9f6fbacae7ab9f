#pragma once
/// \file
/// LatestSlot<T>: the one mailbox of the project. It hands the latest sample from a producer
/// thread (the control loop) to a consumer thread (StatePublisher's publisher thread),
/// dropping older ones. The producer never waits on the consumer's work: both sides only swap
/// a value under a mutex held for a move, never while serialising or writing to DDS, and a
/// displaced sample is freed after the lock is released (its buffers' free() never runs under
/// it). Waking the consumer is the caller's business (StatePublisher uses a condition
/// variable next to its slots).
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
  /// Stores `value`, replacing an untaken one (freed on return, outside the lock).
  void put(T value) {
    std::lock_guard lock(mutex_);
    if (value_) {
      std::swap(*value_, value);  // `value` now holds the displaced sample, and a parameter
    } else {                      // is destroyed after the function's locals: the lock
      value_.emplace(std::move(value));
    }
  }

  /// Stores `value` only if the slot is empty (gives back a taken value that could not be
  /// used without overwriting a newer one).
  void put_if_empty(T value) {
    std::lock_guard lock(mutex_);
    if (!value_) value_ = std::move(value);
  }

  /// Whether a value waits to be taken.
  bool has_value() const {
    std::lock_guard lock(mutex_);
    return value_.has_value();
  }

  /// The value put since the last take, if any.
  std::optional<T> take() {
    std::lock_guard lock(mutex_);
    return std::exchange(value_, std::nullopt);
  }

 private:
  mutable std::mutex mutex_;
  std::optional<T> value_;
};

}  // namespace anguilla::bus
