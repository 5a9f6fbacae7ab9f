#include "drivers/sim/simulated_eel.h"

#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/integrators.h"

namespace anguilla::sim {

namespace si = model::state_index;

model::EelParameters default_plant_parameters() {
  model::EelParameters p;
  p.drag = model::DragLaw::kQuadratic;
  return p;
}

SimulatedEel::SimulatedEel(const model::EelParameters& params, std::span<const double> joint_angles)
    : params_(params) {
  params_.validate();
  if (static_cast<int>(joint_angles.size()) != params_.shape_dim())
    throw std::invalid_argument(fmt::format("simulated eel: {} joint angles for {} joints",
                                            joint_angles.size(), params_.shape_dim()));
  z_ = model::StateVector<double>::Zero(params_.state_dim());
  for (int j = 0; j < params_.shape_dim(); ++j) z_[si::kR + j] = joint_angles[j];
}

void SimulatedEel::step(double dt, std::span<const double> joint_angles) {
  const int s = params_.shape_dim();
  if (static_cast<int>(joint_angles.size()) != s)
    throw std::invalid_argument(
        fmt::format("simulated eel: {} joint angles for {} joints", joint_angles.size(), s));
  if (!(dt > 0.0))
    throw std::invalid_argument(fmt::format("simulated eel: step {} s must be > 0", dt));
  model::ShapeVector<double> u(s);
  for (int j = 0; j < s; ++j) u[j] = (joint_angles[j] - z_[si::kR + j]) / dt;
  const auto rhs = [&](double, const model::StateVector<double>& z,
                       model::StateVector<double>& zdot) {
    model::state_derivative(params_, z.data(), u.data(), zdot.data());
  };
  model::rk4_step(rhs, t_, dt, z_);
  for (int j = 0; j < s; ++j) z_[si::kR + j] = joint_angles[j];
  t_ += dt;
}

BodyPose SimulatedEel::pose() const { return {z_[si::kX], z_[si::kY], z_[si::kTheta]}; }

}  // namespace anguilla::sim
