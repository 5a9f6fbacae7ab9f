#pragma once
/// \file
/// Time sources shared by the CAN drivers, the simulated joint driver, the control loop and
/// the estimator (runtime/clock depends on nothing, so drivers/can can use it too).
///
/// - SteadyClock: CLOCK_MONOTONIC, for processes talking to a real bus (can0, vcan0).
/// - SteppedClock: time moves only when the owner calls advance(); in-process tests and the
///   embedded demo run master and simulated drives on it, deterministic and faster than real
///   time. Nothing ever blocks waiting on a stepped clock.
///
/// Example (a stepped control loop at 200 Hz):
///   SteppedClock clock;
///   for (int k = 0; k < 200; ++k) { master.cycle(); sim.run_for(5ms); clock.advance(5ms); }

#include <chrono>

namespace anguilla {

/// Time on a Clock [ns] since that clock's epoch.
using Nanoseconds = std::chrono::nanoseconds;

class Clock {
 public:
  virtual ~Clock() = default;
  /// Current time [ns] since the clock's epoch.
  virtual Nanoseconds now() const = 0;
  /// True if time only moves by explicit steps (receivers must then never block).
  virtual bool is_stepped() const = 0;
};

/// CLOCK_MONOTONIC (the clock SocketCanChannel timestamps are expressed in).
class SteadyClock final : public Clock {
 public:
  Nanoseconds now() const override;
  bool is_stepped() const override { return false; }
  /// Sleeps until the absolute monotonic time t (clock_nanosleep, TIMER_ABSTIME).
  static void sleep_until(Nanoseconds t);
};

class SteppedClock final : public Clock {
 public:
  explicit SteppedClock(Nanoseconds start = Nanoseconds{0}) : now_(start) {}
  Nanoseconds now() const override { return now_; }
  bool is_stepped() const override { return true; }
  /// Moves time forward by dt >= 0 (throws std::invalid_argument for negative steps).
  void advance(Nanoseconds dt);

 private:
  Nanoseconds now_;
};

}  // namespace anguilla
