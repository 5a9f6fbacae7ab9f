// The estimator's propagation: against an independent plant (drivers/sim SimulatedEel with
// quadratic drag, driven by a travelling wave's joint motion at 200 Hz), against the
// adaptive integrator, conservation with zero drag, the drift without fixes against the
// filter's own propagated joint noise, the covariance's growth and transition, and bad input.
#include "runtime/estimate/state_estimator.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"
#include "tests/support/estimator_run.h"
#include "tests/support/swim_scenario.h"

namespace anguilla::estimate {
namespace {

// "quadratic", "linear": readable names of the parameterised tests.
std::string drag_law_name(const ::testing::TestParamInfo<model::DragLaw>& info) {
  return std::string(model::to_string(info.param));
}

using testing::run_estimator;
using testing::SwimScenario;
using testing::SwimScenarioOptions;
constexpr double kPeriod = 6.283185307179586;  // REEL II's gait period T = 2 pi [T]
const Eigen::MatrixXd kExactStart = Eigen::MatrixXd::Zero(6, 6);

EstimatorOptions quiet_options(model::DragLaw drag) {
  EstimatorOptions o;
  o.drag = drag;
  o.pose_process_noise = 0.0;
  o.momentum_process_noise = 0.0;
  o.joint_angle_std = 0.0;
  return o;
}

// Consistency law: with the plant's drag law and exact joints the estimator integrates the
// plant's equations with the plant's step. The one difference is the held input: the plant
// holds the mean velocity (r_k - r_k-1) / dt, the estimator (u(t_k-1) + u(t_k)) / 2; for the
// first-harmonic wave they differ by (w dt)^2 / 12 = 2.1e-6 of u. Over ten periods (a path
// of ~12.5 L) that is ~2.6e-5 L; measured 4.4e-5 (quadratic), bound 1e-4.
class ConsistencyLaw : public ::testing::TestWithParam<model::DragLaw> {};

TEST_P(ConsistencyLaw, FollowsThePlantWithTheSameDrag) {
  SwimScenarioOptions scenario;
  scenario.plant.drag = GetParam();
  const auto run = run_estimator(scenario, quiet_options(GetParam()), 10.0);
  double worst_position = 0.0, worst_heading = 0.0;
  for (const auto& s : run.samples) {
    worst_position = std::max(worst_position, s.position_error.norm());
    worst_heading = std::max(worst_heading, std::abs(s.heading_error));
  }
  std::printf(
      "[ consistency %s ] ten periods: |position error| <= %.3g L, heading <= %.3g rad"
      " (swum %.2f L)\n",
      model::to_string(GetParam()), worst_position, worst_heading, std::abs(run.final_truth[0]));
  EXPECT_GT(std::abs(run.final_truth[0]), 5.0);  // it swam: the comparison means something
  EXPECT_LT(worst_position, 1e-4);
  EXPECT_LT(worst_heading, 1e-4);
  EXPECT_LT((run.final_state - run.final_truth).segment<3>(3).norm(), 1e-4);  // momentum
}

INSTANTIATE_TEST_SUITE_P(BothDragLaws, ConsistencyLaw,
                         ::testing::Values(model::DragLaw::kQuadratic, model::DragLaw::kLinear),
                         drag_law_name);

// One RK4 step per control period: against the adaptive integrator (1e-12) over the same held
// inputs (u_hold = mean of the two velocity samples, the shape reset to the measured one after
// each interval), one period. Stable and accurate at 200 Hz, and fourth order: the error falls
// ~16x when the period halves.
double rk4_error_against_adaptive(double control_period) {
  SwimScenarioOptions scenario;
  scenario.control_period = control_period;
  SwimScenario swim(scenario);
  const model::EelParameters params = scenario.plant;
  StateEstimator est(params, quiet_options(params.drag));
  est.reset(0.0, swim.initial_state());
  model::StateVector<double> z = swim.initial_state();
  Eigen::VectorXd u_prev = swim.measured_velocities();
  const int n = swim.steps_for(1.0);
  for (int k = 0; k < n; ++k) {
    const double t0 = swim.time();
    swim.step();
    const Eigen::VectorXd u_hold =
        k == 0 ? swim.measured_velocities() : 0.5 * (u_prev + swim.measured_velocities());
    u_prev = swim.measured_velocities();
    const auto rhs = [&](double, const model::StateVector<double>& x,
                         model::StateVector<double>& xdot) {
      model::state_derivative(params, x.data(), u_hold.data(), xdot.data());
    };
    z = model::integrate_adaptive(rhs, z, t0, swim.time());
    z.tail(4) = swim.measured_angles();
    est.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
  }
  return (est.state() - Eigen::VectorXd(z)).head<6>().norm();
}

TEST(StateEstimatorPropagation, OneRk4StepPerControlPeriodIsAccurateAndFourthOrder) {
  const double e200 = rk4_error_against_adaptive(0.005);
  const double e100 = rk4_error_against_adaptive(0.010);
  std::printf("[ rk4 ] one period: error %.3g at 200 Hz, %.3g at 100 Hz (ratio %.1f)\n", e200, e100,
              e100 / e200);
  EXPECT_LT(e200, 1e-8);
  EXPECT_GT(e100 / e200, 10.0);  // fourth order: 16
  EXPECT_LT(e100 / e200, 24.0);
}

// Zero drag: the world momentum (P_x, P_y, L) of the estimate is conserved while the joints
// swim, from a state that carries momentum (rounding and RK4's 1e-12 per step only).
TEST(StateEstimatorPropagation, ZeroDragConservesWorldMomentum) {
  SwimScenarioOptions scenario;
  scenario.plant.mu_par = 0.0;
  scenario.plant.mu_perp = 0.0;
  SwimScenario swim(scenario);
  StateEstimator est(scenario.plant, quiet_options(model::DragLaw::kQuadratic));
  Eigen::VectorXd z0 = swim.initial_state();
  z0.segment<3>(3) << 0.3, -0.2, 0.15;
  est.reset(0.0, z0);
  const Eigen::Vector3d w0 = model::world_momentum(z0.data());
  double worst = 0.0;
  for (int k = 0; k < swim.steps_for(10.0); ++k) {
    swim.step();
    est.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
    const Eigen::VectorXd z = est.state();
    worst = std::max(worst, (model::world_momentum(z.data()) - w0).norm());
  }
  std::printf("[ zero drag ] world momentum drift over ten periods: %.3g\n", worst);
  EXPECT_GT(est.state().head<2>().norm(), 1.0);  // it moved
  EXPECT_LT(worst, 1e-9);
}

// Without fixes the drift is the joint noise propagated through the dynamics. With Q = 0 the
// filter's covariance is exactly the first-order propagation of the encoder noise (the
// G diag(sigma^2) G^T term), so the bound is derived, not tuned: over 8 seeds the summed
// position NEES of the final drift (16 dof) must lie in chi-square's two-sided 99.8%
// interval [3.94, 39.25]. Too small a covariance (noise ignored) fails above, a covariance
// much too large fails below. Velocity noise 3e-3 rad/T (0.6% of the wave's 0.52 rad/T) keeps
// the response linear; at 1e-2 the quadratic drag rectifies the noise into a speed bias
// (NEES per dof 2.2 over 32 seeds, 10 at 3e-2), which Q has to cover.
TEST(StateEstimatorDrift, DriftWithoutFixesIsThePropagatedJointNoise) {
  EstimatorOptions options = quiet_options(model::DragLaw::kQuadratic);
  options.joint_angle_std = 1e-3;
  options.joint_velocity_std = 3e-3;
  double nees_sum = 0.0;
  for (int seed = 1; seed <= 8; ++seed) {
    SwimScenarioOptions scenario;
    scenario.angle_noise = 1e-3;
    scenario.velocity_noise = 3e-3;
    scenario.seed = static_cast<std::uint64_t>(seed);
    const auto run = run_estimator(scenario, options, 10.0, std::nullopt, kExactStart);
    const auto& last = run.samples.back();
    nees_sum += last.position_nees;
    std::printf(
        "[ drift ] seed %d: ten periods, drift %.4f L (filter sigma x %.4f, y %.4f),"
        " heading %.4f rad (sigma %.4f)\n",
        seed, last.position_error.norm(), std::sqrt(last.position_covariance(0, 0)),
        std::sqrt(last.position_covariance(1, 1)), last.heading_error,
        std::sqrt(last.heading_variance));
    EXPECT_EQ(run.counts.fixes_applied, 0u);
  }
  std::printf("[ drift ] summed NEES over 8 seeds: %.2f (16 dof, expect 16)\n", nees_sum);
  EXPECT_GT(nees_sum, 3.94);
  EXPECT_LT(nees_sum, 39.25);
}

// The defaults (Q for model error, the default start covariance): the drift is printed and lies
// within 3 sigma of the filter's own covariance. The linear planning model against the
// quadratic plant drifts far more (the drag law the options name is the one used).
TEST(StateEstimatorDrift, DefaultOptionsDriftIsWithinTheFilterCovariance) {
  SwimScenarioOptions scenario;
  scenario.angle_noise = 1e-3;
  scenario.velocity_noise = 1e-2;
  const auto matched = run_estimator(scenario, EstimatorOptions{}, 10.0);
  EstimatorOptions linear;
  linear.drag = model::DragLaw::kLinear;
  const auto mismatched = run_estimator(scenario, linear, 10.0);
  const auto& m = matched.samples.back();
  const double sigma = std::sqrt(m.position_covariance.trace());
  std::printf(
      "[ drift ] defaults, ten periods: %.4f L (filter sigma %.4f); linear drag model:"
      " %.3f L (sigma %.4f)\n",
      m.position_error.norm(), sigma, mismatched.samples.back().position_error.norm(),
      std::sqrt(mismatched.samples.back().position_covariance.trace()));
  EXPECT_LT(m.position_error.norm(), 3.0 * sigma);
  EXPECT_LT(m.position_error.norm(), 0.01 * std::abs(matched.final_truth[0]));  // 1% of path
  EXPECT_GT(mismatched.samples.back().position_error.norm(), 10.0 * m.position_error.norm());
}

// Without fixes the position and heading variances never shrink (no information arrives).
TEST(StateEstimatorDrift, CovarianceGrowsMonotonicallyWithoutFixes) {
  SwimScenarioOptions scenario;
  scenario.angle_noise = 1e-3;
  scenario.velocity_noise = 1e-2;
  EstimatorOptions options;
  options.joint_velocity_std = 1e-2;
  double previous_position = 0.0, previous_heading = 0.0;
  int shrinks = 0;
  const auto run = run_estimator(scenario, options, 10.0, std::nullopt, std::nullopt,
                                 [&](int, StateEstimator& est, SwimScenario&) {
                                   const Eigen::MatrixXd p = est.covariance();
                                   const double position = p(0, 0) + p(1, 1);
                                   if (position < previous_position || p(2, 2) < previous_heading)
                                     ++shrinks;
                                   previous_position = position;
                                   previous_heading = p(2, 2);
                                 });
  EXPECT_EQ(shrinks, 0);
  EXPECT_GT(previous_position,
            10.0 * 2.0 * StateEstimator::kInitialPoseStd * StateEstimator::kInitialPoseStd);
  EXPECT_EQ(run.counts.propagations, static_cast<std::uint64_t>(run.samples.size()));
}

// The covariance transition against finite differences of the step itself: with Q = 0 and a
// tiny start covariance eps^2 I, one propagate gives P1 = eps^2 Phi Phi^T; Phi's columns are
// the step's derivatives d(g, p)_1 / d(g, p)_0, computed here by central differences of the
// estimator's own state. Phi = I + A h + (A h)^2 / 2 with A at the step's start misses
// O((A h)^3) and the change of A over the step, O(h^2): measured 5e-5 (quadratic), 1.4e-4
// (linear). Bound 3e-4; Phi = I (a covariance blind to the dynamics), a wrong column or a
// transposed Phi are off by ~|A h| (0.04-0.1, printed).
class Transition : public ::testing::TestWithParam<model::DragLaw> {};

TEST_P(Transition, MatchesFiniteDifferencesOfTheStep) {
  SwimScenarioOptions scenario;
  SwimScenario swim(scenario);
  for (int k = 0; k < 300; ++k) swim.step();  // mid-stroke, moving: drag slopes are not zero
  const EstimatorOptions options = quiet_options(GetParam());
  Eigen::VectorXd z0 = swim.true_state();
  const double t0 = swim.time();
  const Eigen::VectorXd u0 = swim.measured_velocities();
  swim.step();
  // (state, covariance) after the step from z with start covariance p0.
  auto step_from = [&](const Eigen::VectorXd& z, const Eigen::MatrixXd& p0) {
    StateEstimator est(scenario.plant, options);
    est.reset(t0, z, p0);
    est.propagate(t0, z.tail(4), u0);  // velocity sample at t0: the step holds the mean
    est.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
    return std::make_pair(est.state(), est.covariance());
  };
  const double eps = 1e-6;
  const auto [z1, p1] = step_from(z0, eps * eps * Eigen::MatrixXd::Identity(6, 6));
  Eigen::MatrixXd phi(6, 6);
  const double h = 1e-6;
  for (int j = 0; j < 6; ++j) {
    Eigen::VectorXd plus = z0, minus = z0;
    plus[j] += h;
    minus[j] -= h;
    phi.col(j) =
        (step_from(plus, kExactStart).first - step_from(minus, kExactStart).first).head<6>() /
        (2.0 * h);
  }
  const Eigen::MatrixXd expected = phi * phi.transpose();
  const Eigen::MatrixXd got = p1.topLeftCorner<6, 6>() / (eps * eps);
  const double err = (got - expected).cwiseAbs().maxCoeff();
  std::printf("[ transition %s ] max |P1/eps^2 - J J^T| = %.3g (|J J^T| = %.3g)\n",
              model::to_string(GetParam()), err, expected.cwiseAbs().maxCoeff());
  Eigen::MatrixXd f_z, f_u;
  Eigen::VectorXd zdot(10);
  const Eigen::VectorXd u_hold = 0.5 * (u0 + swim.measured_velocities());
  model::EelParameters model_params = scenario.plant;
  model_params.drag = GetParam();
  model::state_derivative_and_jacobians(model_params, z0.data(), u_hold.data(), zdot.data(), &f_z,
                                        &f_u);
  const Eigen::MatrixXd ah = f_z.topLeftCorner(6, 6) * swim.control_period();
  const double first_order = ah.cwiseAbs().maxCoeff();
  std::printf("[ transition ] |A h| = %.3g\n", first_order);
  EXPECT_LT(err, 3e-4);
  EXPECT_GT(first_order, 10.0 * 3e-4);  // the bound does separate a right Phi from a wrong one
  EXPECT_GT((phi - Eigen::MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-3);  // not trivial
}

INSTANTIATE_TEST_SUITE_P(BothDragLaws, Transition,
                         ::testing::Values(model::DragLaw::kQuadratic, model::DragLaw::kLinear),
                         drag_law_name);

// A stalled loop: one propagate over 0.5 T is split into RK4 steps of at most kMaxStep; with
// a constant joint velocity it equals 25 propagate() calls of 0.02 T (both integrate the
// same steps; the shape moves exactly linearly).
TEST(StateEstimatorPropagation, LongIntervalIsSplitIntoStableSteps) {
  const model::EelParameters params = sim::default_plant_parameters();
  const EstimatorOptions options = quiet_options(params.drag);
  const Eigen::VectorXd u = Eigen::Vector4d(0.4, -0.3, 0.5, 0.2);
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(10);
  z0.segment<3>(3) << 0.5, -0.4, 0.2;
  StateEstimator once(params, options), many(params, options);
  once.reset(0.0, z0);
  many.reset(0.0, z0);
  once.propagate(0.0, z0.tail(4), u);
  many.propagate(0.0, z0.tail(4), u);
  once.propagate(0.5, z0.tail(4) + 0.5 * u, u);
  for (int k = 1; k <= 25; ++k) many.propagate(0.02 * k, z0.tail(4) + 0.02 * k * u, u);
  EXPECT_FALSE(once.diverged());
  EXPECT_LT((once.state() - many.state()).norm(), 1e-12);
  EXPECT_LT((once.covariance() - many.covariance()).norm(), 1e-12);
}

// The same instant again: a fresher measurement of the shape, nothing moves.
TEST(StateEstimatorPropagation, SameTimeReplacesTheShapeOnly) {
  const model::EelParameters params;
  StateEstimator est(params, EstimatorOptions{});
  est.reset(1.0, Eigen::VectorXd::Zero(10));
  const Eigen::VectorXd r = Eigen::Vector4d(0.1, 0.2, -0.1, 0.3);
  est.propagate(1.0, r, Eigen::Vector4d::Zero());
  EXPECT_EQ(est.time(), 1.0);
  EXPECT_EQ(est.state().head<6>(), Eigen::VectorXd::Zero(6));
  EXPECT_EQ(est.state().tail<4>(), r);
  const Eigen::MatrixXd c = est.covariance();
  EXPECT_DOUBLE_EQ(c(6, 6), 1e-6);  // the shape block: joint_angle_std^2
  EXPECT_EQ(c(0, 6), 0.0);
  EXPECT_EQ(est.counts().propagations, 1u);
}

TEST(StateEstimatorHealth, DivergedOnNanAndOnCovarianceBlowUp) {
  const model::EelParameters params;
  StateEstimator est(params, EstimatorOptions{});
  est.reset(0.0, Eigen::VectorXd::Zero(10));
  est.propagate(0.005, Eigen::VectorXd::Zero(4), Eigen::Vector4d::Constant(0.1));
  EXPECT_FALSE(est.diverged());
  // Finite but absurd joint velocities overflow the quadratic drag: the state turns NaN.
  est.propagate(0.010, Eigen::VectorXd::Zero(4), Eigen::Vector4d::Constant(1e200));
  EXPECT_TRUE(est.diverged());

  EstimatorOptions noisy;
  noisy.momentum_process_noise = 1e9;  // trace grows by ~3e9 per T, above 1e6 within 1e-3 T
  StateEstimator blow(params, noisy);
  blow.reset(0.0, Eigen::VectorXd::Zero(10));
  EXPECT_FALSE(blow.diverged());
  blow.propagate(0.005, Eigen::VectorXd::Zero(4), Eigen::VectorXd::Zero(4));
  EXPECT_TRUE(blow.state().allFinite());
  EXPECT_TRUE(blow.diverged());
}

// Every bad input is refused with a message naming it.
void expect_invalid(const std::function<void()>& f, const std::string& names) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one naming " << names;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(names), std::string::npos) << e.what();
  }
}

TEST(StateEstimatorInput, BadInputIsRefusedNamingTheValue) {
  const model::EelParameters params;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  StateEstimator est(params, EstimatorOptions{});
  est.reset(1.0, Eigen::VectorXd::Zero(10));
  const Eigen::VectorXd r = Eigen::VectorXd::Zero(4), u = Eigen::VectorXd::Zero(4);
  expect_invalid([&] { est.propagate(1.1, Eigen::VectorXd::Zero(3), u); }, "joint angles r has 3");
  expect_invalid([&] { est.propagate(1.1, r, Eigen::VectorXd::Zero(5)); }, "velocities u has 5");
  Eigen::VectorXd bad = r;
  bad[2] = nan;
  expect_invalid([&] { est.propagate(1.1, bad, u); }, "joint angle r[2] = nan");
  bad = u;
  bad[3] = std::numeric_limits<double>::infinity();
  expect_invalid([&] { est.propagate(1.1, r, bad); }, "joint velocity u[3] = inf");
  expect_invalid([&] { est.propagate(0.9, r, u); }, "propagate time 0.9 is before");
  expect_invalid([&] { est.propagate(nan, r, u); }, "propagate time nan");
  EXPECT_EQ(est.counts().propagations, 0u);  // refused calls change nothing
  EXPECT_EQ(est.time(), 1.0);

  expect_invalid([&] { est.reset(0.0, Eigen::VectorXd::Zero(9)); }, "z0 has 9");
  Eigen::VectorXd z = Eigen::VectorXd::Zero(10);
  z[4] = nan;
  expect_invalid([&] { est.reset(0.0, z); }, "z0[4] = nan");
  expect_invalid([&] { est.reset(nan, Eigen::VectorXd::Zero(10)); }, "reset time nan");
  expect_invalid(
      [&] { est.reset(0.0, Eigen::VectorXd::Zero(10), Eigen::MatrixXd::Identity(10, 10)); },
      "p0 is 10 x 10");
  Eigen::MatrixXd p0 = Eigen::MatrixXd::Identity(6, 6);
  p0(1, 2) = 0.5;
  expect_invalid([&] { est.reset(0.0, Eigen::VectorXd::Zero(10), p0); }, "not symmetric");
  p0 = Eigen::MatrixXd::Identity(6, 6);
  p0(3, 3) = -1.0;
  expect_invalid([&] { est.reset(0.0, Eigen::VectorXd::Zero(10), p0); }, "eigenvalue -1");
  p0(3, 3) = nan;
  expect_invalid([&] { est.reset(0.0, Eigen::VectorXd::Zero(10), p0); }, "p0(3, 3) = nan");

  auto with = [](auto edit) {
    EstimatorOptions o;
    edit(o);
    return o;
  };
  expect_invalid([&] { StateEstimator(params, with([](auto& o) { o.fix_position_std = 0.0; })); },
                 "fix_position_std = 0");
  expect_invalid([&] { StateEstimator(params, with([](auto& o) { o.history = -1.0; })); },
                 "history = -1");
  expect_invalid(
      [&] {
        StateEstimator(params, with([](auto& o) {
                         o.momentum_process_noise = std::numeric_limits<double>::quiet_NaN();
                       }));
      },
      "momentum_process_noise = nan");
  expect_invalid([&] { StateEstimator(params, with([](auto& o) { o.outlier_gate = 0.0; })); },
                 "outlier_gate = 0");
  expect_invalid(
      [&] { StateEstimator(params, with([](auto& o) { o.joint_velocity_std = -0.1; })); },
      "joint_velocity_std = -0.1");
  model::EelParameters two_links;
  two_links.n_links = 2;
  expect_invalid([&] { StateEstimator(two_links, EstimatorOptions{}); }, "n_links = 2");
}

}  // namespace
}  // namespace anguilla::estimate
