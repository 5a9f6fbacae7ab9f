#pragma once
/// \file
/// The run-time targets the solver is tested and measured on (exactness_test, gait_benchmark):
/// the three primitives over the run-time range (forward 0.5-3, turn up to pi, parallel up to
/// 1), from rest and from a moving start state.

#include <numbers>

#include <Eigen/Core>

#include "runtime/gait/gait.h"
#include "runtime/gait/primitive.h"
#include "runtime/gait/travelling_wave.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::testing {

struct RunTimeTarget {
  gait::Primitive primitive;
  double amount;  ///< distance, or angle [rad]
  bool moving;    ///< from moving_start, else at rest in the wave's initial shape
};

inline constexpr RunTimeTarget kRunTimeTargets[] = {
    {gait::Primitive::kForward, 0.5, false},
    {gait::Primitive::kForward, 1.5, false},
    {gait::Primitive::kForward, 3.0, false},
    {gait::Primitive::kForward, 0.5, true},
    {gait::Primitive::kForward, 3.0, true},
    {gait::Primitive::kForward, -1.0, true},
    {gait::Primitive::kTurn, 0.5, false},
    {gait::Primitive::kTurn, -std::numbers::pi / 2, false},
    {gait::Primitive::kTurn, 3.0, false},
    {gait::Primitive::kTurn, 3.14, false},
    {gait::Primitive::kTurn, std::numbers::pi / 2, true},
    {gait::Primitive::kTurn, -2.5, true},
    {gait::Primitive::kParallel, 0.3, false},
    {gait::Primitive::kParallel, 1.0, false},
    {gait::Primitive::kParallel, -1.0, true},
    {gait::Primitive::kParallel, 0.6, true},
};

/// A state in motion: pose away from the origin, the body sliding and turning, in the
/// primitive's wave's initial shape.
inline Eigen::VectorXd moving_start(const model::EelParameters& params,
                                    gait::Primitive primitive) {
  const gait::TravellingWave wave =
      gait::travelling_wave(params, primitive, 5, gait::kPaperPeriod);
  Eigen::VectorXd z = gait::rest_state(params, wave.shape0);
  z.head<3>() << 1.5, -2.0, 0.7;
  z.segment<3>(model::state_index::kP) << -0.8, 0.1, 0.05;
  return z;
}

/// The primitive request of a target.
inline gait::PrimitiveRequest request_for(const model::EelParameters& params,
                                          const RunTimeTarget& t) {
  gait::PrimitiveRequest request;
  request.primitive = t.primitive;
  if (t.primitive == gait::Primitive::kTurn)
    request.angle = t.amount;
  else
    request.distance = t.amount;
  if (t.moving) request.z0 = moving_start(params, t.primitive);
  return request;
}

}  // namespace anguilla::testing
