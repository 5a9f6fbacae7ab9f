// The example missions (scripts/missions) run to completion against the dry-run backend
// (exact kinematics), every step within what the eel can do per motion, and their paths obey
// the geometry they promise: the square and the figure eight close, the slalom passes its gates
// alternately, the lawnmower's lanes cover the rectangle.
#include <cmath>

#include <gtest/gtest.h>

#include "runtime/mission/dry_run_backend.h"
#include "runtime/mission/engine.h"

namespace anguilla::mission {
namespace {

struct Pose {
  double x, y, theta;
};

struct ExampleRun {
  MissionOutcome outcome;
  std::vector<MotionRequest> requests;
  std::vector<Pose> poses;  // after each motion
  EelState end;
};

/// Runs an example mission, recording the pose after every motion.
ExampleRun run_example(const std::string& name, std::map<std::string, std::string> params = {}) {
  struct Recorder : DryRunBackend {
    std::vector<Pose> poses;
    std::optional<MotionResult> wait_motion(std::uint64_t id, double s) override {
      const EelState st = state();
      poses.push_back({st.x, st.y, st.theta});
      return DryRunBackend::wait_motion(id, s);
    }
  } backend;
  MissionOptions o;
  o.path = std::string(ANGUILLA_SOURCE_DIR) + "/scripts/missions/" + name;
  o.lib_dir = std::string(ANGUILLA_SOURCE_DIR) + "/scripts/missions/lib";
  o.params = std::move(params);
  ExampleRun run;
  run.outcome = run_mission(o, backend);
  run.requests = backend.requests();
  run.poses = backend.poses;
  run.end = backend.state();
  return run;
}

void expect_steps_within_limits(const ExampleRun& run) {
  const MotionLimits limits;
  for (const auto& r : run.requests) {
    switch (r.kind) {
      case MotionKind::kForward:
        EXPECT_LE(std::fabs(r.distance), limits.max_forward_m + 1e-12) << r.where;
        break;
      case MotionKind::kTurn:
        EXPECT_LE(std::fabs(r.angle), limits.max_turn_rad + 1e-12) << r.where;
        break;
      case MotionKind::kParallel:
        EXPECT_LE(std::fabs(r.distance), limits.max_parallel_m + 1e-12) << r.where;
        break;
      default:
        break;
    }
  }
  // A go_to leg is the distance from the previous pose.
  Pose previous{0, 0, 0};
  for (std::size_t i = 0; i < run.requests.size(); ++i) {
    if (run.requests[i].kind == MotionKind::kGoTo) {
      EXPECT_LE(std::hypot(run.requests[i].x - previous.x, run.requests[i].y - previous.y),
                limits.max_forward_m + 1e-9)
          << run.requests[i].where;
    }
    previous = run.poses[i];
  }
}

double wrapped(double a) { return std::remainder(a, 2 * M_PI); }

TEST(ExampleMissions, SquareClosesForEveryParameterSet) {
  for (const auto& params : std::vector<std::map<std::string, std::string>>{
           {},
           {{"side", "4.5"}, {"laps", "2"}},
           {{"counterclockwise", "false"}, {"side", "0.2"}}}) {
    const ExampleRun run = run_example("square.lua", params);
    ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted)
        << run.outcome.where << ": " << run.outcome.reason;
    EXPECT_NEAR(run.end.x, 0.0, 1e-9);
    EXPECT_NEAR(run.end.y, 0.0, 1e-9);
    EXPECT_NEAR(wrapped(run.end.theta), 0.0, 1e-9);
    expect_steps_within_limits(run);
    const int laps = params.count("laps") ? std::stoi(params.at("laps")) : 1;
    EXPECT_EQ(run.outcome.checkpoints.size(), static_cast<std::size_t>(4 * laps));
  }
  // A 4.5 m side is two 2.25 m steps: the corner after the first side is at (-4.5, 0) (the
  // eel starts facing theta + pi = -x: the middle link's frame has x towards the tail).
  const ExampleRun run = run_example("square.lua", {{"side", "4.5"}});
  ASSERT_GE(run.poses.size(), 2u);
  EXPECT_NEAR(run.poses[1].x, -4.5, 1e-12);
  EXPECT_NEAR(run.requests[0].distance, 2.25, 1e-12);
}

TEST(ExampleMissions, FigureEightClosesWithALoopOnEachSide) {
  for (const auto& params : std::vector<std::map<std::string, std::string>>{
           {}, {{"radius", "3"}, {"segments", "4"}}, {{"segments", "24"}}}) {
    const ExampleRun run = run_example("figure_eight.lua", params);
    ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
    EXPECT_NEAR(run.end.x, 0.0, 1e-9);
    EXPECT_NEAR(run.end.y, 0.0, 1e-9);
    EXPECT_NEAR(wrapped(run.end.theta), 0.0, 1e-9);
    double max_y = -1e9, min_y = 1e9;
    for (const auto& p : run.poses) {
      max_y = std::max(max_y, p.y);
      min_y = std::min(min_y, p.y);
    }
    const double radius = params.count("radius") ? std::stod(params.at("radius")) : 1.0;
    // Each loop's far vertex is 2 R cos(pi / k)...2 R from the start, on its own side.
    EXPECT_GT(max_y, 1.4 * radius);
    EXPECT_LT(min_y, -1.4 * radius);
    expect_steps_within_limits(run);
  }
}

TEST(ExampleMissions, SlalomPassesGatesOnAlternateSidesAndEndsOnTheCentreLine) {
  const ExampleRun run =
      run_example("slalom.lua", {{"gates", "5"}, {"spacing", "2.5"}, {"offset", "0.8"}});
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  int gate = 0;
  for (const auto& r : run.requests) {
    if (r.kind != MotionKind::kGoTo || r.heading) continue;
    ++gate;
    EXPECT_DOUBLE_EQ(r.x, gate * 2.5);  // go_to: absolute world positions
    EXPECT_DOUBLE_EQ(r.y, gate % 2 == 1 ? 0.8 : -0.8);
  }
  EXPECT_EQ(gate, 5);
  EXPECT_NEAR(run.end.x, 6 * 2.5, 1e-9);
  EXPECT_NEAR(run.end.y, 0.0, 1e-9);
  EXPECT_NEAR(wrapped(run.end.theta), 0.0, 1e-9);
  expect_steps_within_limits(run);
}

TEST(ExampleMissions, LawnmowerLanesCoverTheRectangleAndItReturnsHome) {
  const ExampleRun run = run_example(
      "lawnmower.lua", {{"width", "7"}, {"height", "2"}, {"lane", "0.5"}, {"settle", "1"}});
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  ASSERT_EQ(run.outcome.checkpoints.size(), 5u);  // lanes at y = 0, 0.5, ..., 2
  // The pose at every hold (a lane's end) alternates between x = -width and x = 0.
  std::vector<Pose> lane_ends;
  for (std::size_t i = 0; i < run.requests.size(); ++i) {
    if (run.requests[i].kind == MotionKind::kHold) lane_ends.push_back(run.poses[i]);
  }
  ASSERT_EQ(lane_ends.size(), 5u);
  for (std::size_t i = 0; i < lane_ends.size(); ++i) {
    // Facing -x at the start (theta + pi), so the lanes run to x = -width and step to -y.
    EXPECT_NEAR(lane_ends[i].x, i % 2 == 0 ? -7.0 : 0.0, 1e-9) << i;
    EXPECT_NEAR(lane_ends[i].y, -0.5 * static_cast<double>(i), 1e-9) << i;
  }
  EXPECT_NEAR(run.end.x, 0.0, 1e-9);
  EXPECT_NEAR(run.end.y, 0.0, 1e-9);
  EXPECT_NEAR(wrapped(run.end.theta), 0.0, 1e-9);
  expect_steps_within_limits(run);
}

TEST(ExampleMissions, CheckMissionReportsThePlanAndTheEnd) {
  MissionOptions o;
  o.path = std::string(ANGUILLA_SOURCE_DIR) + "/scripts/missions/square.lua";
  o.lib_dir = std::string(ANGUILLA_SOURCE_DIR) + "/scripts/missions/lib";
  o.params = {{"laps", "2"}};
  const MissionCheck c = check_mission(o);
  ASSERT_EQ(c.outcome.status, OutcomeStatus::kCompleted) << c.outcome.reason;
  ASSERT_EQ(c.plan.size(), 16u);  // 2 laps x 4 x (forward, turn)
  EXPECT_EQ(c.plan[0].kind, MotionKind::kForward);
  EXPECT_EQ(c.plan[1].kind, MotionKind::kTurn);
  EXPECT_NEAR(c.end.x, 0.0, 1e-9);
  o.params = {{"laps", "two"}};
  EXPECT_EQ(check_mission(o).outcome.status, OutcomeStatus::kFailed);
}

TEST(ExampleMissions, BadParametersStopThemBeforeAnythingMoves) {
  const ExampleRun too_big = run_example("square.lua", {{"side", "100"}});
  EXPECT_EQ(too_big.outcome.status, OutcomeStatus::kFailed);
  EXPECT_EQ(too_big.outcome.reason, "parameter 'side': -p side=100 is out of range [0.2, 6]");
  EXPECT_EQ(too_big.outcome.where, "square.lua:18");
  EXPECT_TRUE(too_big.requests.empty());
  const ExampleRun typo = run_example("slalom.lua", {{"gate", "3"}});
  EXPECT_EQ(typo.outcome.status, OutcomeStatus::kFailed);
  EXPECT_NE(typo.outcome.reason.find("unknown parameter -p gate=3"), std::string::npos);
  EXPECT_TRUE(typo.requests.empty());
}

}  // namespace
}  // namespace anguilla::mission
