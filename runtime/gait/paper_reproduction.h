#pragma once
/// \file
/// Reproduction of Cortés et al., section 5, as the paper does it: z0 at rest in the wave's
/// initial shape, z_f = the travelling wave's own state after one period, then the optimal
/// gait (F = 5, T = 2 pi) to the same z_f. Rows: forward (beta = pi/3, the lag that gives
/// the paper's 2.9), the paper's turn as reconstructed (paper_turn_reconstruction: not
/// unique), the runtime's turn wave, and parallel (not in the paper). Each row's
/// `exact_error` re-integrates the optimum and the wave with the adaptive reference at 1e-12:
/// the distance of the optimum's true end state from the wave's true end state. And the convergence
/// study of Theorem 4.1: J and terminal error of P(N, gamma) over F = 1..7 and gamma = 10..1e8
/// (penalty only, warm starts).

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::gait {

struct PaperRow {
  Primitive primitive;
  std::string wave;  ///< "forward", "turn (paper, reconstructed)", "turn (runtime)", ...
  double j_wave;
  double j_opt;
  double terminal_error;  ///< the solver's (its model's)
  double exact_error;     ///< |z*(T) - z_wave(T)| of both by the adaptive reference at 1e-12
  bool success;
  double solve_time_s;
  int iterations;
  std::optional<double> paper_j_wave;  ///< the paper's figure, where it reports one
  std::optional<double> paper_j_opt;
  Eigen::VectorXd alpha;  ///< the optimal gait
};

struct ConvergenceRow {
  int harmonics;
  double gamma;
  double j;
  double terminal_error;
};

using ProgressLine = std::function<void(const std::string&)>;

/// Forward, turn (both reported by the paper) and parallel (not reported there).
std::vector<PaperRow> reproduce_paper(const model::EelParameters& params,
                                      const SolveOptions& options,
                                      const ProgressLine& progress = {});

std::vector<ConvergenceRow> convergence_study(const model::EelParameters& params,
                                              const std::vector<int>& harmonics,
                                              const std::vector<double>& gammas,
                                              const SolveOptions& options,
                                              const ProgressLine& progress = {});

}  // namespace anguilla::gait
