#include "runtime/gait/primitive.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_flow.h"

namespace anguilla::gait {

PrimitiveProblem make_primitive_problem(const model::EelParameters& params,
                                        const PrimitiveRequest& request) {
  namespace si = model::state_index;
  const char* name = to_string(request.primitive);
  const bool wants_distance = request.primitive != Primitive::kTurn;
  if (request.target_from_wave) {
    if (request.distance || request.angle)
      throw std::invalid_argument(
          fmt::format("{}: --target-from-wave takes no --distance or --angle", name));
  } else if (wants_distance) {
    if (!request.distance)
      throw std::invalid_argument(
          fmt::format("{}: needs --distance D (or --target-from-wave)", name));
    if (request.angle)
      throw std::invalid_argument(fmt::format("{}: takes --distance, not --angle", name));
    if (!std::isfinite(*request.distance))
      throw std::invalid_argument(
          fmt::format("{}: distance = {} is not finite", name, *request.distance));
  } else {
    if (!request.angle)
      throw std::invalid_argument("turn: needs --angle A (or --target-from-wave)");
    if (request.distance) throw std::invalid_argument("turn: takes --angle, not --distance");
    if (!std::isfinite(*request.angle))
      throw std::invalid_argument(fmt::format("turn: angle = {} is not finite", *request.angle));
    // The heading error is wrapped to (-pi, pi], so a larger turn would be met by a smaller one.
    if (std::abs(*request.angle) > std::numbers::pi)
      throw std::invalid_argument(fmt::format(
          "turn: angle = {} rad is beyond +-pi: headings are compared modulo 2 pi, so split "
          "the turn into several (e.g. {} turns of {:.4f})",
          *request.angle, static_cast<int>(std::ceil(std::abs(*request.angle) / std::numbers::pi)),
          *request.angle / std::ceil(std::abs(*request.angle) / std::numbers::pi)));
  }
  if (request.periods < 1)
    throw std::invalid_argument(fmt::format("periods = {} must be >= 1", request.periods));

  const double amount = request.distance.value_or(request.angle.value_or(0.0));
  const bool reverse = request.target_from_wave                   ? false
                       : request.primitive == Primitive::kForward ? amount < 0.0
                       : request.primitive == Primitive::kTurn    ? amount > 0.0  // base turns cw
                                                                  : amount > 0.0;    // base goes -y
  PrimitiveProblem problem{
      travelling_wave(params, request.primitive, request.harmonics, request.period, reverse),
      {},
      {},
      {}};
  const int n = params.state_dim();
  problem.z0 = request.z0.size() == 0 ? rest_state(params, problem.wave.shape0) : request.z0;
  if (problem.z0.size() != n)
    throw std::invalid_argument(
        fmt::format("z0 has {} entries, expected {}", problem.z0.size(), n));
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(problem.z0[i]))
      throw std::invalid_argument(fmt::format("z0[{}] = {} is not finite", i, problem.z0[i]));

  problem.weights = Eigen::VectorXd::Zero(n);
  if (request.target_from_wave) {  // the only case that needs the wave played
    const int steps = request.steps_per_period > 0 ? request.steps_per_period
                                                   : default_steps_per_period(request.period);
    const GaitFlow flow(params, problem.wave.gait.basis, request.periods, steps);
    problem.z_target = flow.end_state(problem.wave.gait.alpha, problem.z0);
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
