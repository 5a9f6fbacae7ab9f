#include "runtime/gait/paper_reproduction.h"

#include <numbers>

#include <fmt/format.h>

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
  return make_primitive_problem(params, request);
}
}  // namespace

std::vector<PaperRow> reproduce_paper(const model::EelParameters& params,
                                      const SolveOptions& options, const ProgressLine& progress) {
  struct Reported {
    Primitive primitive;
    std::optional<double> j_wave, j_opt;
  };
  const Reported reported[] = {{Primitive::kForward, 3.45, 2.9},
                               {Primitive::kTurn, 3.443, 1.4414},
                               {Primitive::kParallel, std::nullopt, std::nullopt}};
  std::vector<PaperRow> rows;
  for (const Reported& r : reported) {
    const PrimitiveProblem problem = paper_problem(params, r.primitive, 5, options);
    SolveOptions o = options;
    o.weights = problem.weights;
    BasisSolver solver(params, problem.wave.gait.basis, o);
    const SolveReport report = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
    if (progress)
      progress(fmt::format(
          "paper {}: J {:.4f} -> {:.4f}, terminal error {:.2g}, {} iterations, {:.0f} ms",
          to_string(r.primitive), problem.wave.gait.cost(), report.j, report.terminal_error,
          report.iterations, 1e3 * report.time_s));
    rows.push_back({r.primitive, problem.wave.gait.cost(), report.j, report.terminal_error,
                    report.success, report.time_s, report.iterations, r.j_wave, r.j_opt,
                    report.alpha});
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
