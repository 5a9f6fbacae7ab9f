#pragma once
/// \file
/// The paper's method done plainly: the yardstick of the basis solver's speed (`anguilla gait
/// bench`, tests/benchmarks/gait_benchmark.cpp), measured in the same run.
///
/// One Levenberg-Marquardt solve (Ceres, dense QR, its default stopping rules) of the penalised
/// problem P(N, gamma = 1e4): residuals [alpha; sqrt(gamma) (z(T) - z_f)], every component
/// weighted. z(T) by classical RK4 at 128 steps per period; its Jacobian by forward
/// sensitivities carried densely, S' = F_z S + F_u dU/dalpha with S the full state_dim x N
/// matrix through every RK4 stage (F_z, F_u the hand-derived model Jacobians). No coarse
/// model, no exploitation of the sensitivities' block structure, no SQP finish. On the paper's
/// forward problem it stops at a terminal error of ~4e-4 (the penalty's own error at that
/// gamma) on a model ~2e-5 from the exact solution.
///
/// Example:
///   PlainResult r = solve_plain_paper_method(params, basis, z0, z_target, wave.alpha);

#include <Eigen/Core>

#include "runtime/gait/fourier_basis.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::gait {

struct PlainResult {
  Eigen::VectorXd alpha;
  double j = 0.0;               ///< |alpha|^2
  double terminal_error = 0.0;  ///< |z(T) - z_f| on its RK4 model
  int iterations = 0;
  double time_s = 0.0;
};

/// One period, all state components weighted. Throws std::invalid_argument for mismatched
/// sizes.
PlainResult solve_plain_paper_method(const model::EelParameters& params, const FourierBasis& basis,
                                     const Eigen::VectorXd& z0, const Eigen::VectorXd& z_target,
                                     const Eigen::VectorXd& alpha0);

}  // namespace anguilla::gait
