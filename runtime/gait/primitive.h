#pragma once
/// \file
/// Primitives: a target (distance, angle, periods) and the current state become a basis
/// problem (z0, z_f, weights) with the primitive's travelling wave as reference and warm start.
///
/// Directions are taken in the body link's frame at the start (eel_parameters.h):
/// - forward  --distance D: the body link centre moves D along its heading towards the head
///   (-x of the body frame); D < 0 swims tail first. Heading kept.
/// - turn     --angle A: the heading changes by A [rad] (counter-clockwise positive), the
///   body link centre stays.
/// - parallel --distance D: the centre moves D along +y of the body frame, heading kept.
/// Pose-only targets leave the end momentum free (weight 0) and the shape returns by itself.
/// With `target_from_wave` (the paper's setting) z_f is the wave's own end state, all
/// components weighted.

#include <optional>

#include <Eigen/Core>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::gait {

struct PrimitiveRequest {
  Primitive primitive = Primitive::kForward;
  std::optional<double> distance;  ///< forward, parallel
  std::optional<double> angle;     ///< turn [rad]
  bool target_from_wave = false;
  int periods = 1;
  int harmonics = 5;
  double period = kPaperPeriod;
  int steps_per_period = 0;  ///< 0 = default_steps_per_period(period, integrator)
  model::Integrator integrator = kDefaultIntegrator;  ///< of the wave's z(nT) (target_from_wave)
  double phase_lag = kForwardPhaseLag;                ///< the forward wave's (travelling_wave.h)
  /// Start state; none = at rest at the origin in the wave's initial shape.
  std::optional<Eigen::VectorXd> z0;
};

struct PrimitiveProblem {
  TravellingWave wave;
  Eigen::VectorXd z0;
  Eigen::VectorXd z_target;
  Eigen::VectorXd weights;
};

/// Builds the problem; throws model::FieldError naming a missing, extra or bad value
/// (`distance`, `angle`, `target_from_wave`, `periods`, `z0`; ranges in gait_ranges.h).
PrimitiveProblem make_primitive_problem(const model::EelParameters& params,
                                        const PrimitiveRequest& request);

}  // namespace anguilla::gait
