#pragma once
/// \file
/// A real-time 200 Hz master loop streaming the reference gait, with the timing figures the
/// benchmarks and the user-mode-Linux stage report. Shared by tests/benchmarks and
/// tests/uml/can_master_gait.cpp (one place for the loop and the statistics).
///
/// Per cycle k with ideal SYNC time t_k = t_0 + k T:
///   sleep until t_k; set the gait setpoints; master.cycle() (RPDOs + SYNC);
///   wait (at most 0.8 T) for every drive's TPDO1 answering that SYNC.
/// Figures: SYNC jitter = (time the SYNC was handed to the channel) - t_k; SYNC-to-feedback
/// latency = (reception timestamp of the last TPDO1 answering it) - (SYNC send time); master
/// CPU per cycle = thread CPU time of cycle() plus the wait (CLOCK_THREAD_CPUTIME_ID); the
/// longest loop gap = the longest time between two consecutive wake-ups of the loop (a
/// scheduler that did not run the process: under a starved user-mode Linux, seconds).

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

#include "drivers/can/cia402_master.h"
#include "runtime/clock/clock.h"
#include "tests/support/gait_reference.h"

namespace anguilla::testing {

struct Percentiles {
  double median = 0.0, p99 = 0.0, max = 0.0;
  std::size_t count = 0;
};

inline Percentiles percentiles(std::vector<double> v) {
  Percentiles p;
  p.count = v.size();
  if (v.empty()) return p;
  std::sort(v.begin(), v.end());
  p.median = v[v.size() / 2];
  p.p99 = v[std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(0.99 * v.size())) - 1)];
  p.max = v.back();
  return p;
}

struct GaitRunReport {
  std::vector<double> sync_jitter_us;  ///< signed, per cycle
  std::vector<double> latency_us;      ///< cycles where every drive answered in time
  std::vector<double> master_cpu_us;   ///< per cycle
  double worst_tracking_error = 0.0;   ///< |feedback - gait(t - T)| after the first second [rad]
  std::vector<double> tracking_error;  ///< per cycle with fresh feedback, worst joint [rad]
  int cycles = 0;
  int late_feedback = 0;         ///< cycles without every TPDO1 within 0.8 T
  int overruns = 0;              ///< cycles skipped because the loop woke too late
  double max_loop_gap_us = 0.0;  ///< longest time between two consecutive wake-ups
  std::vector<can::MasterEvent> safe_stop_events;  ///< every event requiring a safe stop
};

inline double thread_cpu_us() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e6 + ts.tv_nsec * 1e-3;
}

/// Tracks the longest time between two calls of wake() [us].
class LoopGap {
 public:
  explicit LoopGap(const SteadyClock& clock) : clock_(clock), last_(clock.now()) {}
  void wake() {
    const can::Nanoseconds now = clock_.now();
    max_us_ = std::max(max_us_, std::chrono::duration<double, std::micro>(now - last_).count());
    last_ = now;
  }
  double max_us() const { return max_us_; }

 private:
  const SteadyClock& clock_;
  can::Nanoseconds last_;
  double max_us_ = 0.0;
};

/// Brings the drives up in real time (start + enable); false after `timeout`. `max_gap_us`
/// (optional) receives the longest gap between two wake-ups of the loop.
inline bool bring_up_realtime(can::Cia402Master& master, const SteadyClock& clock,
                              can::Nanoseconds timeout, double* max_gap_us = nullptr) {
  const can::Nanoseconds period = master.config().control_period;
  master.start();
  master.enable();
  LoopGap gap(clock);
  const can::Nanoseconds end = clock.now() + timeout;
  for (can::Nanoseconds next = clock.now(); clock.now() < end; next += period) {
    SteadyClock::sleep_until(next);
    gap.wake();
    if (max_gap_us) *max_gap_us = gap.max_us();
    master.cycle();
    master.wait_for_feedback(period * 8 / 10);
    if (master.all_operation_enabled()) return true;
  }
  return false;
}

/// Streams the travelling wave (angular frequency omega [rad/s]) for `seconds`.
inline GaitRunReport stream_gait_realtime(can::Cia402Master& master, const SteadyClock& clock,
                                          double seconds, double omega = 1.0) {
  GaitRunReport r;
  const can::Nanoseconds period = master.config().control_period;
  const double T = std::chrono::duration<double>(period).count();
  const int cycles = static_cast<int>(seconds / T);
  // Slew onto the gait's start from wherever the joints are (the master limits the speed).
  const can::Nanoseconds t0 = clock.now() + period;
  LoopGap gap(clock);
  for (int k = 0; k < cycles; ++k) {
    // A wake-up later than a whole period skips the SYNCs that are past (an overrun).
    const int due = static_cast<int>((clock.now() - t0) / period);
    if (due > k) {
      r.overruns += due - k;
      k = due;
      if (k >= cycles) break;
    }
    const can::Nanoseconds ideal = t0 + k * period;
    SteadyClock::sleep_until(ideal);
    gap.wake();
    r.max_loop_gap_us = gap.max_us();
    const double cpu0 = thread_cpu_us();
    const double t = k * T;
    master.set_target_positions(travelling_wave_joint_angles(t, omega));
    master.cycle();
    r.sync_jitter_us.push_back(
        std::chrono::duration<double, std::micro>(master.last_sync_time() - ideal).count());
    if (master.wait_for_feedback(period * 8 / 10)) {
      if (const auto latency = master.last_feedback_latency())
        r.latency_us.push_back(std::chrono::duration<double, std::micro>(*latency).count());
    } else {
      ++r.late_feedback;
    }
    r.master_cpu_us.push_back(thread_cpu_us() - cpu0);
    for (const can::MasterEvent& e : master.take_events())
      if (e.requires_safe_stop()) r.safe_stop_events.push_back(e);
    if (t >= 1.0 && master.last_feedback_latency()) {
      const auto lagged = travelling_wave_joint_angles(t - T, omega);
      double worst = 0.0;
      for (std::size_t j = 0; j < master.joint_count(); ++j)
        worst = std::max(worst, std::abs(master.joint(j).position - lagged[j]));
      r.tracking_error.push_back(worst);
      r.worst_tracking_error = std::max(r.worst_tracking_error, worst);
    }
    ++r.cycles;
  }
  return r;
}

}  // namespace anguilla::testing
