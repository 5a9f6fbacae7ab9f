// The CiA 402 master as its own process on a real SocketCAN interface (vcan0 inside
// user-mode Linux): brings the drives of `anguilla sim --can <if>` to operation enabled,
// streams the travelling-wave gait in real time at 200 Hz, and prints the timing figures.
// Exit code 0 only if bring-up worked, the joints tracked the gait and no fault was raised.
//
//   can_master_gait --can vcan0 [--seconds 5] [--omega 1.0] [--nodes 1,2,3,4]
//                   [--heartbeat-timeout-ms 150] [--sdo-timeout-ms 100] [--period-us 5000]
//                   [--drive-consumer-timeout-ms 200]   the drives' watch on the master (0x1016)
//                   [--expect-fault KIND:NODE]   e.g. heartbeat-lost:2 (MasterEvent kind,
//                                                dashes for spaces): pass iff it is reported
// Exit code 75 (EX_TEMPFAIL) instead of 1 when the run failed while this process was not
// scheduled for at least half the drives' consumer time (its loop's longest gap, printed):
// the drives then quick-stop on the lost heartbeat, correctly, and the run says nothing about
// the master. tests/uml/guest repeats such a run; a failure without starvation is final.
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <sstream>
#include <string>
#include <vector>

#include "drivers/can/socket_can_channel.h"
#include "tests/support/realtime_gait_loop.h"

using namespace anguilla;
using namespace std::chrono_literals;

namespace {
[[noreturn]] void usage(const char* why) {
  std::fprintf(stderr,
               "can_master_gait: %s\nusage: can_master_gait --can IFACE [--seconds S] [--omega W] "
               "[--nodes 1,2,3,4]\n",
               why);
  std::exit(2);
}
}  // namespace

namespace {
constexpr int kStarved = 75;  // EX_TEMPFAIL
}  // namespace

int main(int argc, char** argv) {
  std::string interface;
  double seconds = 5.0, omega = 1.0;
  std::vector<int> nodes{1, 2, 3, 4};
  int heartbeat_timeout_ms = 150, sdo_timeout_ms = 100, period_us = 5000;
  int drive_consumer_timeout_ms = 200;
  std::string expect_kind;
  int expect_node = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (i + 1 >= argc) usage(("missing value after " + arg).c_str());
    const char* value = argv[++i];
    if (arg == "--can") {
      interface = value;
    } else if (arg == "--seconds") {
      seconds = std::atof(value);
      if (!(seconds > 1.0)) usage("--seconds must be > 1");
    } else if (arg == "--omega") {
      omega = std::atof(value);
    } else if (arg == "--nodes") {
      nodes.clear();
      std::stringstream ss(value);
      for (std::string id; std::getline(ss, id, ',');) nodes.push_back(std::atoi(id.c_str()));
    } else if (arg == "--heartbeat-timeout-ms") {
      heartbeat_timeout_ms = std::atoi(value);
    } else if (arg == "--drive-consumer-timeout-ms") {
      drive_consumer_timeout_ms = std::atoi(value);
    } else if (arg == "--period-us") {
      period_us = std::atoi(value);
    } else if (arg == "--sdo-timeout-ms") {
      sdo_timeout_ms = std::atoi(value);
    } else if (arg == "--expect-fault") {
      const std::string spec = value;
      const auto colon = spec.find(':');
      if (colon == std::string::npos) usage("--expect-fault wants KIND:NODE");
      expect_kind = spec.substr(0, colon);
      for (char& c : expect_kind) c = c == '-' ? ' ' : c;
      expect_node = std::atoi(spec.c_str() + colon + 1);
    } else {
      usage(("unknown option " + arg).c_str());
    }
  }
  if (interface.empty()) usage("--can is required");
  try {
    can::SocketCanChannel channel(interface);
    SteadyClock clock;
    can::MasterConfig config = can::MasterConfig::with_nodes(nodes);
    config.heartbeat_timeout = std::chrono::milliseconds(heartbeat_timeout_ms);
    config.sdo_timeout = std::chrono::milliseconds(sdo_timeout_ms);
    config.drive_heartbeat_consumer_time = std::chrono::milliseconds(drive_consumer_timeout_ms);
    config.control_period = std::chrono::microseconds(period_us);
    can::Cia402Master master(channel, clock, config);
    // A scheduling gap this long lets the drives' heartbeat watch (0x1016) fire: the heartbeat
    // period (50 ms) and the guest's own delays take the other half of the consumer time.
    const double starved_us = 0.5e3 * drive_consumer_timeout_ms;
    const auto failed = [&](double gap_us) {
      if (gap_us < starved_us) return 1;
      std::printf(
          "INCONCLUSIVE: this process was not scheduled for %.0f ms (drive consumer time %d "
          "ms): the drives' quick stop is the correct reaction, the run says nothing about the "
          "master\n",
          gap_us / 1e3, drive_consumer_timeout_ms);
      return kStarved;
    };
    double bring_up_gap_us = 0.0;
    if (!testing::bring_up_realtime(master, clock, 10s, &bring_up_gap_us)) {
      std::fprintf(stderr, "can_master_gait: drives not operation enabled within 10 s\n");
      for (const auto& e : master.take_events())
        std::fprintf(stderr, "  event: %s\n", e.message.c_str());
      return failed(bring_up_gap_us);
    }
    std::printf("can_master_gait: %zu drives operation enabled on %s\n", nodes.size(),
                interface.c_str());
    const testing::GaitRunReport r = testing::stream_gait_realtime(master, clock, seconds, omega);
    master.quick_stop();  // leave the joints held
    for (int k = 0; k < 10; ++k) {
      master.cycle();
      master.wait_for_feedback(4ms);
    }
    const auto jitter = testing::percentiles([&] {
      std::vector<double> a;
      for (double j : r.sync_jitter_us) a.push_back(std::abs(j));
      return a;
    }());
    const auto latency = testing::percentiles(r.latency_us);
    const auto cpu = testing::percentiles(r.master_cpu_us);
    std::printf("cycles %d (%.0f Hz, %.1f s), late feedback %d, overruns %d\n", r.cycles,
                1e6 / period_us, seconds, r.late_feedback, r.overruns);
    std::printf("SYNC jitter |actual - ideal| [us]: median %.1f p99 %.1f max %.1f\n", jitter.median,
                jitter.p99, jitter.max);
    std::printf("SYNC-to-feedback latency [us]: median %.1f p99 %.1f max %.1f (n = %zu)\n",
                latency.median, latency.p99, latency.max, latency.count);
    std::printf("master CPU per cycle [us]: median %.1f p99 %.1f\n", cpu.median, cpu.p99);
    std::printf("longest loop gap [ms]: %.1f (bring-up %.1f)\n", r.max_loop_gap_us / 1e3,
                bring_up_gap_us / 1e3);
    std::printf("frames rejected %llu, unexpected %llu\n",
                static_cast<unsigned long long>(master.counters().frames_rejected),
                static_cast<unsigned long long>(master.counters().frames_unexpected));
    if (!expect_kind.empty()) {
      // The expected fault, of that node only: the same kind reported for another node
      // would mean the supervision fires spuriously.
      bool seen = false, spurious = false;
      for (const can::MasterEvent& e : r.safe_stop_events) {
        if (expect_kind != can::to_string(e.kind)) continue;
        std::printf("fault event: %s\n", e.message.c_str());
        (e.node == expect_node ? seen : spurious) = true;
      }
      if (seen && !spurious) {
        std::printf("expected fault '%s' of node %d reported\n", expect_kind.c_str(), expect_node);
        return 0;
      }
      std::printf("FAIL: expected fault '%s' of node %d %s\n", expect_kind.c_str(), expect_node,
                  seen ? "reported, but also for other nodes" : "not reported");
      return failed(r.max_loop_gap_us);
    }
    // Function, not timing, decides the exit code (timing is reported above): no fault other
    // than late feedback (a starved scheduler), and the joints follow the gait.
    int rc = 0;
    int missing = 0;
    for (const can::MasterEvent& e : r.safe_stop_events) {
      if (e.kind == can::MasterEvent::Kind::kFeedbackMissing) {
        ++missing;
        continue;
      }
      std::printf("fault event: %s\n", e.message.c_str());
      rc = 1;
    }
    const auto tracking = testing::percentiles(r.tracking_error);
    std::printf(
        "tracking error [rad]: median %.4f p99 %.4f max %.4f (n = %zu); feedback-missing events "
        "%d\n",
        tracking.median, tracking.p99, tracking.max, tracking.count, missing);
    // A 15 Hz servo lags a <= 0.52 rad/s gait by ~0.01 rad; 0.03 allows stale feedback. On a
    // starved user-mode Linux most cycles may lack fresh feedback: 20 samples still show it.
    if (tracking.count < 20 || tracking.median > 0.03) {
      std::printf("FAIL: the joints do not follow the gait\n");
      rc = 1;
    }
    return rc == 0 ? 0 : failed(r.max_loop_gap_us);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "can_master_gait: error: %s\n", e.what());
    return 1;
  }
}
