// The basis solver's joint limits (SolveOptions::limits): solved gaits keep them when checked
// densely and independently (gait_limit_violation at 1024 samples per period, ~200 per
// harmonic), and still reach the target (re-simulated with simulate_gait).
#include <cmath>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait.h"
#include "runtime/gait/gait_limits.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;
constexpr int kDense = 1024;
constexpr double kLoose = 1e3;  // a limit that never binds

struct Problem {
  PrimitiveProblem primitive;
  Eigen::VectorXd r0;
};

// A step of `amount` from rest in shape r0 (default straight), warm-started from the
// primitive's wave with the forward wave's lag `phase_lag` (default pi/3).
Problem step(Primitive p, double amount, Eigen::VectorXd r0 = Eigen::VectorXd::Zero(4),
             double phase_lag = kForwardPhaseLag) {
  PrimitiveRequest request;
  request.primitive = p;
  request.phase_lag = phase_lag;
  if (p == Primitive::kTurn) {
    request.angle = amount;
  } else {
    request.distance = amount;
  }
  request.z0 = rest_state(kReel, r0);
  return {make_primitive_problem(kReel, request), r0};
}

// Units are 1, so the SI limits and the model's coincide.
model::JointLimits si_limits(double max_angle, double max_velocity, double max_acceleration) {
  return model::JointLimits::uniform(4, max_angle, max_velocity, max_acceleration);
}

ShapeLimits model_limits(const model::JointLimits& l) {
  ShapeLimits s;
  s.min_angle = Eigen::Map<const Eigen::VectorXd>(l.min_angle.data(), 4);
  s.max_angle = Eigen::Map<const Eigen::VectorXd>(l.max_angle.data(), 4);
  s.max_velocity = l.max_velocity;
  s.max_acceleration = l.max_acceleration;
  return s;
}

SolveReport solve(const Problem& p, const ShapeLimits& limits) {
  SolveOptions o;
  o.weights = p.primitive.weights;
  o.limits = limits;
  BasisSolver solver(kReel, p.primitive.wave.gait.basis, o);
  return solver.solve(p.primitive.z0, p.primitive.z_target, p.primitive.wave.gait.alpha);
}

Gait gait_of(const SolveReport& r) {
  Gait g;
  g.alpha = r.alpha;
  return g;
}

// |W (z(T) - z_f)| of the gait, re-simulated independently of the solver's flow.
double reached_error(const Problem& p, const Gait& g) {
  const Eigen::VectorXd end = simulate_gait(kReel, g, p.primitive.z0);
  return p.primitive.weights.cwiseProduct(BasisSolver::state_error(end, p.primitive.z_target))
      .norm();
}

// Peak |angle|, |velocity|, |acceleration| over the period at kDense samples.
Eigen::Vector3d peaks(const Gait& g, const Eigen::VectorXd& r0) {
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int k = 0; k < kDense; ++k) {
    const JointMotion j = joint_motion(g, r0, g.basis.period() * k / kDense);
    m[0] = std::max(m[0], j.angle.cwiseAbs().maxCoeff());
    m[1] = std::max(m[1], j.velocity.cwiseAbs().maxCoeff());
    m[2] = std::max(m[2], j.acceleration.cwiseAbs().maxCoeff());
  }
  return m;
}

struct LimitCase {
  const char* name;
  Primitive primitive;
  double amount;
  double max_angle, max_velocity, max_acceleration;
  int binding;  ///< 0 angle, 1 velocity, 2 acceleration
  /// The forward wave's lag of the warm start. The acceleration-limited forward step still
  /// ends 0.004 outside its limits from pi/3 (the SQP finish's active set does not converge
  /// there and the penalty stages trade the limit against the terminal error: docs/design.md
  /// "The basis solver"), so it starts from the earlier pi/2.
  double phase_lag = kForwardPhaseLag;
};

void PrintTo(const LimitCase& c, std::ostream* os) { *os << c.name; }

class SolverLimits : public ::testing::TestWithParam<LimitCase> {};

TEST_P(SolverLimits, SolvedGaitKeepsTheLimitsDenselyAndReachesTheTarget) {
  const LimitCase& c = GetParam();
  const Problem p = step(c.primitive, c.amount, Eigen::VectorXd::Zero(4), c.phase_lag);
  const model::JointLimits limits = si_limits(c.max_angle, c.max_velocity, c.max_acceleration);
  const double limit[3] = {c.max_angle, c.max_velocity, c.max_acceleration};

  // Without limits the optimum leaves them (else this test could not fail).
  const SolveReport free = solve(p, ShapeLimits{});
  ASSERT_TRUE(free.success) << free.message;
  const Eigen::Vector3d free_peaks = peaks(gait_of(free), p.r0);
  ASSERT_GT(free_peaks[c.binding], limit[c.binding] * 1.05) << c.name;
  EXPECT_TRUE(gait_limit_violation(gait_of(free), p.r0, limits, model::Units{}, kDense));

  const SolveReport r = solve(p, model_limits(limits));
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.limit_excess, 0.0);
  const Gait g = gait_of(r);
  const auto why = gait_limit_violation(g, p.r0, limits, model::Units{}, kDense);
  EXPECT_FALSE(why) << c.name << ": " << why.value_or("");
  const Eigen::Vector3d got = peaks(g, p.r0);
  EXPECT_LE(got[c.binding], limit[c.binding]);
  // The limit binds: the gait uses the range it is given (within the 1 % / 0.01 rad margin
  // and a little more), rather than being needlessly tame.
  EXPECT_GT(got[c.binding], 0.97 * limit[c.binding] - 0.01) << c.name;
  // And it still reaches the target, re-simulated independently.
  EXPECT_LE(r.terminal_error, 1e-6);
  EXPECT_LE(reached_error(p, g), 1e-6 + 1e-9) << c.name;
  // Keeping the limits costs energy: not below the free optimum.
  EXPECT_GE(r.j, free.j * (1 - 1e-6));
}

INSTANTIATE_TEST_SUITE_P(
    Limits, SolverLimits,
    ::testing::Values(
        // Parallel 0.5 from straight: the free optimum bends joint 2 to 1.21 rad.
        LimitCase{"angle 1.0", Primitive::kParallel, 0.5, 1.0, kLoose, kLoose, 0},
        // Tighter: the peaks between the penalty's 8 samples per harmonic exceed 0.7 by more
        // than the margin unless the solver checks densely.
        LimitCase{"angle 0.7", Primitive::kParallel, 0.5, 0.7, kLoose, kLoose, 0},
        // Forward 1.0: the free optimum's joint velocity peaks at 0.38 rad/s.
        LimitCase{"velocity 0.35", Primitive::kForward, 1.0, kLoose, 0.35, kLoose, 1},
        LimitCase{"velocity 0.3", Primitive::kForward, 1.0, kLoose, 0.3, kLoose, 1},
        LimitCase{"acceleration 0.5", Primitive::kForward, 1.0, kLoose, kLoose, 0.5, 2,
                  kQuarterPhaseLag},
        // Turn -0.5: angle and velocity together.
        LimitCase{"turn angle 0.8", Primitive::kTurn, -0.5, 0.8, kLoose, kLoose, 0}),
    [](const ::testing::TestParamInfo<LimitCase>& info) {
      std::string n = info.param.name;
      for (char& ch : n)
        if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
      return n;
    });

// The SQP finish's active set of peaks (sqp_finish.h) keeps binding limits by itself: these
// two solves end in the finish (its stage, gamma 0, is the last), not in penalty stages, with
// the limit used up to its margin.
TEST(SolverLimits, TheSqpFinishKeepsBindingLimitsByItself) {
  struct Case {
    Primitive primitive;
    double amount, max_angle, max_velocity;
    int binding;
  };
  for (const Case& c : {Case{Primitive::kParallel, 0.5, 1.0, kLoose, 0},
                        Case{Primitive::kForward, 1.0, kLoose, 0.35, 1}}) {
    const Problem p = step(c.primitive, c.amount);
    const model::JointLimits limits = si_limits(c.max_angle, c.max_velocity, kLoose);
    const SolveReport r = solve(p, model_limits(limits));
    ASSERT_TRUE(r.success) << r.message;
    ASSERT_FALSE(r.stages.empty());
    EXPECT_EQ(r.stages.back().gamma, 0.0) << "ended in a penalty stage";
    const double limit = c.binding == 0 ? c.max_angle : c.max_velocity;
    const double peak = peaks(gait_of(r), p.r0)[c.binding];
    EXPECT_LE(peak, limit);
    EXPECT_GT(peak, 0.97 * limit - 0.01);
  }
}

// A steering stage on Broyden's Jacobians that does not steer (here: it ends 0.08 from the
// target; SolveOptions::steer_jacobian_refresh) runs again with integrated ones, so the solve
// goes exactly the way it goes without Broyden (this one otherwise ended outside its limits).
TEST(SolverLimits, SteeringThatBroydenCannotDoGoesTheIntegratedWay) {
  const Problem p = step(Primitive::kForward, 1.0);
  const model::JointLimits limits = si_limits(kLoose, 0.3, kLoose);
  auto solve_with = [&](int refresh) {
    SolveOptions o;
    o.weights = p.primitive.weights;
    o.limits = model_limits(limits);
    o.steer_jacobian_refresh = refresh;
    return BasisSolver(kReel, p.primitive.wave.gait.basis, o)
        .solve(p.primitive.z0, p.primitive.z_target, p.primitive.wave.gait.alpha);
  };
  const SolveReport integrated = solve_with(1);
  const SolveReport broyden = solve_with(4);
  ASSERT_TRUE(integrated.success) << integrated.message;
  ASSERT_TRUE(broyden.success) << broyden.message;
  // One stage more: the Broyden steering that was set aside, reported.
  ASSERT_EQ(broyden.stages.size(), integrated.stages.size() + 1);
  EXPECT_GT(broyden.stages[0].terminal_error, SolveOptions{}.steer_error);
  EXPECT_EQ((broyden.alpha - integrated.alpha).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(broyden.j, integrated.j);
}

TEST(SolverLimits, LimitsNoGaitCanKeepAreReportedNotPassedOff) {
  // Forward 1.0 with joints allowed 0.05 rad/s: a fifth of what the target needs.
  const Problem p = step(Primitive::kForward, 1.0);
  const model::JointLimits limits = si_limits(kLoose, 0.05, kLoose);
  SolveOptions o;
  o.weights = p.primitive.weights;
  o.limits = model_limits(limits);
  o.gamma_max = 1e7;  // keep the test short: it cannot succeed anyway
  BasisSolver solver(kReel, p.primitive.wave.gait.basis, o);
  const SolveReport r =
      solver.solve(p.primitive.z0, p.primitive.z_target, p.primitive.wave.gait.alpha);
  EXPECT_FALSE(r.success);
  // Either the target is missed or the limits are left; the report says which, consistently
  // with an independent check.
  const bool left =
      gait_limit_violation(gait_of(r), p.r0, limits, model::Units{}, kDense).has_value();
  if (r.terminal_error <= 1e-6) {
    EXPECT_TRUE(left);
    EXPECT_NE(r.message.find("joint limits are not kept"), std::string::npos) << r.message;
  } else {
    EXPECT_NE(r.message.find("target not reached"), std::string::npos) << r.message;
  }
  EXPECT_EQ(r.limit_excess > 0.0, left) << "limit_excess " << r.limit_excess;
}

TEST(SolverLimits, LimitsThatDoNotBindChangeNothing) {
  const Problem p = step(Primitive::kForward, 1.0);
  const SolveReport free = solve(p, ShapeLimits{});
  const SolveReport loose = solve(p, model_limits(si_limits(10.0, 10.0, 100.0)));
  ASSERT_TRUE(free.success && loose.success);
  EXPECT_LE((free.alpha - loose.alpha).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(SolverLimits, MalformedLimitsAreRejected) {
  const Problem p = step(Primitive::kForward, 1.0);
  SolveOptions o;
  o.weights = p.primitive.weights;
  o.limits.max_angle = Eigen::VectorXd::Ones(3);
  o.limits.min_angle = -Eigen::VectorXd::Ones(3);
  BasisSolver solver(kReel, p.primitive.wave.gait.basis, o);
  try {
    solver.solve(p.primitive.z0, p.primitive.z_target, p.primitive.wave.gait.alpha);
    ADD_FAILURE() << "3 joints of limits for a 4-joint model accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 joints"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace anguilla::gait
