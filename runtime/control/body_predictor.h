#pragma once
/// \file
/// Predicts the body's state along the planned joint motion: z(t_b) from z(t_a) by integrating
/// the reduced dynamics (reduced_dynamics.h) with the joint velocities u(t) and shape r(t) of a
/// SetpointTimeline. The executor uses it to solve each period's gait from the state it will
/// start from (the estimate propagated to the period's start), and with the planning model
/// for the nominal chain of `--open-loop`.
///
/// State and parameters in model units; times SI seconds (converted with `units`). RK4 with
/// steps of at most `max_step` model time units (0.02: a tenth of the stiff drag's stability
/// limit, ~1e-8 error per period against the adaptive reference).

#include <Eigen/Core>

#include "runtime/control/setpoint_timeline.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/units.h"

namespace anguilla::control {

/// z at time t_b (SI) from z_a at t_a, the shape following the timeline (its shape at t_b
/// replaces z's shape part on return, so a prediction starts a gait exactly on the plan).
Eigen::VectorXd predict_state(const model::EelParameters& params, const model::Units& units,
                              const SetpointTimeline& timeline, const Eigen::VectorXd& z_a,
                              double t_a, double t_b, double max_step = 0.02);

}  // namespace anguilla::control
