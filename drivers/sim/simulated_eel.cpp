#include "drivers/sim/simulated_eel.h"

#include <cmath>
#include <initializer_list>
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
  drift_[0] += current_[0] * dt;
  drift_[1] += current_[1] * dt;
  t_ += dt;
}

BodyPose SimulatedEel::pose() const {
  return {z_[si::kX] + drift_[0], z_[si::kY] + drift_[1], z_[si::kTheta]};
}

namespace {
void check_finite(const char* what, std::initializer_list<double> values) {
  for (double v : values)
    if (!std::isfinite(v))
      throw std::invalid_argument(fmt::format("simulated eel: {} {} is not finite", what, v));
}
}  // namespace

void SimulatedEel::set_current(double vx, double vy) {
  check_finite("current", {vx, vy});
  // The body's velocity relative to the water changes by -(v_new - v_old); its momentum in
  // the new water frame by -I(r) [R^T dv; 0] (a pure translation of every link).
  const double dvx = vx - current_[0], dvy = vy - current_[1];
  const double c = std::cos(z_[si::kTheta]), sn = std::sin(z_[si::kTheta]);
  const Eigen::Vector3d dxi(c * dvx + sn * dvy, -sn * dvx + c * dvy, 0.0);
  const auto poses = model::link_poses_in_body_frame(params_, z_.data() + si::kR);
  const Eigen::Vector3d dp = model::locked_inertia(params_, poses).matrix() * dxi;
  for (int k = 0; k < 3; ++k) z_[si::kP + k] -= dp[k];
  current_ = {vx, vy};
}

void SimulatedEel::push(double jx, double jy, double j_yaw) {
  check_finite("push", {jx, jy, j_yaw});
  // p is the momentum in the body link's frame, about its origin: an impulse through that
  // origin changes its linear part by R^T J and leaves the angular part but for J_yaw.
  const double c = std::cos(z_[si::kTheta]), sn = std::sin(z_[si::kTheta]);
  z_[si::kP] += c * jx + sn * jy;
  z_[si::kP + 1] += -sn * jx + c * jy;
  z_[si::kP + 2] += j_yaw;
}

}  // namespace anguilla::sim
