#pragma once
/// \file
/// Whether a gait stays within the joint limits over a whole period, from its closed form:
///   r_j(t)  = r_j(0) + sum_f a_jf c (1 - cos(f w t)) / (f w) + b_jf c sin(f w t) / (f w)
///   u_j(t)  = sum_f a_jf c sin(f w t) + b_jf c cos(f w t)
///   du_j/dt = sum_f a_jf c f w cos(f w t) - b_jf c f w sin(f w t)
/// sampled at `samples` points per period (default 64 per harmonic: the highest harmonic's
/// extremum is then missed by at most 1 - cos(pi / 64) = 0.1 % of its amplitude).
/// The gait is in model units; the limits are SI (joint_limits.h) and `units` converts.
///
/// Example:
///   if (auto why = gait_limit_violation(gait, r0, limits, units)) reject(*why);

#include <optional>
#include <string>

#include <Eigen/Core>

#include "runtime/gait/gait.h"
#include "runtime/gait/shape_limits.h"
#include "runtime/model/joint_limits.h"
#include "runtime/model/units.h"

namespace anguilla::gait {

/// Joint angle, velocity and acceleration of `gait` from shape r0 at model time t.
struct JointMotion {
  Eigen::VectorXd angle, velocity, acceleration;
};
JointMotion joint_motion(const Gait& gait, const Eigen::VectorXd& r0, double t);

/// A message naming the joint, the time [s], the quantity and its value for the first sample
/// outside the limits; nullopt if the whole period is within them.
std::optional<std::string> gait_limit_violation(const Gait& gait, const Eigen::VectorXd& r0,
                                                const model::JointLimits& limits,
                                                const model::Units& units, int samples = 0);

/// The SI limits in model units, as the solver keeps them (shape_limits.h).
ShapeLimits shape_limits_from(const model::JointLimits& limits, const model::Units& units);

}  // namespace anguilla::gait
