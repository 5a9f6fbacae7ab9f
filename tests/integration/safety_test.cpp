// The safety supervisor end to end (executor, CiA 402 master and simulated drives in-process,
// stepped, `anguilla run --sim --fast` without DDS): every fault kind of the simulated driver
// injected mid-step, the time from the fault to the quick stop measured against its detection
// bound, nothing left moving, no step taken until the operator's explicit recovery, recovery
// failing while the cause persists and working once it is gone; the degradations.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drivers/sim/fault_injection.h"
#include "runtime/app/run_session.h"
#include "runtime/app/step_syntax.h"
#include "runtime/config/robot_config.h"
#include "tests/support/sim_session.h"

namespace anguilla {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
using control::SafetyState;

constexpr double kControlPeriod = 0.005;  // REEL II: 200 Hz
constexpr double kInjectAt = 4.0;         // [s] run time, mid-period of a forward step

std::vector<json> read_log(const std::string& path) { return testing::read_run_log(path); }
std::vector<json> of(const std::vector<json>& events, const std::string& kind) {
  return testing::events_of(events, kind);
}
std::string joined(const control::SafetyStatus& s) {
  std::string out;
  for (const auto& r : s.reasons) out += (out.empty() ? "" : " | ") + r;
  return out;
}

class Safety : public testing::SimSessionTest {};

// Runs cycles until `done` or `seconds` of run time passed.
template <typename Done>
bool run_until(control::Executor& x, double seconds, Done done) {
  const double until = x.now() + seconds;
  while (x.now() < until) {
    if (done()) return true;
    x.wait_for(kControlPeriod);
  }
  return done();
}

double max_joint_speed(control::Executor& x) {
  double v = 0.0;
  x.joints().with_simulator([&](sim::SimulatedJointDriver& sim) {
    for (std::size_t k = 0; k < sim.joint_count(); ++k)
      v = std::max(v, std::abs(sim.drive(k).velocity()));
  });
  return v;
}

struct FaultCase {
  std::string kind;
  /// Bound on fault -> quick stop [s]: the detection time of the kind plus one control period;
  /// < 0: measured from the detection instead (the following error exceeding its limit).
  double bound;
  std::string reason;  ///< a word of the stop reason
  bool persists;       ///< the cause blocks re-enabling until cleared (recovery must fail)
};

// Detection times (REEL II's file): an EMCY arrives with the next cycle's frames; a drive that
// leaves the bus is silent for control.feedback_timeout_s = 0.05 s; a lost heartbeat is
// noticed can.heartbeat_timeout_s = 0.15 s after the last one, which came at most one
// heartbeat period 0.05 s before the injection; a stuck joint is noticed when the following
// error |commanded - actual| exceeds can.following_error_limit_rad = 0.3 rad, which depends on
// where the gait goes next: that one is timed from the cycle the master's feedback first shows
// the excess. (A stuck joint can be enabled again: it does not block a recovery.)
const std::vector<FaultCase> kStoppingFaults = {
    {"fault", kControlPeriod, "EMCY 0x2310", false},
    {"emcy", kControlPeriod, "EMCY 0x4310", false},
    {"bus-off", 0.05 + 2 * kControlPeriod, "silent", true},
    {"drop-heartbeat", 0.15 + 2 * kControlPeriod, "heartbeat lost", true},
    {"stuck", -1.0, "following error", false},
};

void clear_cause(sim::SimulatedJointDriver& sim, std::size_t joint, const std::string& kind) {
  sim::SimulatedDrive& d = sim.drive(joint);
  if (kind == "bus-off") d.set_bus_off(false);
  if (kind == "drop-heartbeat") d.set_heartbeat_dropped(false);
  if (kind == "stuck") d.set_stuck(false);
}

TEST_F(Safety, EveryFaultKindStopsEveryDriveInTimeAndOnlyAnExplicitRecoveryResumes) {
  for (const FaultCase& fc : kStoppingFaults) {
    SCOPED_TRACE("fault kind " + fc.kind);
    app::RunSessionOptions o = options(fc.kind + ".jsonl");
    const std::size_t joint = 1;  // joint 2
    double t_inject = 0.0;
    std::optional<double> t_detect;
    {
      app::RunSession session(o);
      control::Executor& x = session.executor();
      EXPECT_EQ(x.status().safety.state, SafetyState::kOk);
      const auto id = x.start_step(app::parse_step("forward:3.0"));
      // The stepped clock to the cycle (wait_for), not wall-time slices: the same phase of
      // the gait and of the heartbeats on every host.
      x.wait_for(kInjectAt - x.now());
      ASSERT_FALSE(x.result(id).has_value());
      t_inject = x.now();
      ASSERT_TRUE(x.joints().with_simulator(
          [&](sim::SimulatedJointDriver& sim) { sim::apply_fault(sim, joint, fc.kind); }));
      std::optional<control::StepResult> result;
      // Cycle by cycle: when the master's feedback first shows the following error over its
      // limit (the detection of a stuck joint).
      const double limit = session.config().can.following_error_limit_rad;
      ASSERT_TRUE(run_until(x, 6.0, [&] {
        const can::JointFeedback& f = x.joints().master().joint(joint);
        if (!t_detect && std::abs(f.commanded_position - f.position) > limit) t_detect = x.now();
        return (result = x.result(id)).has_value();
      }));
      EXPECT_EQ(result->outcome, control::StepOutcome::kFailed) << result->reason;

      // STOPPED, with the reason.
      const control::SafetyStatus st = x.status().safety;
      EXPECT_EQ(st.state, SafetyState::kStopped);
      EXPECT_NE(joined(st).find(fc.reason), std::string::npos) << joined(st);
      EXPECT_EQ(st.stops, 1u);
      // Nothing left moving: every joint at rest within 0.5 s of the stop.
      x.wait_for(0.5);
      EXPECT_LT(max_joint_speed(x), 1e-3);
      // No step until an explicit recovery; time alone does not recover.
      x.wait_for(2.0);
      EXPECT_EQ(x.status().safety.state, SafetyState::kStopped);
      EXPECT_THROW(x.start_step(app::parse_step("forward:1.0")), std::runtime_error);

      if (fc.persists) {
        // The cause is still there: recovery fails, saying why, and nothing moves.
        x.recover("test, cause still present");
        x.wait_for(0.1);
        EXPECT_TRUE(x.status().safety.recovering);
        ASSERT_TRUE(run_until(x, 7.0, [&] { return !x.status().safety.recovering; }));
        const control::SafetyStatus failed = x.status().safety;
        EXPECT_EQ(failed.state, SafetyState::kStopped);
        EXPECT_NE(joined(failed).find("recovery failed"), std::string::npos) << joined(failed);
        EXPECT_EQ(failed.recoveries, 0u);
        EXPECT_LT(max_joint_speed(x), 1e-3);
      }
      x.joints().with_simulator(
          [&](sim::SimulatedJointDriver& sim) { clear_cause(sim, joint, fc.kind); });
      x.wait_for(0.5);
      x.recover("test");
      ASSERT_TRUE(run_until(x, 6.0, [&] {
        return x.status().safety.state != SafetyState::kStopped;
      })) << joined(x.status().safety);
      EXPECT_EQ(x.status().safety.recoveries, 1u);
      EXPECT_EQ(x.status().state, control::ExecutorState::kIdle);
      x.joints().with_simulator([&](sim::SimulatedJointDriver& sim) {
        for (std::size_t k = 0; k < sim.joint_count(); ++k)
          EXPECT_EQ(sim.drive(k).power_state(), can::cia402::PowerState::kOperationEnabled)
              << "joint " << k + 1;
      });
      // And it swims again.
      const auto again = x.start_step(app::parse_step("forward:1.0"));
      std::optional<control::StepResult> r2;
      ASSERT_TRUE(run_until(x, 30.0, [&] { return (r2 = x.result(again)).has_value(); }));
      EXPECT_EQ(r2->outcome, control::StepOutcome::kSucceeded) << r2->reason;
    }
    const std::vector<json> events = read_log(o.log_path);
    const auto faults = of(events, "fault");
    ASSERT_GE(faults.size(), 1u);
    const double t_fault = faults[0]["t"];
    std::printf("%-15s injected at %.3f s, quick stop at %.3f s (%.1f ms; bound %.1f ms)\n",
                fc.kind.c_str(), t_inject, t_fault, 1e3 * (t_fault - t_inject), 1e3 * fc.bound);
    EXPECT_GE(t_fault, t_inject);
    if (fc.bound >= 0) {
      EXPECT_LE(t_fault - t_inject, fc.bound + 1e-9);
    } else {
      ASSERT_TRUE(t_detect) << "the following error never exceeded its limit";
      std::printf("%-15s following error over the limit at %.3f s\n", "", *t_detect);
      EXPECT_GE(t_fault, *t_detect - kControlPeriod - 1e-9);
      EXPECT_LE(t_fault - *t_detect, kControlPeriod + 1e-9);
    }
    // The run log holds the safety story: OK, STOPPED (, STOPPED with the failed recovery), OK.
    std::vector<std::string> story;
    for (const json& e : of(events, "safety")) story.push_back(e["state"]);
    ASSERT_GE(story.size(), 3u);
    EXPECT_EQ(story.front(), "OK");
    EXPECT_EQ(story[1], "STOPPED");
    EXPECT_EQ(story.back(), "OK");
  }
}

TEST_F(Safety, FaultsThatNeedNoStopDoNotStop) {
  // A refused SDO matters at start-up only; mid-run it must not stop the robot.
  app::RunSessionOptions o = options("sdo.jsonl");
  app::RunSession session(o);
  control::Executor& x = session.executor();
  const auto id = x.start_step(app::parse_step("forward:2.0"));
  x.wait_for(2.0 - x.now());
  ASSERT_FALSE(x.result(id).has_value());
  x.joints().with_simulator(
      [](sim::SimulatedJointDriver& sim) { sim::apply_fault(sim, 2, "refuse-sdo"); });
  std::optional<control::StepResult> r;
  ASSERT_TRUE(run_until(x, 30.0, [&] { return (r = x.result(id)).has_value(); }));
  EXPECT_EQ(r->outcome, control::StepOutcome::kSucceeded) << r->reason;
  EXPECT_NE(x.status().safety.state, SafetyState::kStopped) << joined(x.status().safety);
}

TEST_F(Safety, AStreakOfLateControlCyclesStopsTheRobot) {
  // Real time (the in-process simulated drives on their own thread): a control cycle that
  // takes 40 ms (an observer that blocks, 8 control periods) makes the next cycles late on any
  // host, loaded or not; with supervisor.deadline_miss_streak = 1 that is a safe stop.
  app::RunSessionOptions o = options("late.jsonl");
  o.fast = false;
  // The other supervision times are generous, so that a loaded host's late frames cannot
  // stop the robot for another reason first (silence, a lost heartbeat).
  o.config_path = write_config("robot.yaml",
                               "supervisor:\n  deadline_miss_streak: 1\n"
                               "control:\n  feedback_timeout_s: 2.0\n"
                               "can:\n  heartbeat_timeout_s: 5.0\n"
                               "  drive_heartbeat_consumer_time_s: 5.0\n");
  std::atomic<bool> block{false};
  app::RunSessionHooks hooks;
  hooks.on_cycle = [&block](const control::CycleSample&) {
    if (block.exchange(false)) std::this_thread::sleep_for(std::chrono::milliseconds(40));
  };
  app::RunSession session(o, hooks);
  control::Executor& x = session.executor();
  // (A host loaded enough to make a cycle late by itself stops it earlier, for the same
  // reason: the test then still sees the streak's stop.) Waits on the stop itself, bounded.
  block = true;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (x.status().safety.state != SafetyState::kStopped &&
         std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  EXPECT_EQ(x.status().safety.state, SafetyState::kStopped);
  EXPECT_NE(joined(x.status().safety).find("missed its deadline"), std::string::npos)
      << joined(x.status().safety);
}

TEST_F(Safety, RecoverWhenNothingIsStoppedDoesNothing) {
  app::RunSessionOptions o = options("noop.jsonl");
  app::RunSession session(o);
  control::Executor& x = session.executor();
  x.recover("nothing wrong");
  x.wait_for(0.5);
  EXPECT_EQ(x.status().safety.state, SafetyState::kOk);
  EXPECT_EQ(x.status().safety.recoveries, 0u);
  EXPECT_FALSE(x.status().safety.recovering);
}

TEST_F(Safety, AnOperatorQuickStopIsAStopUntilRecovered) {
  app::RunSessionOptions o = options("quick.jsonl");
  app::RunSession session(o);
  control::Executor& x = session.executor();
  const auto id = x.start_step(app::parse_step("forward:3.0"));
  x.wait_for(2.0);
  x.quick_stop("operator");
  std::optional<control::StepResult> r;
  ASSERT_TRUE(run_until(x, 1.0, [&] { return (r = x.result(id)).has_value(); }));
  EXPECT_EQ(r->outcome, control::StepOutcome::kFailed);
  EXPECT_EQ(x.status().safety.state, SafetyState::kStopped);
  EXPECT_NE(joined(x.status().safety).find("operator"), std::string::npos);
  x.recover("operator");
  ASSERT_TRUE(run_until(x, 6.0, [&] { return x.status().safety.state == SafetyState::kOk; }));
}

TEST_F(Safety, EstimatorDivergenceStopsTheRobot) {
  // A covariance blow-up: the pose process noise at the file's upper end (1e6 per model time
  // unit) and no fixes to pull it back pass the divergence threshold (trace 1e6) in about a
  // second; the reaction is the test: quick stop within the cycle, STOPPED with the reason.
  app::RunSessionOptions o = options("diverge.jsonl");
  o.config_path = write_config("robot.yaml", "estimator:\n  pose_process_noise: 1e6\n");
  o.fixes_hz = 0.0;
  app::RunSession session(o);
  control::Executor& x = session.executor();
  const auto id = x.start_step(app::parse_step("forward:3.0"));
  std::optional<control::StepResult> r;
  ASSERT_TRUE(run_until(x, 10.0, [&] { return (r = x.result(id)).has_value(); }));
  EXPECT_EQ(r->outcome, control::StepOutcome::kFailed);
  EXPECT_NE(r->reason.find("diverged"), std::string::npos) << r->reason;
  EXPECT_EQ(x.status().safety.state, SafetyState::kStopped);
  EXPECT_NE(joined(x.status().safety).find("diverged"), std::string::npos);
  x.wait_for(0.5);
  EXPECT_LT(max_joint_speed(x), 1e-3);
}

TEST_F(Safety, MissingFixesDegradeAndReturningFixesClearIt) {
  // Fixes at 0.5 Hz against a 1.5 s timeout: between two fixes the state goes DEGRADED and
  // back to OK with the next fix; with no fixes at all (expected: the simulated tracker is on
  // but fixes stop) it stays DEGRADED.
  app::RunSessionOptions o = options("fixes.jsonl");
  o.config_path = write_config("robot.yaml", "supervisor:\n  fix_timeout_s: 1.5\n");
  o.fixes_hz = 0.5;
  {
    app::RunSession session(o);
    control::Executor& x = session.executor();
    bool degraded = false, ok_again = false;
    run_until(x, 12.0, [&] {
      const auto s = x.status().safety;
      if (s.state == SafetyState::kDegraded) degraded = true;
      if (degraded && s.state == SafetyState::kOk) ok_again = true;
      return degraded && ok_again;
    });
    EXPECT_TRUE(degraded);
    EXPECT_TRUE(ok_again);
  }
  const auto safety = of(read_log(o.log_path), "safety");
  bool logged = false;
  for (const json& e : safety)
    if (e["state"] == "DEGRADED")
      logged = e["reasons"].dump().find("no pose fix") != std::string::npos;
  EXPECT_TRUE(logged) << json(safety).dump();
}

TEST_F(Safety, FallbacksInARowDegrade) {
  // A solver starved of work (one Jacobian a solve: no host is fast enough to matter) falls
  // back every period: DEGRADED after three in a row.
  app::RunSessionOptions o = options("starved.jsonl");
  o.config_path = write_config(
      "robot.yaml", "solver:\n  max_jacobians: 1\nsupervisor:\n  fallback_streak: 3\n");
  app::RunSession session(o);
  control::Executor& x = session.executor();
  const auto id = x.start_step(app::parse_step("forward:4.0:4"));
  std::optional<control::StepResult> r;
  bool degraded = false;
  run_until(x, 60.0, [&] {
    if (x.status().safety.state == SafetyState::kDegraded) degraded = true;
    return (r = x.result(id)).has_value();
  });
  ASSERT_TRUE(r);
  EXPECT_GE(r->periods, 3);
  EXPECT_TRUE(degraded);
}

// A safe stop survives the process (the service's StateDirectory, --state-dir): the next
// session comes up STOPPED with the kept reason and its drives disabled, takes no step, and
// only an explicit recovery enables them; after it, the kept state is OK and a third session
// starts OK. The kept file is written by the state change itself (not at exit): what a crash
// leaves is what this test reads.
TEST_F(Safety, ASafeStopSurvivesARestartUntilRecovered) {
  const std::string state_dir = (dir_ / "state").string();
  const std::string kept_file = state_dir + "/eel.safety.json";
  auto kept = [&] {
    std::ifstream in(kept_file);
    std::stringstream text;
    text << in.rdbuf();
    return text.str();
  };
  // Until the kept file shows `state` (bounded: it is written by a thread of its own).
  auto wait_kept = [&](const std::string& state) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (kept().find("\"state\": \"" + state + "\"") == std::string::npos &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    return kept().find("\"state\": \"" + state + "\"") != std::string::npos;
  };
  app::RunSessionOptions o = options("first.jsonl");
  o.state_dir = state_dir;
  {
    app::RunSession session(o);
    control::Executor& x = session.executor();
    ASSERT_TRUE(wait_kept("OK")) << kept();
    x.joints().with_simulator(
        [](sim::SimulatedJointDriver& sim) { sim::apply_fault(sim, 1, "fault"); });
    ASSERT_TRUE(run_until(x, 2.0, [&] {
      return x.status().safety.state == SafetyState::kStopped;
    }));
    ASSERT_TRUE(wait_kept("STOPPED")) << kept();
    EXPECT_NE(kept().find("EMCY 0x2310"), std::string::npos) << kept();
  }
  app::RunSessionOptions again = options("second.jsonl");
  again.state_dir = state_dir;
  {
    app::RunSession session(again);
    control::Executor& x = session.executor();
    const control::SafetyStatus st = x.status().safety;
    EXPECT_EQ(st.state, SafetyState::kStopped);
    EXPECT_NE(joined(st).find("kept from before the restart"), std::string::npos) << joined(st);
    EXPECT_NE(joined(st).find("EMCY 0x2310"), std::string::npos) << joined(st);
    x.wait_for(1.0);
    x.joints().with_simulator([&](sim::SimulatedJointDriver& sim) {
      for (std::size_t k = 0; k < sim.joint_count(); ++k)
        EXPECT_NE(sim.drive(k).power_state(), can::cia402::PowerState::kOperationEnabled)
            << "joint " << k + 1 << " enabled before any recovery";
    });
    EXPECT_THROW(x.start_step(app::parse_step("forward:1.0")), std::runtime_error);
    x.recover("test");
    ASSERT_TRUE(run_until(x, 10.0, [&] {
      return x.status().safety.state == SafetyState::kOk;
    })) << joined(x.status().safety);
    x.joints().with_simulator([&](sim::SimulatedJointDriver& sim) {
      for (std::size_t k = 0; k < sim.joint_count(); ++k)
        EXPECT_EQ(sim.drive(k).power_state(), can::cia402::PowerState::kOperationEnabled)
            << "joint " << k + 1;
    });
    ASSERT_TRUE(wait_kept("OK")) << kept();
  }
  // STOPPED is the first state the restarted session reported: never an OK before it (which
  // the kept file would have taken for the truth, had the process died right then).
  const auto story = of(read_log(again.log_path), "safety");
  ASSERT_FALSE(story.empty());
  EXPECT_EQ(story.front()["state"], "STOPPED") << json(story).dump();
  {
    app::RunSessionOptions third = options("third.jsonl");
    third.state_dir = state_dir;
    app::RunSession session(third);
    EXPECT_EQ(session.executor().status().safety.state, SafetyState::kOk);
  }
  // A kept file that is not a state reads as STOPPED (the safe reading), saying why.
  std::ofstream(kept_file) << "{not json";
  app::RunSessionOptions torn = options("fourth.jsonl");
  torn.state_dir = state_dir;
  app::RunSession session(torn);
  const control::SafetyStatus st = session.executor().status().safety;
  EXPECT_EQ(st.state, SafetyState::kStopped);
  EXPECT_NE(joined(st).find("cannot be read"), std::string::npos) << joined(st);
  EXPECT_NE(joined(st).find(kept_file), std::string::npos) << joined(st);
}

}  // namespace
}  // namespace anguilla
