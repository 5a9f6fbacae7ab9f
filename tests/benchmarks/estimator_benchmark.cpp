// CPU cost of the state estimator (REEL II, quadratic drag, 200 Hz, the forward wave on the
// SimulatedEel plant with encoder noise; default options, 2 T of history).
// Run: build/bin/estimator_benchmark
//
// BM_Propagate: one propagate() (one RK4 step + the Jacobian + the 6 x 6 covariance step),
//   the history full and pruning.
// BM_LateFix/<latency in ms>: one apply_fix() stamped that far in the past (at a control
//   instant), accepted: rewind, update, re-propagate latency / 5 ms periods. Manual time:
//   only apply_fix() is timed, in thread CPU time (the "Time" column; a loaded machine
//   does not inflate it). Counter replayed_periods.
// BM_LateOutlier: a 100 ms late fix 1 L off, rejected at the gate (no replay).
#include <time.h>

#include <deque>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>

#include "runtime/estimate/state_estimator.h"
#include "tests/support/swim_scenario.h"

namespace anguilla::estimate {
namespace {

// This thread's CPU time [s]: manual timing that a loaded machine does not inflate.
double thread_cpu_seconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

using testing::SwimScenario;
using testing::SwimScenarioOptions;

SwimScenarioOptions noisy() {
  SwimScenarioOptions s;
  s.angle_noise = 1e-3;
  s.velocity_noise = 1e-2;
  return s;
}

struct Swim {
  SwimScenario swim{noisy()};
  StateEstimator est{sim::default_plant_parameters(), EstimatorOptions{}};
  std::deque<std::pair<double, Eigen::Vector3d>> truths;  ///< (t, pose), newest last
  Swim() {
    est.reset(0.0, swim.initial_state());
    for (int k = 0; k < 500; ++k) step();  // 2.5 T: the 2 T history is full
  }
  void step() {
    swim.step();
    est.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
    truths.emplace_back(swim.time(),
                        Eigen::Vector3d(swim.truth().x, swim.truth().y, swim.truth().theta));
    if (truths.size() > 400) truths.pop_front();
  }
  /// (t, truth) `periods` control periods ago.
  const std::pair<double, Eigen::Vector3d>& truth_back(int periods) const {
    return truths[truths.size() - 1 - periods];
  }
};

void BM_Propagate(benchmark::State& state) {
  SwimScenario swim(noisy());
  StateEstimator est(sim::default_plant_parameters(), EstimatorOptions{});
  est.reset(0.0, swim.initial_state());
  // Measurements precomputed for one gait period, replayed with time running on (the wave is
  // periodic), so only propagate() is in the loop.
  const int n = swim.steps_for(1.0);
  std::vector<Eigen::VectorXd> r(n), u(n);
  for (int k = 0; k < n; ++k) {
    swim.step();
    r[k] = swim.measured_angles();
    u[k] = swim.measured_velocities();
  }
  long k = 0;
  for (auto _ : state) {
    ++k;
    est.propagate(k * 0.005, r[k % n], u[k % n]);
    benchmark::ClobberMemory();
  }
  if (est.diverged()) state.SkipWithError("estimator diverged");
}
BENCHMARK(BM_Propagate)->Unit(benchmark::kMicrosecond);

void BM_LateFix(benchmark::State& state) {
  const int periods_late = static_cast<int>(state.range(0)) / 5;
  Swim w;
  std::uint64_t applied = 0;
  for (auto _ : state) {
    w.step();
    const auto& [stamp, pose] = w.truth_back(periods_late);
    const double t0 = thread_cpu_seconds();
    const FixOutcome outcome = w.est.apply_fix(stamp, pose);
    state.SetIterationTime(thread_cpu_seconds() - t0);
    applied += outcome == FixOutcome::kApplied;
  }
  state.counters["replayed_periods"] = periods_late;
  state.counters["applied_fraction"] =
      static_cast<double>(applied) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LateFix)
    ->Arg(0)
    ->Arg(100)
    ->Arg(500)
    ->Arg(1900)
    ->UseManualTime()
    ->Unit(benchmark::kMicrosecond);

void BM_LateOutlier(benchmark::State& state) {
  Swim w;
  std::uint64_t rejected = 0;
  for (auto _ : state) {
    w.step();
    // An on-time good fix (untimed) keeps the covariance at its with-fixes size.
    w.est.apply_fix(w.truth_back(0).first, w.truth_back(0).second);
    const auto& [stamp, truth] = w.truth_back(20);
    const Eigen::Vector3d pose = truth + Eigen::Vector3d(1.0, 0.0, 0.0);
    const double t0 = thread_cpu_seconds();
    const FixOutcome outcome = w.est.apply_fix(stamp, pose);
    state.SetIterationTime(thread_cpu_seconds() - t0);
    rejected += outcome == FixOutcome::kOutlier;
  }
  state.counters["rejected_fraction"] =
      static_cast<double>(rejected) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_LateOutlier)->UseManualTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace anguilla::estimate

BENCHMARK_MAIN();
