// The runtime core end to end (executor, gait service, estimator, CiA 402 master and simulated
// drives in-process, stepped): `anguilla run --sim --fast` without the DDS bus, read back
// through its run log. Tolerances and bounds are docs/design.md's ("Runtime core"), where they are
// derived from the measured model error.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "drivers/can/cia402_power_state.h"
#include "runtime/app/run_session.h"
#include "runtime/app/step_syntax.h"
#include "tests/support/sim_session.h"

namespace anguilla {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// Step tolerances of ExecutorOptions (docs/design.md: the per-period model error of the linear-drag
// plan against the quadratic-drag plant is 0.1-0.3 m; the feedforward takes most of it out).
constexpr double kPositionTolerance = 0.5;
constexpr double kHeadingTolerance = 0.15;

struct RunRecord {
  int exit_code = -1;
  std::vector<json> events;
  std::vector<json> of(const std::string& kind) const { return testing::events_of(events, kind); }
};

class RuntimeCore : public testing::SimSessionTest {
 protected:
  static std::vector<json> read_log(const std::string& path) { return testing::read_run_log(path); }
  RunRecord run(app::RunSessionOptions o, const std::vector<std::string>& steps) {
    std::vector<control::StepRequest> requests;
    for (const auto& s : steps) requests.push_back(app::parse_step(s));
    RunRecord r;
    {
      app::RunSession session(o);
      r.exit_code = session.run_steps(requests);
    }
    r.events = read_log(o.log_path);
    return r;
  }
};

const std::vector<std::string> kSquareCorner = {"forward:3.0", "turn:90deg", "parallel:1.0"};

double total_error(const RunRecord& r) {
  double sum = 0.0;
  for (const json& e : r.of("step_end")) sum += e["position_error"].get<double>();
  return sum;
}

TEST_F(RuntimeCore, ClosedLoopEndsEveryStepWithinToleranceAndBeatsOpenLoop) {
  const RunRecord fixes = run(options("fixes.jsonl"), kSquareCorner);
  app::RunSessionOptions no_fix_options = options("nofixes.jsonl");
  no_fix_options.fixes_hz = 0.0;
  const RunRecord no_fixes = run(no_fix_options, kSquareCorner);
  app::RunSessionOptions open_options = options("open.jsonl");
  open_options.open_loop = true;
  const RunRecord open = run(open_options, kSquareCorner);

  for (const RunRecord* r : {&fixes, &no_fixes}) {
    EXPECT_EQ(r->exit_code, 0);
    const auto ends = r->of("step_end");
    ASSERT_EQ(ends.size(), 3u);
    for (const json& e : ends) {
      SCOPED_TRACE(e.dump());
      EXPECT_EQ(e["outcome"], "succeeded");
      EXPECT_LE(e["position_error"].get<double>(), kPositionTolerance);
      EXPECT_LE(std::abs(e["heading_error"].get<double>()), kHeadingTolerance);
      // The error is measured against the truth, independently of the estimate.
      const double dx = e["truth"][0].get<double>() - e["target"][0].get<double>();
      const double dy = e["truth"][1].get<double>() - e["target"][1].get<double>();
      EXPECT_NEAR(std::hypot(dx, dy), e["position_error"].get<double>(), 1e-9);
    }
  }
  // The same steps without feedback end measurably further off.
  const double closed = total_error(fixes), open_loop = total_error(open);
  std::printf(
      "sum of step position errors: closed loop %.3f m (no fixes %.3f m), open loop %.3f m, "
      "ratio %.2f\n",
      closed, total_error(no_fixes), open_loop, open_loop / closed);
  EXPECT_GT(open_loop, 1.5 * closed);
  // The targets are where the steps say: 3 m ahead (towards -x at heading 0), then a quarter
  // turn in place, then 1 m to the left.
  const auto ends = fixes.of("step_end");
  EXPECT_NEAR(ends[0]["target"][0].get<double>(), -3.0, 1e-9);
  EXPECT_NEAR(ends[1]["target"][2].get<double>() - ends[0]["truth"][2].get<double>(), M_PI / 2,
              0.2);
}

TEST_F(RuntimeCore, RepeatedRunIsDeterministicAndSolvesNothingWithAWarmCache) {
  app::RunSessionOptions o = options("cold.jsonl");
  o.no_cache = false;
  o.config_path = write_config("robot.yaml", "cache:\n  dir: " + (dir_ / "cache").string() + "\n");
  const RunRecord cold = run(o, {"forward:1.5"});
  o.log_path = (dir_ / "warm.jsonl").string();
  const RunRecord warm = run(o, {"forward:1.5"});
  const auto cp = cold.of("period"), wp = warm.of("period");
  ASSERT_EQ(cp.size(), wp.size());
  ASSERT_FALSE(cp.empty());
  for (std::size_t k = 0; k < cp.size(); ++k) {
    EXPECT_EQ(cp[k]["source"], "solved");
    EXPECT_EQ(wp[k]["source"], "cache");
    EXPECT_EQ(cp[k]["j"], wp[k]["j"]);
  }
  EXPECT_EQ(cold.of("step_end")[0]["truth"], warm.of("step_end")[0]["truth"]);
}

TEST_F(RuntimeCore, SetpointsStayContinuousAcrossEveryGaitChange) {
  app::RunSessionOptions o = options("continuity.jsonl");
  o.log_rate_hz = 1000.0;  // every control cycle
  const RunRecord r = run(o, kSquareCorner);
  ASSERT_EQ(r.exit_code, 0);
  std::vector<json> states = r.of("state");
  ASSERT_GT(states.size(), 5000u);
  const double dt = 0.005, v_max = 2.5;
  double worst_jump = 0.0, worst_accel_change = 0.0;
  for (std::size_t k = 2; k < states.size(); ++k) {
    for (std::size_t j = 0; j < 4; ++j) {
      const double a = states[k - 2]["setpoints"][j], b = states[k - 1]["setpoints"][j],
                   c = states[k]["setpoints"][j];
      // No position jump: a step between cycles is a velocity within the limit.
      worst_jump = std::max(worst_jump, std::abs(c - b) / dt);
      // No velocity jump: the change of the finite-difference velocity is an acceleration.
      worst_accel_change = std::max(worst_accel_change, std::abs((c - b) - (b - a)) / (dt * dt));
    }
  }
  std::printf("largest setpoint speed %.3f rad/s, largest setpoint acceleration %.2f rad/s^2\n",
              worst_jump, worst_accel_change);
  EXPECT_LE(worst_jump, v_max);
  EXPECT_LE(worst_accel_change, 20.0);  // the configured joint acceleration limit
  const json summary = r.of("summary").at(0);
  // At a gait change the setpoint velocity moves by at most one period of the limit
  // acceleration (measured ~0.02 rad/s; a jump without the blend is ~0.3-1 rad/s).
  EXPECT_LE(summary["max_velocity_jump"].get<double>(), 20.0 * dt);
  EXPECT_GT(summary["periods"].get<int>(), 5);
}

TEST_F(RuntimeCore, ASolverStarvedOfWorkStillSwimsAndReportsEveryFallback) {
  app::RunSessionOptions o = options("starved.jsonl");
  // Six harmonics: the nominal table (solved for five) does not apply, so each solve starts
  // from the wave and needs tens of Jacobians; one a solve starves every one, on any host.
  o.config_path =
      write_config("robot.yaml", "solver:\n  max_jacobians: 1\ngait:\n  harmonics: 6\n");
  const RunRecord r = run(o, {"forward:3.0"});
  const auto periods = r.of("period");
  ASSERT_FALSE(periods.empty());
  for (const json& p : periods) {
    EXPECT_TRUE(p["source"] == "wave" || p["source"] == "fallback") << p.dump();
    EXPECT_NE(p["note"].get<std::string>().find("solve failed"), std::string::npos) << p.dump();
    EXPECT_NE(p["note"].get<std::string>().find("work budget of 1 Jacobians hit"),
              std::string::npos)
        << p.dump();
  }
  const json summary = r.of("summary").at(0);
  EXPECT_EQ(summary["fallbacks"].get<std::size_t>(), periods.size());
  // It swam: the wave moves the body head first (-x of the start heading), 1.75 m in these two
  // periods from the straight shape (measured), against 3 m for the solved gaits.
  const json end = r.of("step_end").at(0);
  EXPECT_LT(end["truth"][0].get<double>(), -1.0);
}

// Similarity: a robot whose model unit is 0.5 m and 2 s (and whose gait period is 2 T in SI)
// swims the same motion as REEL II scaled by 0.5 in length and 2 in time. The simulated plant
// integrates in model time (dt / seconds_per_unit): were it stepped in SI seconds the scaled
// robot would move twice as fast as its plan and miss by metres.
TEST_F(RuntimeCore, AScaledRobotSwimsTheScaledMotion) {
  const RunRecord unit = run(options("unit.jsonl"), {"forward:2.0", "turn:90deg"});
  app::RunSessionOptions o = options("scaled.jsonl");
  o.config_path = write_config("scaled.yaml",
                               "units: {metres_per_unit: 0.5, seconds_per_unit: 2.0}\n"
                               "gait: {period_s: 12.566370614359172}\n");
  const RunRecord scaled = run(o, {"forward:1.0", "turn:90deg"});
  ASSERT_EQ(unit.exit_code, 0);
  ASSERT_EQ(scaled.exit_code, 0);
  const auto a = unit.of("step_end"), b = scaled.of("step_end");
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_EQ(a[k]["periods"], b[k]["periods"]) << "step " << k + 1;
    for (int i = 0; i < 2; ++i)  // positions: half (0.05 m: the control rate is 200 Hz in SI
                                 // for both, so twice as many cycles per model period)
      EXPECT_NEAR(b[k]["truth"][i].get<double>(), 0.5 * a[k]["truth"][i].get<double>(), 0.05)
          << "step " << k + 1 << " axis " << i;
    EXPECT_NEAR(b[k]["truth"][2].get<double>(), a[k]["truth"][2].get<double>(), 0.05);
  }
  const double t_unit = unit.of("summary").at(0)["sim_s"],
               t_scaled = scaled.of("summary").at(0)["sim_s"];
  EXPECT_NEAR(t_scaled / t_unit, 2.0, 0.05);
}

TEST_F(RuntimeCore, ADriveFaultQuickStopsEveryDriveWithinAControlPeriod) {
  app::RunSessionOptions o = options("fault.jsonl");
  double t_inject = 0.0;
  std::vector<can::cia402::PowerState> states;
  std::optional<control::StepResult> result;
  {
    app::RunSession session(o);
    control::Executor& x = session.executor();
    const auto id = x.start_step(app::parse_step("forward:3.0"));
    x.wait_for(4.0 - x.now());  // the stepped clock to the cycle, not wall-time slices
    ASSERT_FALSE(x.result(id).has_value());
    t_inject = x.now();
    ASSERT_TRUE(x.joints().with_simulator([](sim::SimulatedJointDriver& sim) {
      sim.inject_emergency(1, 0x2310, /*enter_fault=*/true);  // joint 2: over-current, fault
    }));
    while (!(result = x.wait(id, 1.0))) {
    }
    x.wait_for(0.1);
    x.joints().with_simulator([&](sim::SimulatedJointDriver& sim) {
      for (std::size_t k = 0; k < sim.joint_count(); ++k)
        states.push_back(sim.drive(k).power_state());
    });
  }
  EXPECT_EQ(result->outcome, control::StepOutcome::kFailed);
  EXPECT_NE(result->reason.find("fault"), std::string::npos) << result->reason;
  const RunRecord r{0, read_log(o.log_path)};
  const auto faults = r.of("fault");
  ASSERT_EQ(faults.size(), 1u);
  const double t_fault = faults[0]["t"];
  std::printf("fault injected at %.3f s, quick stop at %.3f s\n", t_inject, t_fault);
  EXPECT_GE(t_fault, t_inject);
  EXPECT_LE(t_fault - t_inject, 0.005 + 1e-9);  // one control period
  using can::cia402::PowerState;
  ASSERT_EQ(states.size(), 4u);
  for (std::size_t k = 0; k < states.size(); ++k) {
    if (k == 1) {
      EXPECT_TRUE(states[k] == PowerState::kFault || states[k] == PowerState::kFaultReactionActive);
    } else {
      EXPECT_EQ(states[k], PowerState::kQuickStopActive) << "joint " << k + 1;
    }
  }
}

}  // namespace
}  // namespace anguilla
