#include "drivers/sim/simulated_eel.h"

#include <cmath>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "drivers/can/virtual_can_bus.h"
#include "drivers/sim/simulated_joint_driver.h"
#include "runtime/clock/clock.h"
#include "tests/support/gait_reference.h"

namespace anguilla::sim {
namespace {

TEST(SimulatedEel, StillJointsLeaveTheBodyAtRest) {
  const std::vector<double> r{0.1, -0.2, 0.3, 0.0};
  SimulatedEel eel(default_plant_parameters(), r);
  for (int k = 0; k < 1000; ++k) eel.step(1e-3, r);
  EXPECT_EQ(eel.pose().x, 0.0);
  EXPECT_EQ(eel.pose().y, 0.0);
  EXPECT_EQ(eel.pose().theta, 0.0);
}

TEST(SimulatedEel, TravellingWaveSwimsTowardsMinusXWithQuadraticDrag) {
  EXPECT_EQ(default_plant_parameters().drag, model::DragLaw::kQuadratic);
  SimulatedEel eel(default_plant_parameters(), testing::travelling_wave_joint_angles(0.0));
  const double dt = 1e-3;
  const int steps = static_cast<int>(2.0 * 2.0 * M_PI / dt);
  for (int k = 1; k <= steps; ++k) eel.step(dt, testing::travelling_wave_joint_angles(k * dt));
  EXPECT_LT(eel.pose().x, -0.5);
  for (int j = 0; j < 4; ++j)
    EXPECT_DOUBLE_EQ(eel.state()[model::state_index::kR + j],
                     testing::travelling_wave_joint_angles(steps * dt)[j]);
}

TEST(SimulatedEel, DragLawChangesThePlant) {
  model::EelParameters linear = default_plant_parameters();
  linear.drag = model::DragLaw::kLinear;
  SimulatedEel a(default_plant_parameters(), testing::travelling_wave_joint_angles(0.0));
  SimulatedEel b(linear, testing::travelling_wave_joint_angles(0.0));
  for (int k = 1; k <= 3000; ++k) {
    a.step(1e-3, testing::travelling_wave_joint_angles(k * 1e-3));
    b.step(1e-3, testing::travelling_wave_joint_angles(k * 1e-3));
  }
  EXPECT_GT(std::abs(a.pose().x - b.pose().x), 1e-3);
}

// Galilean invariance, the law the current is built on, checked against an independent run:
// a body moving with the water (pushed to the current's velocity, then the current switched
// on) swims exactly as the same body from rest in still water, carried along by v_w t.
TEST(SimulatedEel, InACurrentTheSwimIsTheStillWaterSwimCarriedAlong) {
  const model::EelParameters p = default_plant_parameters();
  const std::vector<double> r0 = testing::travelling_wave_joint_angles(0.0);
  SimulatedEel still(p, r0), carried(p, r0);
  const double vx = 0.3, vy = -0.2;
  // The push that gives the whole body the water's velocity: p = I(r) [v; 0] (theta = 0).
  const auto inertia = model::locked_inertia(p, model::link_poses_in_body_frame(p, r0.data()));
  carried.push(inertia.total_mass * vx, inertia.total_mass * vy,
               -inertia.s_y * vx + inertia.s_x * vy);
  carried.set_current(vx, vy);
  const double dt = 1e-3;
  for (int k = 1; k <= 8000; ++k) {
    still.step(dt, testing::travelling_wave_joint_angles(k * dt));
    carried.step(dt, testing::travelling_wave_joint_angles(k * dt));
    if (k % 1000 == 0) {
      const double t = k * dt;
      EXPECT_NEAR(carried.pose().x, still.pose().x + vx * t, 1e-9) << t;
      EXPECT_NEAR(carried.pose().y, still.pose().y + vy * t, 1e-9) << t;
      EXPECT_NEAR(carried.pose().theta, still.pose().theta, 1e-12) << t;
    }
  }
  EXPECT_LT(still.pose().x, -0.5);  // it did swim
}

TEST(SimulatedEel, ACurrentKeepsTheGroundVelocityAtTheSwitchAndThenCarriesTheBody) {
  const std::vector<double> r{0.0, 0.0, 0.0, 0.0};
  SimulatedEel eel(default_plant_parameters(), r);
  const double dt = 1e-3;
  auto velocity = [&](double& vx, double& vy) {
    const BodyPose a = eel.pose();
    eel.step(dt, r);
    const BodyPose b = eel.pose();
    vx = (b.x - a.x) / dt;
    vy = (b.y - a.y) / dt;
  };
  double vx = 1, vy = 1;
  eel.set_current(0.2, 0.1);
  velocity(vx, vy);  // right after the switch: still (nearly) at rest over the ground
  EXPECT_LT(std::hypot(vx, vy), 0.2 * 0.01);
  for (int k = 0; k < 300000; ++k) eel.step(dt, r);  // 300 s: drag pulls it to the water's speed
  velocity(vx, vy);
  EXPECT_NEAR(vx, 0.2, 2e-3);
  EXPECT_NEAR(vy, 0.1, 2e-3);
  EXPECT_NEAR(eel.pose().theta, 0.0, 1e-9);  // a straight symmetric body feels no torque
  EXPECT_GT(eel.pose().x, 0.2 * 250);
  eel.set_current(0.0, 0.0);  // back to still water: it glides to rest, keeping its place
  const BodyPose before = eel.pose();
  for (int k = 0; k < 300000; ++k) eel.step(dt, r);
  velocity(vx, vy);
  EXPECT_LT(std::hypot(vx, vy), 2e-3);
  EXPECT_GT(eel.pose().x, before.x);
}

TEST(SimulatedEel, APushWithoutDragIsConservedMomentum) {
  model::EelParameters p = default_plant_parameters();
  p.mu_perp = p.mu_par = 0.0;
  const std::vector<double> r{0.0, 0.0, 0.0, 0.0};
  SimulatedEel eel(p, r);
  const double mass = p.n_links * p.mass;
  eel.push(2.0 * mass, -1.0 * mass, 0.0);  // 2 and -1 body lengths per time unit
  for (int k = 0; k < 1000; ++k) eel.step(1e-3, r);
  EXPECT_NEAR(eel.pose().x, 2.0, 1e-9);
  EXPECT_NEAR(eel.pose().y, -1.0, 1e-9);
  EXPECT_NEAR(eel.pose().theta, 0.0, 1e-12);
  // An angular impulse spins it at J_yaw / J_total (about the middle link's centre).
  SimulatedEel spin(p, r);
  const auto poses = model::link_poses_in_body_frame(p, r.data());
  const double j_total = model::locked_inertia(p, poses).j_total;
  spin.push(0.0, 0.0, 0.5 * j_total);
  for (int k = 0; k < 1000; ++k) spin.step(1e-3, r);
  EXPECT_NEAR(spin.pose().theta, 0.5, 1e-9);
  EXPECT_NEAR(spin.pose().x, 0.0, 1e-9);
}

TEST(SimulatedEel, NonFiniteDisturbancesAreRefused) {
  SimulatedEel eel(default_plant_parameters(), std::vector<double>{0.0, 0.0, 0.0, 0.0});
  EXPECT_THROW(eel.set_current(NAN, 0.0), std::invalid_argument);
  EXPECT_THROW(eel.push(0.0, INFINITY, 0.0), std::invalid_argument);
  EXPECT_EQ(eel.current()[0], 0.0);
}

// The driver integrates its body in model time: a robot whose model time unit is 2 s glides in
// 2 s of run time what a 1 s unit glides in 1 s (no joint motion: only the momentum's decay
// depends on time, so the scale shows undiluted).
TEST(SimulatedJointDriver, TheBodyIsIntegratedInModelTime) {
  auto glide = [](double seconds_per_unit, can::Nanoseconds run) {
    SteppedClock clock;
    can::VirtualCanBus bus(clock);
    auto channel = bus.open("sim");
    SimulatedJointDriverConfig c;
    c.seconds_per_unit = seconds_per_unit;
    SimulatedJointDriver d(*channel, clock, c);
    d.body().push(5.0, 0.0, 0.0);
    d.run_for(clock, run);
    return d.body_pose().x;
  };
  using namespace std::chrono_literals;
  const double unit = glide(1.0, 1s), scaled = glide(2.0, 2s), wrong = glide(1.0, 2s);
  EXPECT_GT(unit, 0.1);
  EXPECT_NEAR(scaled, unit, 1e-9);
  EXPECT_GT(wrong - unit, 0.05) << "the glide must depend on time for this test to mean anything";
  SimulatedJointDriverConfig bad;
  bad.seconds_per_unit = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

// The body step of the simulated driver (sim.physics_period_s): RK4 steps of h with the joints
// moving linearly between their positions at the step's ends converge in h^2 (the input's
// linear interpolation; RK4's own error is h^4), and 5 ms, the default, stays within 3e-6 of
// 1 ms over a travelling-wave period.
TEST(SimulatedEel, TheBodyStepConvergesInItsSquare) {
  auto swim = [&](int ms) {  // to 6.28 s, a whole number of steps of every size
    SimulatedEel eel(default_plant_parameters(), testing::travelling_wave_joint_angles(0.0));
    const double h = ms * 1e-3;
    const int steps = 6280 / ms;
    for (int k = 1; k <= steps; ++k) eel.step(h, testing::travelling_wave_joint_angles(k * h));
    return eel.pose();
  };
  const BodyPose fine = swim(1);
  auto error = [&](int ms) {
    const BodyPose p = swim(ms);
    return std::hypot(p.x - fine.x, p.y - fine.y) + std::abs(p.theta - fine.theta);
  };
  const double e5 = error(5), e10 = error(10), e20 = error(20);
  EXPECT_LT(e5, 3e-6);  // measured 1.8e-6 m (plus rad) in a 1.9 m swim
  EXPECT_GT(e5, 0.0);
  EXPECT_NEAR(e20 / e10, 4.0, 0.6) << e10 << " " << e20;
  EXPECT_NEAR(e10 / e5, 4.0, 0.6) << e5 << " " << e10;
}

// The driver advances the body every servo_steps_per_body_step servo periods, by all of them.
TEST(SimulatedJointDriver, TheBodyStepsEveryNthServoPeriod) {
  using namespace std::chrono_literals;
  SteppedClock clock;
  can::VirtualCanBus bus(clock);
  auto channel = bus.open("sim");
  SimulatedJointDriverConfig c;
  c.servo_steps_per_body_step = 5;
  SimulatedJointDriver d(*channel, clock, c);
  d.body().push(5.0, 0.0, 0.0);
  SimulatedEel direct(c.body, std::vector<double>(4, 0.0));
  direct.push(5.0, 0.0, 0.0);
  d.run_for(clock, 4ms);
  EXPECT_EQ(d.body_pose().x, 0.0) << "four servo periods: the body has not been stepped";
  d.run_for(clock, 1ms);
  direct.step(5e-3, std::vector<double>(4, 0.0));
  EXPECT_GT(d.body_pose().x, 0.0);
  EXPECT_DOUBLE_EQ(d.body_pose().x, direct.pose().x);
  SimulatedJointDriverConfig bad;
  bad.servo_steps_per_body_step = 0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
}

TEST(SimulatedEel, WrongJointCountIsRefused) {
  EXPECT_THROW(SimulatedEel(default_plant_parameters(), std::vector<double>{0.0}),
               std::invalid_argument);
}

// The servo steps per body step of a physics period (the robot file's sim.physics_period_s,
// `anguilla sim --servo-period-us`): the nearest whole number, 1 to the driver's limit.
TEST(SimulatedJointDriverConfig, ServoStepsOfAPhysicsPeriod) {
  using C = SimulatedJointDriverConfig;
  EXPECT_EQ(C::servo_steps_for(0.005, 0.001), 5);
  EXPECT_EQ(C::servo_steps_for(0.005, 10e-6), 500);
  EXPECT_EQ(C::servo_steps_for(0.005, 0.0010005), 5);  // rounded to the nearest
  EXPECT_EQ(C::servo_steps_for(0.0005, 0.001), 1);     // shorter than a servo period
  EXPECT_EQ(C::servo_steps_for(1.0, 10e-6), C::kMaxServoStepsPerBodyStep);
  EXPECT_EQ(C::servo_steps_for(std::nan(""), 0.001), 1);
}

}  // namespace
}  // namespace anguilla::sim
