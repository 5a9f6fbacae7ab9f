// Speed of the gait machinery on the paper problem (REEL II defaults, F = 5, T = 2 pi): the
// integrators' cost per period, the Jacobians, the paper forward solve against the plain
// paper method (runtime/gait/plain_paper_method.h), and a run-time solve (forward 3 from a
// moving start). Run: build/bin/gait_benchmark (or `anguilla gait bench` for the medians and
// each integrator's error against the adaptive reference).
#include <benchmark/benchmark.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait_flow_autodiff.h"
#include "runtime/gait/gait_limits.h"
#include "runtime/gait/nominal_gaits.h"
#include "runtime/gait/plain_paper_method.h"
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

}  // namespace
}  // namespace anguilla::gait

BENCHMARK_MAIN();
