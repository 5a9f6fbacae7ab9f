#include "runtime/gait/gait.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"

namespace anguilla::gait {

void Gait::validate() const {
  if (alpha.size() != joints * basis.per_joint())
    throw std::invalid_argument(fmt::format("gait alpha has {} entries, expected {} joints x {}",
                                            alpha.size(), joints, basis.per_joint()));
  for (int k = 0; k < alpha.size(); ++k)
    if (!std::isfinite(alpha[k]))
      throw std::invalid_argument(fmt::format("gait alpha[{}] = {} is not finite", k, alpha[k]));
}

Eigen::VectorXd simulate_gait(const model::EelParameters& params, const Gait& gait,
                              const Eigen::VectorXd& z0, const SimulationOptions& options,
                              const StateObserver& observer) {
  params.validate();
  gait.validate();
  if (gait.joints != params.shape_dim())
    throw std::invalid_argument(
        fmt::format("gait has {} joints, the eel has {}", gait.joints, params.shape_dim()));
  if (z0.size() != params.state_dim())
    throw std::invalid_argument(
        fmt::format("z0 has {} entries, expected {}", z0.size(), params.state_dim()));
  if (options.periods < 1)
    throw std::invalid_argument(fmt::format("periods = {} must be >= 1", options.periods));

  using Vec = model::StateVector<double>;
  const auto rhs = [&](double t, const Vec& z, Vec& zdot) {
    const Eigen::VectorXd u = gait.velocity(t);
    model::state_derivative(params, z.data(), u.data(), zdot.data());
  };
  std::function<void(double, const Vec&)> obs;
  if (observer) obs = [&](double t, const Vec& z) { observer(t, Eigen::VectorXd(z)); };
  const double t1 = options.periods * gait.basis.period();
  const int steps = options.steps_per_period > 0 ? options.steps_per_period
                                                 : default_steps_per_period(gait.basis.period());
  const Vec start = z0;
  Vec end;
  if (options.adaptive) {
    end = model::integrate_adaptive(rhs, start, 0.0, t1, model::AdaptiveOptions{}, nullptr, obs);
  } else {
    end = model::integrate_rk4(rhs, start, 0.0, t1, options.periods * steps, obs);
  }
  if (!end.allFinite()) {
    if (options.adaptive)
      throw std::runtime_error(fmt::format(
          "the simulation diverged (non-finite state within {} periods): the gait's inputs are "
          "too large for the model",
          options.periods));
    throw std::runtime_error(fmt::format(
        "the simulation diverged (non-finite state after {} periods): the drag makes the "
        "momentum equation stiff, raise the RK4 steps per period above {}",
        options.periods, steps));
  }
  return Eigen::VectorXd(end);
}

int default_steps_per_period(double period, double scale) {
  const double step = kPaperPeriod / 128.0;
  return std::max(16, static_cast<int>(std::ceil(scale * period / step - 1e-9)));
}

Eigen::VectorXd rest_state(const model::EelParameters& params, const Eigen::VectorXd& r0) {
  if (r0.size() != params.shape_dim())
    throw std::invalid_argument(
        fmt::format("shape has {} entries, expected {}", r0.size(), params.shape_dim()));
  Eigen::VectorXd z = Eigen::VectorXd::Zero(params.state_dim());
  z.tail(params.shape_dim()) = r0;
  return z;
}

}  // namespace anguilla::gait
