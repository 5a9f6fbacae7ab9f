#pragma once
/// \file
/// SimulatedEel: the eel body the simulated joints move, integrated with runtime/model's
/// reduced dynamics (z = (x, y, theta, p_x, p_y, p_theta, r), eel_parameters.h) driven by the
/// joints' *actual* motion. Quadratic drag by default, so that plans made with the model's
/// linear drag meet a plant that is not identical to them.
///
/// Each step(dt, r_new) takes u = (r_new - r) / dt (the joints' mean velocity over the step,
/// so the integrated shape matches the servos exactly), advances z by one RK4 step and then
/// sets the shape part of z to r_new (no drift between the body's shape and the joints).
/// The ground-truth pose is the body link's pose in the world frame.

#include <span>

#include "runtime/model/eel_parameters.h"
#include "runtime/model/reduced_dynamics.h"

namespace anguilla::sim {

/// Pose of the body link in the world frame: position [body lengths d = 1] and heading [rad].
struct BodyPose {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

/// REEL II defaults with quadratic drag (the plant, not the planning model).
model::EelParameters default_plant_parameters();

class SimulatedEel {
 public:
  /// Starts at rest at the world origin with the given joint angles (size shape_dim).
  /// Throws std::invalid_argument for invalid parameters or a wrong number of angles.
  SimulatedEel(const model::EelParameters& params, std::span<const double> joint_angles);

  /// Advances the body by dt [s] while the joints move to `joint_angles` [rad].
  void step(double dt, std::span<const double> joint_angles);

  BodyPose pose() const;
  const model::StateVector<double>& state() const { return z_; }
  const model::EelParameters& parameters() const { return params_; }

 private:
  model::EelParameters params_;
  model::StateVector<double> z_;
  double t_ = 0.0;
};

}  // namespace anguilla::sim
