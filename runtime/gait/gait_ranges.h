#pragma once
/// \file
/// The ranges shared by everything that makes or plays a gait: `gait wave`, `gait solve`,
/// `gait simulate`, gait files, the flow and the solver. One set of numbers, so that a solve
/// never writes a gait file that simulate refuses. Every check throws model::FieldError
/// naming the library's field (`period`, `steps_per_period`, `z0`); the command line maps the
/// names to its options.
///
/// Example:
///   check_integration(period, periods, steps);    // before any step is taken
///   check_state("z0", z0, params);                 // sizes, finiteness, ranges per component

#include <string>

#include <Eigen/Core>

#include "runtime/model/eel_parameters.h"
#include "runtime/model/runge_kutta.h"

namespace anguilla::gait {

/// Harmonics F per joint.
inline constexpr int kMinHarmonics = 1;
inline constexpr int kMaxHarmonics = 64;
/// Period T [model time units]; the paper's is 2 pi.
inline constexpr double kMinPeriod = 0.1;
inline constexpr double kMaxPeriod = 1000.0;
/// Periods a gait runs for.
inline constexpr int kMinPeriods = 1;
inline constexpr int kMaxPeriods = 1000;
/// The integrator of every simulation, flow and reported state unless asked otherwise
/// (model/runge_kutta.h): rk8 at 96 steps per 2 pi is within ~1e-8 of the exact solution of
/// the model's ODE on the run-time gaits (tests/unit/gait/exactness_test.cpp).
inline constexpr model::Integrator kDefaultIntegrator = model::Integrator::kRk8;
/// Integrator steps per period. The largest step is the method's (ButcherTableau::max_step:
/// 2 pi / 64 for rk4, 2 pi / 32 for rk8; REEL II's drag makes RK4 unstable from h ~ 0.16).
inline constexpr int kMinStepsPerPeriod = 8;
inline constexpr int kMaxStepsPerPeriod = 1'000'000;
/// Largest periods x steps_per_period of one simulation: ~1 s for `gait simulate` with rk8,
/// ~3 s for one rk8 Jacobian (the solver checks its time limit within it).
inline constexpr long kMaxTotalSteps = 250'000;
/// Largest |alpha_k|. The travelling waves have |alpha_k| <= 7.3 (at T = 0.1); an entry of 1000
/// spins a joint through ~1000 rad per period.
inline constexpr double kMaxAlpha = 1000.0;
/// State ranges: position x, y (doubles at 1e6 are 1.2e-10 apart, far below any tolerance),
/// heading theta [rad], body momentum p, joint angles [rad].
inline constexpr double kMaxPosition = 1e6;
inline constexpr double kMaxHeading = 1000.0;
inline constexpr double kMaxMomentum = 1e3;
inline constexpr double kMaxJointAngle = 3.141592653589793;
/// Primitive targets: distance [model length units] and turn angle [rad] (a turn beyond pi is
/// split into several, see primitive.h).
inline constexpr double kMaxDistance = 1e4;
inline constexpr double kMaxTurnAngle = 1000.0;
/// Solver settings: weights W, tolerance on |W (z(nT) - z_f)|, time limit [s].
inline constexpr double kMaxWeight = 1e6;
inline constexpr double kMinTolerance = 1e-10;
inline constexpr double kMaxTolerance = 1.0;
inline constexpr double kMinTimeLimit = 0.01;
inline constexpr double kMaxTimeLimit = 86400.0;
/// Work budget of a solve (SolveOptions::max_jacobians): end-state Jacobians, 0 = none.
inline constexpr long kMaxJacobians = 1'000'000;

/// Checks harmonics and period (fields `harmonics`, `period`).
void check_basis(int harmonics, double period);

/// Checks `periods`, `steps_per_period` (already resolved: > 0), the step T / steps against
/// the integrator's largest and the total step count; the messages say what to change.
void check_integration(double period, int periods, int steps_per_period,
                       model::Integrator integrator = kDefaultIntegrator);

/// Checks every entry of `alpha` (field `field`): finite and |alpha_k| <= kMaxAlpha.
void check_alpha(const Eigen::VectorXd& alpha, const std::string& field = "alpha");

/// Checks a state (field `field`, e.g. "z0"): params.state_dim() entries, each finite and in
/// its component's range.
void check_state(const std::string& field, const Eigen::VectorXd& z,
                 const model::EelParameters& params);

}  // namespace anguilla::gait
