#pragma once
/// \file
/// Bus time: nanoseconds since the Unix epoch on the system clock (UTC, CLOCK_REALTIME), the
/// clock ROS 2 stamps messages with. builtin_interfaces Time_ is {sec, nanosec} with
/// 0 <= nanosec < 1e9; negative times have sec < 0 and nanosec still non-negative.

#include <chrono>
#include <cstdint>

#include "idl/builtin_interfaces.h"

namespace anguilla::bus {

using TimeMsg = builtin_interfaces::msg::dds_::Time_;

inline std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

inline TimeMsg to_time_msg(std::int64_t ns) {
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {
    rem += 1'000'000'000;
    sec -= 1;
  }
  TimeMsg t;
  t.sec(static_cast<std::int32_t>(sec));
  t.nanosec(static_cast<std::uint32_t>(rem));
  return t;
}

/// Valid only for 0 <= t.nanosec < 1e9 (incoming stamps are checked first, validation.h).
inline std::int64_t to_ns(const TimeMsg& t) {
  return static_cast<std::int64_t>(t.sec()) * 1'000'000'000 +
         static_cast<std::int64_t>(t.nanosec());
}

}  // namespace anguilla::bus
