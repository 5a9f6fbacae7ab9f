// Every state Anguilla reports is the exact solution of the model's ODE to 1e-7, and a solved
// gait meets its target on the exact dynamics: checked against an independent integrator, the
// adaptive step-doubling RK4 at 1e-12 (model/integrators.h), for the three primitives and
// targets in the run-time range, from rest and from a moving start state.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait.h"
#include "runtime/gait/gait_flow.h"
#include "runtime/gait/plain_paper_method.h"
#include "runtime/gait/primitive.h"
#include "tests/support/run_time_targets.h"

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;

// The exact end state: the adaptive reference at abs/rel 1e-12 (its own error ~1e-11 here).
Eigen::VectorXd exact_end(const Gait& gait, const Eigen::VectorXd& z0, int periods = 1) {
  SimulationOptions reference;
  reference.adaptive = true;
  reference.periods = periods;
  return simulate_gait(kReel, gait, z0, reference);
}

double max_abs(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return BasisSolver::state_error(a, b).cwiseAbs().maxCoeff();
}

using Target = testing::RunTimeTarget;

Eigen::VectorXd moving_start(Primitive primitive) { return testing::moving_start(kReel, primitive); }

std::string name_of(const Target& t) {
  return fmt::format("{} {} {}", to_string(t.primitive), t.amount, t.moving ? "moving" : "rest");
}

class Exactness : public ::testing::TestWithParam<Target> {};

TEST_P(Exactness, SolvedGaitMeetsItsTargetOnTheExactDynamics) {
  const Target& t = GetParam();
  const PrimitiveRequest request = testing::request_for(kReel, t);
  const PrimitiveProblem problem = make_primitive_problem(kReel, request);
  SolveOptions options;
  options.weights = problem.weights;
  BasisSolver solver(kReel, problem.wave.gait.basis, options);
  const SolveReport report = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
  ASSERT_TRUE(report.success) << name_of(t) << ": " << report.message;
  const Gait gait{problem.wave.gait.basis, kReel.shape_dim(), report.alpha};
  const Eigen::VectorXd exact = exact_end(gait, problem.z0);
  // The reported end state (gait solve's zT) is the exact one to 1e-7...
  EXPECT_LT(max_abs(report.end_state, exact), 1e-7) << name_of(t);
  // ... and so is what `gait simulate` reports for the gait.
  EXPECT_LT(max_abs(simulate_gait(kReel, gait, problem.z0), exact), 1e-7) << name_of(t);
  // The target is met on the exact dynamics, to the tolerance asked.
  const double true_error =
      options.weights.cwiseProduct(BasisSolver::state_error(exact, problem.z_target)).norm();
  EXPECT_LE(true_error, options.tolerance) << name_of(t);
  EXPECT_LE(report.model_error, 1e-7) << name_of(t);
}

INSTANTIATE_TEST_SUITE_P(
    RunTimeTargets, Exactness,
    ::testing::ValuesIn(testing::kRunTimeTargets),
    [](const ::testing::TestParamInfo<Target>& info) {
      std::string s = name_of(info.param);
      for (char& c : s)
        if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
      return s;
    });

// `gait wave`'s z(T) of every primitive's wave, from rest and from a moving start, over one
// and three periods: the exact end state to 1e-7.
TEST(Exactness, WaveEndStatesAreExact) {
  for (Primitive p : {Primitive::kForward, Primitive::kTurn, Primitive::kParallel}) {
    const TravellingWave wave = travelling_wave(kReel, p, 5, kPaperPeriod);
    for (const Eigen::VectorXd& z0 : {rest_state(kReel, wave.shape0), moving_start(p)}) {
      for (int periods : {1, 3}) {
        SimulationOptions options;
        options.periods = periods;
        EXPECT_LT(max_abs(simulate_gait(kReel, wave.gait, z0, options),
                          exact_end(wave.gait, z0, periods)),
                  1e-7)
            << to_string(p) << " periods " << periods;
      }
    }
  }
}

// The paper's forward problem: the optimum reaches the wave's exact end state to 1e-6 on the
// exact dynamics, with J = 2.90 (the paper's 2.9, at beta = pi/3).
TEST(Exactness, PaperForwardOptimumReachesTheWavesExactEndState) {
  PrimitiveRequest request;
  request.target_from_wave = true;
  const PrimitiveProblem problem = make_primitive_problem(kReel, request);
  const Eigen::VectorXd wave_exact = exact_end(problem.wave.gait, problem.z0);
  EXPECT_LT(max_abs(problem.z_target, wave_exact), 1e-7);  // z_target is the wave's z(T)
  SolveOptions options;
  options.weights = problem.weights;
  BasisSolver solver(kReel, problem.wave.gait.basis, options);
  const SolveReport report = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
  ASSERT_TRUE(report.success) << report.message;
  const Gait optimum{problem.wave.gait.basis, kReel.shape_dim(), report.alpha};
  EXPECT_LT(BasisSolver::state_error(exact_end(optimum, problem.z0), wave_exact).norm(), 1e-6);
  EXPECT_NEAR(report.j, 2.90, 0.005);
  EXPECT_NEAR(problem.wave.gait.cost(), 3.445, 5e-4);
}

// The plain paper method (rk4 at 128 steps, LM at gamma 1e4) stops ~4e-4 from the target and
// its model is ~2e-5 from the exact solution: the loser, kept as the benchmark's yardstick.
TEST(Exactness, PlainPaperMethodIsFarFromExact) {
  PrimitiveRequest request;
  request.target_from_wave = true;
  request.integrator = model::Integrator::kRk4;
  request.steps_per_period = 128;
  const PrimitiveProblem problem = make_primitive_problem(kReel, request);
  const Eigen::VectorXd wave_exact = exact_end(problem.wave.gait, problem.z0);
  EXPECT_GT(max_abs(problem.z_target, wave_exact), 1e-6);  // rk4's z(T) is not the exact one
  EXPECT_LT(max_abs(problem.z_target, wave_exact), 1e-4);
  const PlainResult plain = solve_plain_paper_method(kReel, problem.wave.gait.basis, problem.z0,
                                                     problem.z_target, problem.wave.gait.alpha);
  EXPECT_GT(plain.terminal_error, 5e-5);
  EXPECT_LT(plain.terminal_error, 2e-3);
  EXPECT_NEAR(plain.j, 2.90, 0.01);
  // Its result re-simulated exactly misses the wave's exact end state by more than 1e-5.
  const Gait g{problem.wave.gait.basis, kReel.shape_dim(), plain.alpha};
  EXPECT_GT(BasisSolver::state_error(exact_end(g, problem.z0), wave_exact).norm(), 1e-5);
}

// Error per cost, the measurement that picked rk8 (docs/design.md "Exact to the dynamics"): on the
// forward wave rk8 at 64 steps (768 evaluations) is >100x closer to the exact end state than
// rk4 at 256 (1024) and than rk6 at 128 (896); rk4 at 128 steps (the earlier default) is 1e-5 off.
TEST(Exactness, Rk8BeatsRk4AndRk6PerEvaluation) {
  const TravellingWave wave = travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod);
  const Eigen::VectorXd z0 = rest_state(kReel, wave.shape0);
  const Eigen::VectorXd exact = exact_end(wave.gait, z0);
  auto error = [&](model::Integrator m, int steps) {
    const GaitFlow flow(kReel, wave.gait.basis, 1, steps, m);
    return max_abs(flow.end_state(wave.gait.alpha, z0), exact);
  };
  const double rk8 = error(model::Integrator::kRk8, 64);
  EXPECT_LT(rk8, 2e-8);
  EXPECT_LT(100 * rk8, error(model::Integrator::kRk4, 256));
  EXPECT_LT(30 * rk8, error(model::Integrator::kRk6, 128));
  EXPECT_GT(error(model::Integrator::kRk4, 128), 5e-6);
}

}  // namespace
}  // namespace anguilla::gait
