// Speed of the gait machinery on the paper problem (REEL II defaults, F = 5, 128 RK4 steps).
// Run: build/bin/gait_benchmark  (or `anguilla gait bench` for the three headline medians).
#include <benchmark/benchmark.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait_flow_autodiff.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;

PrimitiveProblem paper_forward() {
  PrimitiveRequest request;
  request.target_from_wave = true;
  return make_primitive_problem(kReel, request);
}

void BM_SimulatePeriod(benchmark::State& state) {
  const auto p = paper_forward();
  const GaitFlow flow(kReel, p.wave.gait.basis, 1, 128);
  for (auto _ : state) benchmark::DoNotOptimize(flow.end_state(p.wave.gait.alpha, p.z0));
}
BENCHMARK(BM_SimulatePeriod)->Unit(benchmark::kMicrosecond);

void BM_JacobianSensitivities(benchmark::State& state) {
  const auto p = paper_forward();
  GaitFlow flow(kReel, p.wave.gait.basis, 1, 128);
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  for (auto _ : state) {
    flow.end_state_and_jacobian(p.wave.gait.alpha, p.z0, &end, &jac);
    benchmark::DoNotOptimize(jac.data());
  }
}
BENCHMARK(BM_JacobianSensitivities)->Unit(benchmark::kMicrosecond);

void BM_JacobianAutodiffThroughIntegrator(benchmark::State& state) {
  const auto p = paper_forward();
  const GaitFlow flow(kReel, p.wave.gait.basis, 1, 128);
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

}  // namespace
}  // namespace anguilla::gait

BENCHMARK_MAIN();
