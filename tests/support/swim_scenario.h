#pragma once
/// \file
/// SwimScenario: the ground truth of the estimator's tests and benchmark. A drivers/sim
/// SimulatedEel (quadratic drag unless told otherwise) is driven by a travelling wave's joint
/// motion, r(t) = wave.gait.shape(r0, t), one control period at a time, and the joints are
/// "measured" at every period with seeded Gaussian encoder noise on angles and velocities
/// (velocity(t) is the wave's exact rdot). Model units throughout (REEL II: T = 2 pi per
/// gait period; 200 Hz = a 0.005 T control period at 1 s per T).
///
/// Example:
///   SwimScenario swim(SwimScenarioOptions{});
///   estimator.reset(0.0, swim.initial_state());
///   for (int k = 0; k < n; ++k) {
///     swim.step();
///     estimator.propagate(swim.time(), swim.measured_angles(), swim.measured_velocities());
///   }

#include <cstdint>
#include <random>
#include <span>

#include <Eigen/Core>

#include "drivers/sim/simulated_eel.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::testing {

struct SwimScenarioOptions {
  gait::Primitive primitive = gait::Primitive::kForward;
  double gait_period = 6.283185307179586;  ///< T of the wave [T]
  double control_period = 0.005;           ///< [T]: 200 Hz
  double angle_noise = 0.0;                ///< encoder angle noise std [rad]
  double velocity_noise = 0.0;             ///< measured joint velocity noise std [rad/T]
  std::uint64_t seed = 7;
  model::EelParameters plant = sim::default_plant_parameters();
};

class SwimScenario {
 public:
  explicit SwimScenario(const SwimScenarioOptions& options = {})
      : options_(options),
        wave_(gait::travelling_wave(options.plant, options.primitive, 1, options.gait_period)),
        eel_(options.plant, std::span<const double>(wave_.shape0.data(), wave_.shape0.size())),
        rng_(options.seed) {
    measure();
  }

  /// Control periods in `periods` gait periods (rounded to the nearest).
  int steps_for(double periods) const {
    return static_cast<int>(std::lround(periods * options_.gait_period / options_.control_period));
  }
  double time() const { return static_cast<double>(k_) * options_.control_period; }
  double control_period() const { return options_.control_period; }
  /// The plant's state at time() = 0: at rest at the origin with the wave's first shape.
  Eigen::VectorXd initial_state() const {
    Eigen::VectorXd z = Eigen::VectorXd::Zero(options_.plant.state_dim());
    z.tail(options_.plant.shape_dim()) = wave_.shape0;
    return z;
  }

  /// One control period of the plant, then a new noisy measurement of the joints.
  void step() {
    ++k_;
    const Eigen::VectorXd r = true_angles(time());
    eel_.step(options_.control_period, std::span<const double>(r.data(), r.size()));
    measure();
  }

  Eigen::VectorXd true_angles(double t) const { return wave_.gait.shape(wave_.shape0, t); }
  Eigen::VectorXd true_velocities(double t) const { return wave_.gait.velocity(t); }
  const Eigen::VectorXd& measured_angles() const { return r_measured_; }
  const Eigen::VectorXd& measured_velocities() const { return u_measured_; }
  sim::BodyPose truth() const { return eel_.pose(); }
  Eigen::VectorXd true_state() const { return eel_.state(); }
  const gait::TravellingWave& wave() const { return wave_; }

 private:
  void measure() {
    r_measured_ = true_angles(time());
    u_measured_ = true_velocities(time());
    for (Eigen::Index j = 0; j < r_measured_.size(); ++j) {
      r_measured_[j] += options_.angle_noise * normal_(rng_);
      u_measured_[j] += options_.velocity_noise * normal_(rng_);
    }
  }

  SwimScenarioOptions options_;
  gait::TravellingWave wave_;
  sim::SimulatedEel eel_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  long k_ = 0;
  Eigen::VectorXd r_measured_, u_measured_;
};

}  // namespace anguilla::testing
