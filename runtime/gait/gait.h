#pragma once
/// \file
/// A gait: periodic joint velocities in the Fourier basis, and its simulation.

#include <functional>

#include <Eigen/Core>

#include "runtime/gait/fourier_basis.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/field_error.h"

namespace anguilla::gait {

/// Periodic joint velocities u(t) = sum alpha_k e_k(t) for `joints` joints (fourier_basis.h).
struct Gait {
  FourierBasis basis{5, kPaperPeriod};
  int joints = 4;
  Eigen::VectorXd alpha = Eigen::VectorXd::Zero(40);

  /// Cost int_0^T |u|^2 dt = |alpha|^2 (energy spent by the joint actuators per period).
  double cost() const { return alpha.squaredNorm(); }
  model::JointVector velocity(double t) const { return basis.velocity(alpha, joints, t); }
  /// Joint angles r(t) = r(0) + the closed-form displacement (fourier_basis.h).
  model::JointVector shape(const Eigen::Ref<const Eigen::VectorXd>& r0, double t) const {
    return r0 + basis.displacement(alpha, joints, t);
  }
  /// Throws model::FieldError (`alpha`) if alpha's size does not match or an entry is not
  /// finite or beyond kMaxAlpha (gait_ranges.h).
  void validate() const;
};

/// How a gait is integrated.
struct SimulationOptions {
  int periods = 1;
  /// Integrator steps per period; 0 = default_steps_per_period(T, integrator).
  int steps_per_period = 0;
  model::Integrator integrator = kDefaultIntegrator;
  /// Reference run: adaptive step-doubling RK4 at 1e-12 instead of the fixed-step method.
  bool adaptive = false;
};

/// Steps for one period of length T: what matters is the step h, so the count scales with T.
/// rk8 (the default): h = 2 pi / 96, within ~1e-8 of the exact solution on the run-time
/// gaits. rk6: 2 pi / 128, ~5e-7. rk4: h = 2 pi / 128, ~2e-5 from it (the drag makes the momentum
/// equation stiff: 32 rk4 steps per period are unstable, 64 err ~4e-4, 128 ~2e-5, 256 ~1e-6; the
/// 16x law is checked in tests/unit/model/integrators_test.cpp). `scale` multiplies the count (0.5:
/// the basis solver's coarse model).
int default_steps_per_period(double period, model::Integrator integrator = kDefaultIntegrator,
                             double scale = 1.0);

using StateObserver = std::function<void(double t, const Eigen::VectorXd& z)>;

/// z(periods * T) from z0 under the gait. `observer` sees every step (fixed-step) or accepted
/// step (adaptive).
/// Throws model::FieldError for input outside gait_ranges.h and for a simulation that
/// diverges (divergence_error).
Eigen::VectorXd simulate_gait(const model::EelParameters& params, const Gait& gait,
                              const Eigen::VectorXd& z0, const SimulationOptions& options = {},
                              const StateObserver& observer = {});

/// The error of a simulation that left the finite numbers: names the step count, the drag
/// and the largest coefficient, and says what to change (field `steps_per_period`).
model::FieldError divergence_error(const model::EelParameters& params, const Gait& gait,
                                   int periods, int steps_per_period,
                                   model::Integrator integrator = kDefaultIntegrator);

/// The rest state at the origin with shape r0: z = (0, 0, 0, 0, 0, 0, r0).
Eigen::VectorXd rest_state(const model::EelParameters& params, const Eigen::VectorXd& r0);

}  // namespace anguilla::gait
