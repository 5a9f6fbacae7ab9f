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
///
/// Disturbances (the mission test API's sim.disturb):
///  - a steady, uniform water current v_w (world frame): the model's fluid forces are drag
///    only, functions of each link's velocity relative to the water, so the body moves in the
///    water's frame (an inertial frame moving at v_w) exactly as it would in still water.
///    z is kept in that frame and the world pose is its pose plus the water's drift (v_w t);
///    a change of current re-expresses the momentum for the new frame (p -= I(r) [R^T dv; 0]:
///    the body keeps its ground velocity at the switch and the drag then pulls it along);
///  - a push: an impulse (J_x, J_y) through the body link's origin and an angular impulse
///    J_yaw about it (world frame), added to the body momentum at once.

#include <array>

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
  /// The state in the water's frame (the world frame when there is no current).
  const model::StateVector<double>& state() const { return z_; }

  /// Sets the steady water current [model lengths per model time], world frame (0, 0: still
  /// water). Throws std::invalid_argument for a non-finite value.
  void set_current(double vx, double vy);
  std::array<double, 2> current() const { return current_; }
  /// Applies an impulse (jx, jy) [model momentum] through the body link's origin and an angular
  /// impulse j_yaw about it, world frame. Throws std::invalid_argument for a non-finite value.
  void push(double jx, double jy, double j_yaw);
  const model::EelParameters& parameters() const { return params_; }

 private:
  model::EelParameters params_;
  model::StateVector<double> z_;
  double t_ = 0.0;
  std::array<double, 2> current_{0.0, 0.0};
  std::array<double, 2> drift_{0.0, 0.0};  ///< world offset of the water frame, integral of v_w
};

}  // namespace anguilla::sim
