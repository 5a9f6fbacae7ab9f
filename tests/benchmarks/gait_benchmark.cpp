// Speed of the gait machinery on the paper problem (REEL II defaults, F = 5, T = 2 pi): the
// integrators' cost per period, the Jacobians, the paper forward solve against the plain
// paper method (runtime/gait/plain_paper_method.h), and a run-time solve (forward 3 from a
// moving start). Run: build/bin/gait_benchmark (or `anguilla gait bench` for the medians and
// each integrator's error against the adaptive reference).
#include <algorithm>
#include <iterator>

#include <benchmark/benchmark.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait_flow_autodiff.h"
#include "runtime/gait/gait_limits.h"
#include "runtime/gait/nominal_gaits.h"
#include "runtime/gait/plain_paper_method.h"
#include "runtime/gait/primitive.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/reduced_dynamics_jacobian.h"
#include "tests/support/run_time_targets.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;

PrimitiveProblem paper_forward() {
  PrimitiveRequest request;
  request.target_from_wave = true;
  return make_primitive_problem(kReel, request);
}

// One period of the wave: args (integrator, steps).
void BM_SimulatePeriod(benchmark::State& state) {
  const auto p = paper_forward();
  const auto method = static_cast<model::Integrator>(state.range(0));
  const GaitFlow flow(kReel, p.wave.gait.basis, 1, static_cast<int>(state.range(1)), method);
  for (auto _ : state) benchmark::DoNotOptimize(flow.end_state(p.wave.gait.alpha, p.z0));
}
BENCHMARK(BM_SimulatePeriod)
    ->Args({static_cast<int>(model::Integrator::kRk4), 128})
    ->Args({static_cast<int>(model::Integrator::kRk6), 128})
    ->Args({static_cast<int>(model::Integrator::kRk8), 64})
    ->Args({static_cast<int>(model::Integrator::kRk8), 96})
    ->Unit(benchmark::kMicrosecond);

void BM_JacobianSensitivities(benchmark::State& state) {
  const auto p = paper_forward();
  const auto method = static_cast<model::Integrator>(state.range(0));
  GaitFlow flow(kReel, p.wave.gait.basis, 1, static_cast<int>(state.range(1)), method);
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  for (auto _ : state) {
    flow.end_state_and_jacobian(p.wave.gait.alpha, p.z0, &end, &jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_JacobianSensitivities)
    ->Args({static_cast<int>(model::Integrator::kRk4), 64})
    ->Args({static_cast<int>(model::Integrator::kRk4), 128})
    ->Args({static_cast<int>(model::Integrator::kRk8), 96})
    ->Unit(benchmark::kMicrosecond);

void BM_JacobianAutodiffThroughIntegrator(benchmark::State& state) {
  const auto p = paper_forward();
  const GaitFlow flow(kReel, p.wave.gait.basis, 1, 64, model::Integrator::kRk4);
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  for (auto _ : state) {
    end_state_and_jacobian_autodiff<40>(flow, p.wave.gait.alpha, p.z0, &end, &jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_JacobianAutodiffThroughIntegrator)->Unit(benchmark::kMicrosecond);

void BM_PaperForwardSolve(benchmark::State& state) {
  const auto p = paper_forward();
  SolveOptions options;
  options.weights = p.weights;
  double error = 0.0;
  for (auto _ : state) {
    BasisSolver solver(kReel, p.wave.gait.basis, options);
    error = solver.solve(p.z0, p.z_target, p.wave.gait.alpha).terminal_error;
  }
  state.counters["terminal_error"] = error;
}
BENCHMARK(BM_PaperForwardSolve)->Unit(benchmark::kMillisecond);

// The yardstick: the paper's method done plainly (the goal is a quarter of its time).
void BM_PaperForwardPlainMethod(benchmark::State& state) {
  const auto p = paper_forward();
  double error = 0.0;
  for (auto _ : state)
    error = solve_plain_paper_method(kReel, p.wave.gait.basis, p.z0, p.z_target, p.wave.gait.alpha)
                .terminal_error;
  state.counters["terminal_error"] = error;
}
BENCHMARK(BM_PaperForwardPlainMethod)->Unit(benchmark::kMillisecond);

// A run-time solve: forward 3 from a moving start state, pose target, momentum free.
void BM_RunTimeForwardSolve(benchmark::State& state) {
  PrimitiveRequest request;
  request.distance = 3.0;
  Eigen::VectorXd z0 =
      rest_state(kReel, travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod).shape0);
  z0.segment<3>(model::state_index::kP) << -0.8, 0.1, 0.05;
  request.z0 = z0;
  const auto p = make_primitive_problem(kReel, request);
  SolveOptions options;
  options.weights = p.weights;
  for (auto _ : state) {
    BasisSolver solver(kReel, p.wave.gait.basis, options);
    benchmark::DoNotOptimize(solver.solve(p.z0, p.z_target, p.wave.gait.alpha).j);
  }
}
BENCHMARK(BM_RunTimeForwardSolve)->Unit(benchmark::kMillisecond);

// The runtime's first period of a step from a straight body at rest (forward 1.5, REEL II's
// joint limits): warm-started from the nominal table (arg 1, what the gait service does) or
// from the wave (arg 0, the loser: the steering stage needs its full 100 iterations).
void BM_RunTimeForwardFromStraightRest(benchmark::State& state) {
  PrimitiveRequest request;
  request.distance = 1.5;
  request.z0 = rest_state(kReel, Eigen::VectorXd::Zero(4));
  const auto p = make_primitive_problem(kReel, request);
  const bool table = state.range(0) != 0;
  SolveOptions options = table ? nominal_solve_options(SolveOptions{}) : SolveOptions{};
  options.weights = p.weights;
  options.limits =
      shape_limits_from(model::JointLimits::uniform(4, 1.4, 2.5, 20.0), model::Units{});
  const Eigen::VectorXd alpha0 = table ? *nominal_warm_start(kReel, p.wave.gait.basis, 1,
                                                             Primitive::kForward, p.z0, p.z_target)
                                       : p.wave.gait.alpha;
  int iterations = 0;
  for (auto _ : state) {
    BasisSolver solver(kReel, p.wave.gait.basis, options);
    iterations = solver.solve(p.z0, p.z_target, alpha0).iterations;
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_RunTimeForwardFromStraightRest)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// One model derivative zdot = F(z, u), alone and with F_z, F_u (the Jacobian's every stage),
// at a bent, moving state.
constexpr double kBentState[10] = {0.1, 0.2, 0.3, -0.5, 0.1, 0.2, 0.4, 0.3, -0.2, 0.5};
constexpr double kJointVelocity[4] = {0.3, -0.2, 0.1, 0.4};

// The inputs go through DoNotOptimize every time: constant inputs let the compiler hoist the
// whole evaluation out of the loop.
void BM_ModelDerivative(benchmark::State& state) {
  double z[10], u[4], zdot[10];
  std::copy(std::begin(kBentState), std::end(kBentState), z);
  std::copy(std::begin(kJointVelocity), std::end(kJointVelocity), u);
  for (auto _ : state) {
    benchmark::DoNotOptimize(z);
    benchmark::DoNotOptimize(u);
    model::state_derivative(kReel, z, u, zdot);
    benchmark::DoNotOptimize(zdot);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ModelDerivative)->Unit(benchmark::kNanosecond);

void BM_ModelDerivativeAndJacobians(benchmark::State& state) {
  double z[10], u[4], zdot[10];
  std::copy(std::begin(kBentState), std::end(kBentState), z);
  std::copy(std::begin(kJointVelocity), std::end(kJointVelocity), u);
  Eigen::MatrixXd f_z, f_u;
  for (auto _ : state) {
    benchmark::DoNotOptimize(z);
    benchmark::DoNotOptimize(u);
    model::state_derivative_and_jacobians(kReel, z, u, zdot, &f_z, &f_u);
    benchmark::DoNotOptimize(f_z.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ModelDerivativeAndJacobians)->Unit(benchmark::kNanosecond);

// The work of the 16 run-time targets of tests/unit/gait/exactness_test.cpp (forward, turn,
// parallel; from rest and from a moving start), with the steering stage's Broyden Jacobians
// (arg 4, the default) and with every Jacobian integrated (arg 1, the loser): counted, in
// Jacobians and integrations of the coarse model, and the sum of the optima's J.
void BM_RunTimeTargetsWork(benchmark::State& state) {
  long jacobians = 0, integrations = 0, failures = 0, most = 0;
  double j_sum = 0.0;
  for (auto _ : state) {
    jacobians = integrations = failures = most = 0;
    j_sum = 0.0;
    for (const testing::RunTimeTarget& t : testing::kRunTimeTargets) {
      const PrimitiveRequest request = testing::request_for(kReel, t);
      const auto p = make_primitive_problem(kReel, request);
      SolveOptions options;
      options.weights = p.weights;
      options.steer_jacobian_refresh = static_cast<int>(state.range(0));
      const SolveReport r =
          BasisSolver(kReel, p.wave.gait.basis, options).solve(p.z0, p.z_target, p.wave.gait.alpha);
      jacobians += r.coarse_work.jacobians + r.model_work.jacobians;
      most = std::max(most, r.coarse_work.jacobians + r.model_work.jacobians);
      integrations += r.coarse_work.end_states;
      failures += r.success ? 0 : 1;
      j_sum += r.j;
    }
  }
  state.counters["jacobians"] = static_cast<double>(jacobians);
  // The hardest target's: what solver.max_jacobians (2000) must leave room for.
  state.counters["jacobians_max"] = static_cast<double>(most);
  state.counters["integrations"] = static_cast<double>(integrations);
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["j_sum"] = j_sum;
}
BENCHMARK(BM_RunTimeTargetsWork)->Arg(1)->Arg(4)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace anguilla::gait

BENCHMARK_MAIN();
