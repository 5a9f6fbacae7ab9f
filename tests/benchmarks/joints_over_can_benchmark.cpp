// Master and four simulated drives over the in-process VirtualCanBus at a 200 Hz SYNC.
//
// BM_ControlCycleStepped: CPU cost of one 5 ms control period, stepped clock, single thread:
//   master.cycle() + five 1 ms servo/physics steps of the simulated driver (counter
//   master_us: the master's share).
// BM_RealTime200Hz: master in the benchmark thread on a SteadyClock, the simulated driver in
//   its own thread (run_realtime), 3 s of the travelling-wave gait. Counters: SYNC-to-feedback
//   latency and |SYNC jitter| (median, p99) in microseconds, master CPU per cycle.
#include <atomic>
#include <chrono>
#include <thread>

#include <benchmark/benchmark.h>

#include "drivers/sim/in_process_joints.h"
#include "tests/support/realtime_gait_loop.h"

namespace anguilla {
namespace {

using namespace std::chrono_literals;

// Arg: servo periods per body step (1: the body integrated every 1 ms servo step; 5: every
// 5 ms, the robot file's sim.physics_period_s).
void BM_ControlCycleStepped(benchmark::State& state) {
  sim::InProcessJointsConfig config;
  config.sim.servo_steps_per_body_step = static_cast<int>(state.range(0));
  sim::InProcessJoints joints(config);
  if (!joints.bring_up()) {
    state.SkipWithError("bring-up failed");
    return;
  }
  double t = 0.0, master_ns = 0.0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    joints.master.set_target_positions(testing::travelling_wave_joint_angles(t));
    const auto t0 = std::chrono::steady_clock::now();
    joints.master.cycle();
    const auto t1 = std::chrono::steady_clock::now();
    joints.sim.run_for(joints.clock, 5ms);
    master_ns += std::chrono::duration<double, std::nano>(t1 - t0).count();
    benchmark::DoNotOptimize(joints.master.joint(0).position);
    t += 0.005;
    ++cycles;
  }
  state.counters["master_us"] = master_ns / cycles * 1e-3;
  if (!joints.master.all_operation_enabled()) state.SkipWithError("drives left operation enabled");
}
BENCHMARK(BM_ControlCycleStepped)->Arg(1)->Arg(5)->Unit(benchmark::kMicrosecond);

void BM_RealTime200Hz(benchmark::State& state) {
  for (auto _ : state) {
    SteadyClock clock;
    can::VirtualCanBus bus(clock);
    auto master_channel = bus.open("master");
    auto sim_channel = bus.open("sim");
    sim::SimulatedJointDriver sim(*sim_channel, clock, sim::SimulatedJointDriverConfig{});
    can::Cia402Master master(*master_channel, clock, can::MasterConfig::with_nodes({1, 2, 3, 4}));
    sim.power_on();
    std::atomic<bool> stop{false};
    std::thread drives([&] { sim.run_realtime(stop); });
    const bool up = testing::bring_up_realtime(master, clock, 5s);
    testing::GaitRunReport r;
    if (up) r = testing::stream_gait_realtime(master, clock, 3.0);
    stop.store(true);
    drives.join();
    if (!up) {
      state.SkipWithError("bring-up failed");
      return;
    }
    std::vector<double> jitter;
    for (double j : r.sync_jitter_us) jitter.push_back(std::abs(j));
    const auto l = testing::percentiles(r.latency_us);
    const auto j = testing::percentiles(jitter);
    const auto c = testing::percentiles(r.master_cpu_us);
    state.counters["latency_med_us"] = l.median;
    state.counters["latency_p99_us"] = l.p99;
    state.counters["jitter_med_us"] = j.median;
    state.counters["jitter_p99_us"] = j.p99;
    state.counters["master_cpu_med_us"] = c.median;
    state.counters["master_cpu_p99_us"] = c.p99;
    state.counters["late_feedback"] = r.late_feedback;
    state.counters["overruns"] = r.overruns;
    state.counters["tracking_max_rad"] = r.worst_tracking_error;
  }
}
BENCHMARK(BM_RealTime200Hz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace anguilla

BENCHMARK_MAIN();
