#include "runtime/control/body_predictor.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"

namespace anguilla::control {

Eigen::VectorXd predict_state(const model::EelParameters& params, const model::Units& units,
                              const SetpointTimeline& timeline, const Eigen::VectorXd& z_a,
                              double t_a, double t_b, double max_step) {
  if (t_b < t_a) throw std::invalid_argument("predict_state: t_b before t_a");
  using Vec = model::StateVector<double>;
  const int s = params.shape_dim();
  Vec z = z_a;
  z.tail(s) = timeline.sample(t_a).position;
  const double span = units.time_from_si(t_b - t_a);
  if (span > 0.0) {
    const int steps = std::max(1, static_cast<int>(std::ceil(span / max_step)));
    // rhs in model time tau from t_a; the timeline's velocity is rad/s.
    const auto rhs = [&](double tau, const Vec& zz, Vec& zdot) {
      const Eigen::VectorXd u =
          timeline.sample(t_a + units.time_to_si(tau)).velocity * units.seconds_per_unit;
      model::state_derivative(params, zz.data(), u.data(), zdot.data());
    };
    z = model::integrate_rk4(rhs, z, 0.0, span, steps);
  }
  Eigen::VectorXd out(z);
  out.tail(s) = timeline.sample(t_b).position;
  return out;
}

}  // namespace anguilla::control
