#include "runtime/clock/clock.h"

#include <cerrno>
#include <ctime>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla {

Nanoseconds SteadyClock::now() const {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return Nanoseconds{static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec};
}

void SteadyClock::sleep_until(Nanoseconds t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t.count() / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t.count() % 1'000'000'000);
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

void SteppedClock::advance(Nanoseconds dt) {
  if (dt.count() < 0)
    throw std::invalid_argument(fmt::format("SteppedClock: negative step {} ns", dt.count()));
  now_ += dt;
}

}  // namespace anguilla
