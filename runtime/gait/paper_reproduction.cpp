#include "runtime/gait/paper_reproduction.h"

#include <numbers>

#include <fmt/format.h>

#include "runtime/gait/gait.h"
#include "runtime/gait/gait_flow.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {

namespace {
PrimitiveProblem paper_problem(const model::EelParameters& params, Primitive primitive,
                               int harmonics, const SolveOptions& options) {
  PrimitiveRequest request;
  request.primitive = primitive;
  request.target_from_wave = true;
  request.harmonics = harmonics;
  request.period = 2.0 * std::numbers::pi;
  request.periods = options.periods;
  request.steps_per_period = options.steps_per_period;
  request.integrator = options.integrator;
  return make_primitive_problem(params, request);
}
}  // namespace

std::vector<PaperRow> reproduce_paper(const model::EelParameters& params,
                                      const SolveOptions& options, const ProgressLine& progress) {
  struct Reported {
    Primitive primitive;
    std::string label;
    bool reconstruction;
    std::optional<double> j_wave, j_opt;
  };
  const Reported reported[] = {
      {Primitive::kForward, "forward", false, 3.45, 2.9},
      {Primitive::kTurn, "turn (paper, reconstructed)", true, 3.443, 1.4414},
      {Primitive::kTurn, "turn (runtime)", false, std::nullopt, std::nullopt},
      {Primitive::kParallel, "parallel", false, std::nullopt, std::nullopt}};
  std::vector<PaperRow> rows;
  for (const Reported& r : reported) {
    PrimitiveProblem problem = paper_problem(params, r.primitive, 5, options);
    if (r.reconstruction) {
      problem.wave = paper_turn_reconstruction(params, 5, 2.0 * std::numbers::pi);
      problem.z0 = rest_state(params, problem.wave.shape0);
      const GaitFlow flow(
          params, problem.wave.gait.basis, options.periods,
          options.steps_per_period > 0
              ? options.steps_per_period
              : default_steps_per_period(problem.wave.gait.basis.period(), options.integrator),
          options.integrator);
      problem.z_target = flow.end_state(problem.wave.gait.alpha, problem.z0);
    }
    SolveOptions o = options;
    o.weights = problem.weights;
    BasisSolver solver(params, problem.wave.gait.basis, o);
    const SolveReport report = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
    // The exact check: both end states by the adaptive reference (an independent integrator).
    SimulationOptions reference;
    reference.periods = options.periods;
    reference.adaptive = true;
    const Gait optimum{problem.wave.gait.basis, params.shape_dim(), report.alpha};
    const Eigen::VectorXd wave_end =
        simulate_gait(params, problem.wave.gait, problem.z0, reference);
    const Eigen::VectorXd opt_end = simulate_gait(params, optimum, problem.z0, reference);
    const double exact_error = BasisSolver::state_error(opt_end, wave_end).norm();
    if (progress)
      progress(fmt::format(
          "paper {}: J {:.4f} -> {:.4f}, terminal error {:.2g} (exact {:.2g}), {} iterations, "
          "{:.0f} ms",
          r.label, problem.wave.gait.cost(), report.j, report.terminal_error, exact_error,
          report.iterations, 1e3 * report.time_s));
    rows.push_back({r.primitive, r.label, problem.wave.gait.cost(), report.j, report.terminal_error,
                    exact_error, report.success, report.time_s, report.iterations, r.j_wave,
                    r.j_opt, report.alpha});
  }
  return rows;
}

std::vector<ConvergenceRow> convergence_study(const model::EelParameters& params,
                                              const std::vector<int>& harmonics,
                                              const std::vector<double>& gammas,
                                              const SolveOptions& options,
                                              const ProgressLine& progress) {
  std::vector<ConvergenceRow> rows;
  for (int f : harmonics) {
    const PrimitiveProblem problem = paper_problem(params, Primitive::kForward, f, options);
    Eigen::VectorXd alpha = problem.wave.gait.alpha;
    for (double gamma : gammas) {
      // One penalty stage at exactly this gamma, warm-started from the previous gamma.
      SolveOptions o = options;
      o.weights = problem.weights;
      o.gamma_initial = gamma;
      o.sqp_finish_gamma = 0.0;
      o.gamma_max = gamma;
      o.tolerance = kMinTolerance;  // one stage at exactly gamma whatever the error
      BasisSolver solver(params, problem.wave.gait.basis, o);
      const SolveReport report = solver.solve(problem.z0, problem.z_target, alpha);
      alpha = report.alpha;
      rows.push_back({f, gamma, report.j, report.terminal_error});
      if (progress)
        progress(fmt::format("convergence F={} gamma={:.0e}: J {:.5f}, terminal error {:.3g}", f,
                             gamma, report.j, report.terminal_error));
    }
  }
  return rows;
}

}  // namespace anguilla::gait
