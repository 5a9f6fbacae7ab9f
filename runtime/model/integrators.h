#pragma once
/// \file
/// Integrators for zdot = F(t, z).
///
/// - rk4_step / integrate_rk4: classical fixed-step fourth-order Runge-Kutta, templated on the
///   state vector so that ceres::Jet states pass through (the basis solver differentiates the
///   discrete map). Global error O(h^4). rk4_step_staged is the same step with the right-hand
///   side given per stage: the one RK4 of the project, used by the generic simulation, the
///   solver's flow (inputs tabulated at the stage times) and its forward sensitivities.
/// - integrate_adaptive: step-doubling RK4 with local Richardson extrapolation (fifth order)
///   and error control on every component, for reference runs at tolerances near 1e-12.
///
/// `Rhs` is any callable rhs(double t, const Vector& z, Vector& zdot).

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::model {

/// The classical RK4 tableau: stage s is evaluated at t + kRk4Nodes[s] h on
/// z + kRk4Nodes[s] h K_{s-1} (K_{-1} = 0), and the step is z += h sum_s kRk4Weights[s] K_s.
inline constexpr double kRk4Nodes[4] = {0.0, 0.5, 0.5, 1.0};
inline constexpr double kRk4Weights[4] = {1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0};

/// One RK4 step of size h with the right-hand side given per stage: rhs(s, z_s, K_s) for
/// s = 0..3, stage s at time t + kRk4Nodes[s] h. Stages run in order, so a caller may carry
/// its own stage quantities along (the flow's sensitivities do).
template <typename Vector, typename StageRhs>
void rk4_step_staged(const StageRhs& rhs, double h, Vector& z) {
  // Written out stage by stage (no loop, no copies of z): this is the solver's hot path.
  Vector k1(z.size()), k2(z.size()), k3(z.size()), k4(z.size());
  rhs(0, z, k1);
  Vector stage = z + (kRk4Nodes[1] * h) * k1;
  rhs(1, stage, k2);
  stage = z + (kRk4Nodes[2] * h) * k2;
  rhs(2, stage, k3);
  stage = z + (kRk4Nodes[3] * h) * k3;
  rhs(3, stage, k4);
  z += h * (kRk4Weights[0] * k1 + kRk4Weights[1] * k2 + kRk4Weights[2] * k3 + kRk4Weights[3] * k4);
}

/// One RK4 step of size h from (t, z) for rhs(t, z, zdot).
template <typename Vector, typename Rhs>
void rk4_step(const Rhs& rhs, double t, double h, Vector& z) {
  rk4_step_staged([&](int s, const Vector& zs, Vector& k) { rhs(t + kRk4Nodes[s] * h, zs, k); }, h,
                  z);
}

/// Integrates from t0 to t1 in `steps` equal RK4 steps; `observer(t, z)` (optional) sees the
/// initial state and the state after every step.
template <typename Vector, typename Rhs>
Vector integrate_rk4(const Rhs& rhs, Vector z, double t0, double t1, int steps,
                     const std::function<void(double, const Vector&)>& observer = {}) {
  if (steps < 1) throw std::invalid_argument(fmt::format("rk4: steps = {} must be >= 1", steps));
  const double h = (t1 - t0) / steps;
  if (observer) observer(t0, z);
  for (int k = 0; k < steps; ++k) {
    const double t = t0 + k * h;
    rk4_step(rhs, t, h, z);
    if (observer) observer(t0 + (k + 1) * h, z);
  }
  return z;
}

struct AdaptiveOptions {
  double abs_tol = 1e-12;
  double rel_tol = 1e-12;
  double initial_step = 1e-3;
  double min_step = 1e-12;
  long max_steps = 10'000'000;
};

struct AdaptiveStats {
  long accepted = 0;
  long rejected = 0;
};

/// Adaptive step-doubling RK4 from t0 to t1 (double states). A step whose result is not
/// finite is rejected like any too-large step. Throws std::runtime_error if the step falls
/// below min_step or max_steps is exceeded (a stiff or blown-up system).
template <typename Vector, typename Rhs>
Vector integrate_adaptive(const Rhs& rhs, Vector z, double t0, double t1,
                          const AdaptiveOptions& options = {}, AdaptiveStats* stats = nullptr,
                          const std::function<void(double, const Vector&)>& observer = {}) {
  AdaptiveStats local;
  AdaptiveStats& st = stats ? *stats : local;
  double t = t0;
  double h = std::min(options.initial_step, t1 - t0);
  if (observer) observer(t, z);
  while (t < t1) {
    if (st.accepted + st.rejected > options.max_steps)
      throw std::runtime_error(
          fmt::format("adaptive integrator: more than {} steps at t = {}", options.max_steps, t));
    h = std::min(h, t1 - t);
    Vector full = z;
    rk4_step(rhs, t, h, full);
    Vector half = z;
    rk4_step(rhs, t, 0.5 * h, half);
    rk4_step(rhs, t + 0.5 * h, 0.5 * h, half);
    // Local error of `half` is (half - full) / 15 for a fourth-order method.
    double err = 0.0;
    for (int i = 0; i < z.size(); ++i) {
      const double scale = options.abs_tol + options.rel_tol * std::abs(half[i]);
      const double e = std::abs(half[i] - full[i]) / 15.0 / scale;
      err = std::isfinite(e) ? std::max(err, e) : std::numeric_limits<double>::infinity();
    }
    if (err <= 1.0 || h <= options.min_step) {
      if (h <= options.min_step && err > 1.0)
        throw std::runtime_error(
            fmt::format("adaptive integrator: step {} below minimum at t = {}", h, t));
      t += h;
      z = half + (half - full) / 15.0;  // Richardson extrapolation: fifth order
      ++st.accepted;
      if (observer) observer(t, z);
    } else {
      ++st.rejected;
    }
    const double factor = err == 0.0 ? 4.0 : std::isinf(err) ? 0.2 : 0.9 * std::pow(err, -0.2);
    h *= std::clamp(factor, 0.2, 4.0);
  }
  return z;
}

}  // namespace anguilla::model
