#include "runtime/gait/gait.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_ranges.h"
#include "runtime/model/field_error.h"
#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/runge_kutta.h"

namespace anguilla::gait {

void Gait::validate() const {
  if (alpha.size() != joints * basis.per_joint())
    throw model::FieldError("alpha", fmt::format("`alpha` has {} entries, expected {} joints x {}",
                                                 alpha.size(), joints, basis.per_joint()));
  check_alpha(alpha);
}

namespace {
// The adaptive reference takes ~2000 accepted steps per period of a wave at 1e-12; a gait
// that needs 1000x more is not one the model can follow.
constexpr long kMaxAdaptiveSteps = 2'000'000;
}  // namespace

Eigen::VectorXd simulate_gait(const model::EelParameters& params, const Gait& gait,
                              const Eigen::VectorXd& z0, const SimulationOptions& options,
                              const StateObserver& observer) {
  params.validate();
  gait.validate();
  if (gait.joints != params.shape_dim())
    throw model::FieldError("alpha", fmt::format("the gait has {} joints, the eel has {}",
                                                 gait.joints, params.shape_dim()));
  check_state("z0", z0, params);
  const int steps = options.steps_per_period > 0
                        ? options.steps_per_period
                        : default_steps_per_period(gait.basis.period(), options.integrator);
  check_integration(gait.basis.period(), options.periods, steps, options.integrator);

  using Vec = model::StateVector<double>;
  const int per_joint = gait.basis.per_joint();
  const auto rhs = [&](double t, const Vec& z, Vec& zdot) {
    double phi[2 * kMaxHarmonics];
    double u[model::kMaxLinks];
    gait.basis.values(t, phi);
    FourierBasis::combine(gait.alpha.data(), gait.joints, per_joint, phi, u);
    model::state_derivative(params, z.data(), u, zdot.data());
  };
  std::function<void(double, const Vec&)> obs;
  if (observer) obs = [&](double t, const Vec& z) { observer(t, Eigen::VectorXd(z)); };
  const double t1 = options.periods * gait.basis.period();
  const Vec start = z0;
  Vec end;
  if (options.adaptive) {
    model::AdaptiveOptions adaptive;
    adaptive.max_steps = kMaxAdaptiveSteps;
    try {
      end = model::integrate_adaptive(rhs, start, 0.0, t1, adaptive, nullptr, obs);
    } catch (const std::runtime_error& e) {
      throw model::FieldError(
          "alpha", fmt::format("the reference integrator cannot follow the gait ({}): the joint "
                               "velocities (`alpha`, largest |alpha_k| = {:.3g}) are too fast "
                               "for the model",
                               e.what(), gait.alpha.lpNorm<Eigen::Infinity>()));
    }
  } else {
    // The fixed-step method of the solver's flow (gait_flow.h): the same discrete map.
    const model::ButcherTableau& method = model::butcher_tableau(options.integrator);
    const double h = gait.basis.period() / steps;
    std::array<Vec, model::kMaxRkStages> k;
    for (int i = 0; i < method.stages; ++i) k[i].resize(start.size());
    Vec stage(start.size());
    end = start;
    if (obs) obs(0.0, end);
    for (int period = 0; period < options.periods; ++period) {
      for (int step = 0; step < steps; ++step) {
        // Inputs are T-periodic: time within the period, as the flow's basis table has it.
        const double t = step * h;
        model::explicit_rk_step(
            method, [&](int i, const Vec& z, Vec& zdot) { rhs(t + method.c[i] * h, z, zdot); }, h,
            end, k, stage);
        if (obs) obs(period * gait.basis.period() + (step + 1) * h, end);
        if (!end.allFinite()) break;
      }
      if (!end.allFinite()) break;
    }
  }
  if (!end.allFinite())
    throw divergence_error(params, gait, options.periods, steps, options.integrator);
  return Eigen::VectorXd(end);
}

model::FieldError divergence_error(const model::EelParameters& params, const Gait& gait,
                                   int periods, int steps_per_period,
                                   model::Integrator integrator) {
  return model::FieldError(
      "steps_per_period",
      fmt::format("the simulation diverged (a non-finite state within `periods` = {}): with "
                  "`steps_per_period` = {} {} steps (h = {:.3g}) the drag (`mu_perp` = {:g}, "
                  "`mu_par` = {:g}) is too stiff or the joint velocities (`alpha`, largest "
                  "|alpha_k| = {:.3g}) too fast; raise `steps_per_period` or lower `alpha`",
                  periods, steps_per_period, model::to_string(integrator),
                  gait.basis.period() / steps_per_period, params.mu_perp, params.mu_par,
                  gait.alpha.lpNorm<Eigen::Infinity>()));
}

int default_steps_per_period(double period, model::Integrator integrator, double scale) {
  const double step = kPaperPeriod / (integrator == model::Integrator::kRk8 ? 96.0 : 128.0);
  return std::max(16, static_cast<int>(std::ceil(scale * period / step - 1e-9)));
}

Eigen::VectorXd rest_state(const model::EelParameters& params, const Eigen::VectorXd& r0) {
  if (r0.size() != params.shape_dim())
    throw model::FieldError(
        "shape", fmt::format("`shape` has {} entries, expected {}", r0.size(), params.shape_dim()));
  Eigen::VectorXd z = Eigen::VectorXd::Zero(params.state_dim());
  z.tail(params.shape_dim()) = r0;
  return z;
}

}  // namespace anguilla::gait
