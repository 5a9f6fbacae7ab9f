// The executor's drive step (teleop's, step.h) end to end on the in-process simulated eel,
// stepped (`--sim --fast`, no DDS): periods follow the drive command, a change takes effect at
// the next period boundary with continuous joint velocity, halt_drive holds the joints at once
// while the body glides, a zero command ends the step at its period's end.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/app/run_session.h"
#include "runtime/gait/basis_solver.h"
#include "tests/support/sim_session.h"

namespace anguilla {
namespace {

namespace fs = std::filesystem;
using control::DriveCommand;
using control::StepKind;

struct Recorder {
  std::vector<control::CycleSample> cycles;
  std::vector<control::PeriodEvent> periods;
  std::vector<control::StepResult> ends;
};

class DriveStep : public ::testing::Test {
 protected:
  void SetUp() override {
    const app::RunSessionOptions o = testing::fast_sim_options();
    app::RunSessionHooks h;
    h.on_cycle = [this](const control::CycleSample& c) { rec_.cycles.push_back(c); };
    h.on_period = [this](const control::PeriodEvent& p) { rec_.periods.push_back(p); };
    h.on_step_end = [this](const control::StepResult& r) { rec_.ends.push_back(r); };
    session_ = std::make_unique<app::RunSession>(o, h);
    period_ = session_->config().gait.period_s;
  }
  control::Executor& x() { return session_->executor(); }
  std::uint64_t start_drive() {
    control::StepRequest r;
    r.kind = StepKind::kDrive;
    r.label = "test";
    return x().start_step(r);
  }
  control::Pose2 truth() const { return *rec_.cycles.back().truth; }
  Recorder rec_;
  std::unique_ptr<app::RunSession> session_;
  double period_ = 0.0;
};

TEST_F(DriveStep, ForwardPeriodsSwimTowardsTheHeadAndAChangeWaitsForTheBoundary) {
  x().set_drive_command({1.0, 0.0, 0.0});
  start_drive();
  x().wait_for(1.6 * period_);  // period 0 plays; period 1 is planned at 0.5 T
  ASSERT_EQ(rec_.periods.size(), 2u);
  // The turn comes while period 1 plays (it is not interrupted) and after period 2 was planned
  // forward: the planned solve is replaced, period 2 turns from its boundary on.
  x().set_drive_command({0.0, 0.0, 0.4});
  x().wait_for(1.2 * period_);
  ASSERT_GE(rec_.periods.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    const control::PeriodEvent& p = rec_.periods[k];
    SCOPED_TRACE(k);
    EXPECT_EQ(p.kind, StepKind::kDrive);
    EXPECT_NEAR(p.t, rec_.periods[0].t + k * period_, 1e-6);  // back to back, no gap
    const double c = std::cos(p.estimate[2]), s = std::sin(p.estimate[2]);
    const double dx = p.target[0] - p.estimate[0], dy = p.target[1] - p.estimate[1];
    // The period's target in the start's body frame: the head is -x (step.h).
    const double forward = -(c * dx + s * dy);
    const double turn = gait::wrap_angle(p.target[2] - p.estimate[2]);
    if (k < 2) {
      EXPECT_NEAR(forward, 1.0, 0.1);
      EXPECT_NEAR(turn, 0.0, 0.02);
    } else {
      EXPECT_NEAR(forward, 0.0, 0.1);
      EXPECT_NEAR(turn, 0.4, 0.02);
    }
  }
  // Two forward periods moved the body about 2 m towards the head (-x at theta 0): the truth,
  // not the plan. The plan has linear drag, the plant quadratic: 0.1-0.3 m per period.
  const control::Pose2 at2 = [&] {
    for (const auto& c : rec_.cycles)
      if (c.t >= rec_.periods[2].t) return *c.truth;
    return truth();
  }();
  EXPECT_LT(at2[0], -1.4);
  EXPECT_GT(at2[0], -2.6);
  EXPECT_LT(std::abs(at2[1]), 0.6);
  // Continuous joint motion at every gait change (setpoint velocity blended).
  EXPECT_LT(x().counters().max_velocity_jump, 0.1);
}

TEST_F(DriveStep, HaltHoldsTheJointsAtOnceWhileTheBodyGlides) {
  x().set_drive_command({1.0, 0.0, 0.0});
  const std::uint64_t id = start_drive();
  x().wait_for(1.5 * period_);
  const std::size_t at_halt = rec_.cycles.size();
  const control::Pose2 p0 = truth();
  x().halt_drive("test stop");
  x().wait_for(0.6);  // the velocity blend (0.5 s) settles
  const auto r = x().result(id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, control::StepOutcome::kAborted);
  EXPECT_EQ(r->reason, "stopped: test stop");
  // Within two cycles the setpoint no longer follows the gait: its velocity falls at once.
  const Eigen::VectorXd v_before = rec_.cycles[at_halt - 1].setpoint_velocities;
  const Eigen::VectorXd v_after = rec_.cycles[at_halt + 2].setpoint_velocities;
  EXPECT_GT(v_before.cwiseAbs().maxCoeff(), 0.05);
  const Eigen::VectorXd held = rec_.cycles.back().setpoints;
  x().wait_for(2.0);
  EXPECT_LT((rec_.cycles.back().setpoints - held).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(v_after.cwiseAbs().maxCoeff(), v_before.cwiseAbs().maxCoeff() + 1e-9);
  // The body glided on after the halt, and slows down.
  const control::Pose2 p1 = truth();
  EXPECT_GT(std::hypot(p1[0] - p0[0], p1[1] - p0[1]), 0.01);
  auto speed = [](const control::CycleSample& c) {
    return std::hypot(c.body_velocity[0], c.body_velocity[1]);
  };
  // Quadratic drag: v(t) = v0 / (1 + k v0 t), slow at low speed; it only has to fall.
  const double v_halt = speed(rec_.cycles[at_halt]), v_end = speed(rec_.cycles.back());
  std::printf("glide: %.3f m, speed %.3f -> %.3f m/s\n", std::hypot(p1[0] - p0[0], p1[1] - p0[1]),
              v_halt, v_end);
  EXPECT_LT(v_end, 0.7 * v_halt);
  EXPECT_EQ(x().status().state, control::ExecutorState::kIdle);
}

TEST_F(DriveStep, ZeroCommandEndsTheStepWhenItsPeriodEnds) {
  x().set_drive_command({0.0, 0.5, 0.0});
  const std::uint64_t id = start_drive();
  x().wait_for(0.2 * period_);
  x().set_drive_command({});
  x().wait_for(1.2 * period_);
  const auto r = x().result(id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->outcome, control::StepOutcome::kSucceeded);
  EXPECT_EQ(r->periods, 1);
  EXPECT_NEAR(r->t_end, rec_.periods[0].t + period_, 0.02);
}

TEST_F(DriveStep, ZeroCommandAtTheStartPlaysNothing) {
  const std::uint64_t id = start_drive();
  x().wait_for(0.1);
  const auto r = x().result(id);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->periods, 0);
  EXPECT_TRUE(rec_.periods.empty());
}

TEST_F(DriveStep, NonFiniteCommandIsRefusedNamingIt) {
  try {
    x().set_drive_command({0.0, 0.0, NAN});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("turn = nan"), std::string::npos) << e.what();
  }
}

TEST_F(DriveStep, TakesOverFromAPausedStepAndHandsBackOnResume) {
  control::StepRequest forward;
  forward.kind = StepKind::kForward;
  forward.amount = 1.0;
  forward.periods = 2;
  forward.label = "mission forward";
  const std::uint64_t mission_step = x().start_step(forward);
  x().wait_for(0.5 * period_);
  x().pause();
  x().wait_for(0.5);
  const std::size_t before = rec_.periods.size();
  x().set_drive_command({0.0, 0.0, 0.3});
  const std::uint64_t drive = start_drive();
  x().wait_for(1.2 * period_);
  // The drive step runs while the forward step waits, paused.
  ASSERT_GT(rec_.periods.size(), before);
  EXPECT_EQ(rec_.periods[before].kind, StepKind::kDrive);
  EXPECT_FALSE(x().result(mission_step));
  EXPECT_EQ(x().status().kind, StepKind::kDrive);
  // Resume: the drive step is stopped, the forward step goes on and ends.
  x().resume();
  x().wait_for(0.1);
  const auto d = x().result(drive);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->outcome, control::StepOutcome::kAborted);
  EXPECT_EQ(d->reason, "stopped: the paused step resumed");
  std::optional<control::StepResult> m;
  for (int k = 0; k < 100 && !m; ++k) m = x().wait(mission_step, 1.0);
  ASSERT_TRUE(m);
  EXPECT_NE(m->outcome, control::StepOutcome::kAborted) << m->reason;
  EXPECT_EQ(rec_.periods.back().kind, StepKind::kForward);
}

TEST_F(DriveStep, AbortEndsBothTheDriveAndTheStepItTookOverFrom) {
  control::StepRequest hold;
  hold.kind = StepKind::kHold;
  hold.amount = 100.0;
  const std::uint64_t held = x().start_step(hold);
  x().wait_for(0.2);
  x().pause();
  x().set_drive_command({0.5, 0.0, 0.0});
  const std::uint64_t drive = start_drive();
  x().wait_for(1.0);
  EXPECT_EQ(x().status().kind, StepKind::kDrive);
  x().abort("test");
  x().wait_for(0.1);
  const auto d = x().result(drive), h = x().result(held);
  ASSERT_TRUE(d && h);
  EXPECT_EQ(d->outcome, control::StepOutcome::kAborted);
  EXPECT_EQ(h->outcome, control::StepOutcome::kAborted);
  EXPECT_EQ(h->reason, "aborted: test");
}

TEST_F(DriveStep, FaultEndsBothTheDriveAndTheStepItTookOverFrom) {
  control::StepRequest hold;
  hold.kind = StepKind::kHold;
  hold.amount = 100.0;
  const std::uint64_t held = x().start_step(hold);
  x().wait_for(0.2);
  x().pause();
  x().set_drive_command({0.5, 0.0, 0.0});
  const std::uint64_t drive = start_drive();
  x().wait_for(1.0);
  x().quick_stop("test fault");
  x().wait_for(0.1);
  const auto d = x().result(drive), h = x().result(held);
  ASSERT_TRUE(d && h);
  EXPECT_EQ(d->outcome, control::StepOutcome::kFailed);
  EXPECT_EQ(h->outcome, control::StepOutcome::kFailed);
  EXPECT_NE(h->reason.find("test fault"), std::string::npos) << h->reason;
}

TEST_F(DriveStep, StartsAndStopsInQuickSuccessionStayWithinTheJointLimits) {
  // An operator tapping keys: drives of every kind halted at any phase and restarted soon
  // after. Every setpoint is checked against the limits by the control loop (a fault if not).
  const DriveCommand commands[] = {{0.8, 0, 0},   {0, 0, 0.4},    {0, -0.6, 0}, {-0.7, 0, 0},
                                   {0.5, 0, 0.2}, {0, 0.5, -0.3}, {1.2, 0, 0},  {0, 0, -0.45}};
  const double run_for[] = {0.3, 2.0, 3.7, 0.9, 5.1, 1.4, 4.4, 2.6};
  const double rest_for[] = {0.05, 0.3, 0.1, 0.6, 0.02, 0.2, 0.4, 0.1};
  for (int k = 0; k < 8; ++k) {
    SCOPED_TRACE(k);
    x().set_drive_command(commands[k]);
    start_drive();
    x().wait_for(run_for[k]);
    x().halt_drive("tap");
    x().set_drive_command({});
    x().wait_for(rest_for[k]);
    ASSERT_NE(x().status().state, control::ExecutorState::kFaulted) << x().status().last_error;
  }
  x().wait_for(1.0);
  EXPECT_NE(x().status().state, control::ExecutorState::kFaulted) << x().status().last_error;
  EXPECT_EQ(x().counters().faults, 0u);
}

TEST(DriveQuery, TargetIsTheDisplacementInTheStartsBodyFrame) {
  // theta = pi/2: the body frame's x is the world's +y, so the head (-x) points to -y and the
  // eel's right (+y of the frame) to world -x.
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(10);
  z0[0] = 1.0;
  z0[1] = 2.0;
  z0[2] = M_PI / 2;
  const DriveCommand reach{2.0, 1.0, 0.5};
  const gait::GaitQuery q = control::drive_query(z0, {0.5, 0.25, 0.1}, reach, model::Units{});
  EXPECT_NEAR(q.z_target[0], 1.0 - 0.25, 1e-12);
  EXPECT_NEAR(q.z_target[1], 2.0 - 0.5, 1e-12);
  EXPECT_NEAR(q.z_target[2], M_PI / 2 + 0.1, 1e-12);
  EXPECT_EQ(q.primitive, gait::Primitive::kForward);  // 0.25 of reach against 0.25 and 0.2
  EXPECT_EQ(control::drive_query(z0, {0.1, 0.0, 0.3}, reach, {}).primitive, gait::Primitive::kTurn);
  EXPECT_EQ(control::drive_query(z0, {0.1, -0.6, 0.1}, reach, {}).primitive,
            gait::Primitive::kParallel);
  EXPECT_EQ(q.weights.head<3>().sum(), 3.0);
  EXPECT_EQ(q.weights.tail<7>().sum(), 0.0);
}

TEST(WaveDisplacement, MatchesTheReadmesWaves) {
  // docs/teleop.md "cmd_vel": forward ~1.9 m, parallel 0.84 m, turn 0.57 rad per period.
  const auto r = control::wave_displacement_per_period(model::EelParameters{},
                                                       gait::FourierBasis(5, 2 * M_PI), {});
  EXPECT_NEAR(r.sideways, 0.84, 0.02);
  EXPECT_NEAR(r.turn, 0.57, 0.02);
  EXPECT_GT(r.forward, 1.0);
}

}  // namespace
}  // namespace anguilla
