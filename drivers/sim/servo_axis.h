#pragma once
/// \file
/// ServoAxis: the position servo of one simulated joint drive.
///
/// The joint is a rigid inertia J [kg m^2] driven by a PD position loop with velocity
/// feedforward, natural frequency w = 2 pi bandwidth_hz and damping ratio zeta:
///   tau  = J (w^2 (q_target - q) + 2 zeta w (v_target - v)),   |tau| <= max_torque [N m]
///   v'   = tau / J,                                            |v| <= max_velocity [rad/s]
///   q'   = v
/// integrated semi-implicitly (v first, then q) with the caller's step. Stable while
/// w dt < ~1; the defaults (15 Hz, 1 ms) give w dt = 0.09. A stuck joint (fault injection)
/// has v = 0 and keeps its position whatever the torque.

namespace anguilla::sim {

struct ServoParameters {
  double inertia = 0.02;       ///< J [kg m^2], joint plus reflected rotor inertia
  double bandwidth_hz = 15.0;  ///< position loop natural frequency [Hz]
  double damping_ratio = 1.0;  ///< zeta
  double max_velocity = 3.0;   ///< [rad/s]
  double max_torque = 10.0;    ///< [N m]
  /// Throws std::invalid_argument naming the field and value.
  void validate() const;
};

class ServoAxis {
 public:
  explicit ServoAxis(const ServoParameters& p, double initial_position = 0.0);

  /// Advances by dt [s] towards q_target [rad] with feedforward velocity v_target [rad/s].
  void step(double dt, double q_target, double v_target);
  void set_stuck(bool stuck) { stuck_ = stuck; }
  bool stuck() const { return stuck_; }

  double position() const { return q_; }  ///< [rad]
  double velocity() const { return v_; }  ///< [rad/s]
  double torque() const { return tau_; }  ///< last applied [N m]

 private:
  ServoParameters p_;
  double q_;
  double v_ = 0.0;
  double tau_ = 0.0;
  bool stuck_ = false;
};

}  // namespace anguilla::sim
