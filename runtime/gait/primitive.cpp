#include "runtime/gait/primitive.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_flow.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/model/field_error.h"

namespace anguilla::gait {

PrimitiveProblem make_primitive_problem(const model::EelParameters& params,
                                        const PrimitiveRequest& request) {
  namespace si = model::state_index;
  using model::FieldError;
  const char* name = to_string(request.primitive);
  const bool wants_distance = request.primitive != Primitive::kTurn;
  if (request.target_from_wave) {
    if (request.distance || request.angle)
      throw FieldError(request.distance ? "distance" : "angle",
                       fmt::format("{}: `target_from_wave` takes no `distance` or `angle`", name));
  } else if (wants_distance) {
    if (!request.distance)
      throw FieldError("distance",
                       fmt::format("{}: needs a `distance` (or `target_from_wave`)", name));
    if (request.angle)
      throw FieldError("angle", fmt::format("{}: takes a `distance`, not an `angle`", name));
    model::check_range("distance", *request.distance, -kMaxDistance, kMaxDistance);
  } else {
    if (!request.angle) throw FieldError("angle", "turn: needs an `angle` (or `target_from_wave`)");
    if (request.distance) throw FieldError("distance", "turn: takes an `angle`, not a `distance`");
    model::check_range("angle", *request.angle, -kMaxTurnAngle, kMaxTurnAngle);
    // The heading error is wrapped to (-pi, pi], so a larger turn would be met by a smaller one.
    if (std::abs(*request.angle) > std::numbers::pi) {
      const double turns = std::ceil(std::abs(*request.angle) / std::numbers::pi);
      throw FieldError("angle",
                       fmt::format("turn: `angle` = {} rad is beyond +-pi: headings are compared "
                                   "modulo 2 pi, so split the turn into several (e.g. {:.0f} "
                                   "turns of {:.4f})",
                                   *request.angle, turns, *request.angle / turns));
    }
  }
  model::check_range("periods", request.periods, kMinPeriods, kMaxPeriods);

  const double amount = request.distance.value_or(request.angle.value_or(0.0));
  const bool reverse = request.target_from_wave                   ? false
                       : request.primitive == Primitive::kForward ? amount < 0.0
                       : request.primitive == Primitive::kTurn    ? amount > 0.0  // base turns cw
                                                                  : amount > 0.0;    // base goes -y
  PrimitiveProblem problem{travelling_wave(params, request.primitive, request.harmonics,
                                           request.period, reverse, request.phase_lag),
                           {},
                           {},
                           {}};
  const int n = params.state_dim();
  problem.z0 = request.z0 ? *request.z0 : rest_state(params, problem.wave.shape0);
  check_state("z0", problem.z0, params);

  problem.weights = Eigen::VectorXd::Zero(n);
  if (request.target_from_wave) {  // the only case that needs the wave played
    const int steps = request.steps_per_period > 0
                          ? request.steps_per_period
                          : default_steps_per_period(request.period, request.integrator);
    const GaitFlow flow(params, problem.wave.gait.basis, request.periods, steps,
                        request.integrator);
    problem.z_target = flow.end_state(problem.wave.gait.alpha, problem.z0);
    if (!problem.z_target.allFinite())
      throw divergence_error(params, problem.wave.gait, request.periods, steps, request.integrator);
    problem.weights.setOnes();
    return problem;
  }
  problem.weights.head<3>().setOnes();
  problem.z_target = problem.z0;
  problem.z_target.segment<3>(si::kP).setZero();  // free (weight 0); zero for readability
  const double th = problem.z0[si::kTheta];
  const double c = std::cos(th), s = std::sin(th);
  switch (request.primitive) {
    case Primitive::kForward:  // towards the head: -x of the body frame
      problem.z_target[si::kX] -= amount * c;
      problem.z_target[si::kY] -= amount * s;
      break;
    case Primitive::kParallel:  // +y of the body frame
      problem.z_target[si::kX] -= amount * s;
      problem.z_target[si::kY] += amount * c;
      break;
    case Primitive::kTurn:
      problem.z_target[si::kTheta] += amount;
      break;
  }
  return problem;
}

}  // namespace anguilla::gait
