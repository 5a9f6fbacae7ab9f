#pragma once
/// \file
/// The end-state Jacobian by automatic differentiation through the flow's integrator (its
/// Butcher tableau, model/runge_kutta.h): the whole integration runs on
/// ceres::Jet<double, N> with N = alpha_dim. The same discrete map as GaitFlow, so the two
/// agree to rounding; kept as the test (and benchmark rival) of GaitFlow's forward
/// sensitivities.

#include <array>
#include <cmath>
#include <stdexcept>

#include <ceres/jet.h>
#include <fmt/format.h>

#include "runtime/gait/gait_flow.h"
#include "runtime/model/reduced_dynamics.h"
#include "runtime/model/runge_kutta.h"

namespace anguilla::gait {

template <int N>
void end_state_and_jacobian_autodiff(const GaitFlow& flow, const Eigen::VectorXd& alpha,
                                     const Eigen::VectorXd& z0, Eigen::VectorXd* end,
                                     Eigen::MatrixXd* jacobian) {
  using Jet = ceres::Jet<double, N>;
  using Vec = model::StateVector<Jet>;
  if (flow.alpha_dim() != N)
    throw std::invalid_argument(fmt::format(
        "autodiff flow built for {} coefficients, the gait has {}", N, flow.alpha_dim()));
  const int n = flow.state_dim();
  const int s = flow.params().shape_dim();
  const int m = flow.basis().per_joint();
  Eigen::Matrix<Jet, N, 1> a;
  for (int k = 0; k < N; ++k) a[k] = Jet(alpha[k], k);
  const auto rhs = [&](double t, const Vec& z, Vec& zdot) {
    double phi[128];
    flow.basis().values(t, phi);
    Jet u[model::kMaxLinks];
    for (int j = 0; j < s; ++j) {
      u[j] = Jet(0.0);
      for (int k = 0; k < m; ++k) u[j] += a[j * m + k] * phi[k];
    }
    model::state_derivative(flow.params(), z.data(), u, zdot.data());
  };
  Vec z(n);
  for (int i = 0; i < n; ++i) z[i] = Jet(z0[i]);
  const double h = flow.basis().period() / flow.steps_per_period();
  const int steps = flow.periods() * flow.steps_per_period();
  const model::ButcherTableau& method = model::butcher_tableau(flow.integrator());
  std::array<Vec, model::kMaxRkStages> k;
  for (int i = 0; i < method.stages; ++i) k[i].resize(n);
  Vec stage(n);
  for (int step = 0; step < steps; ++step) {
    const int in_period = step % flow.steps_per_period();  // inputs are T-periodic
    model::explicit_rk_step(
        method, [&](int i, const Vec& zs, Vec& ki) { rhs((in_period + method.c[i]) * h, zs, ki); },
        h, z, k, stage);
  }
  end->resize(n);
  jacobian->resize(n, N);
  for (int i = 0; i < n; ++i) {
    (*end)[i] = z[i].a;
    jacobian->row(i) = z[i].v.transpose();
  }
}

}  // namespace anguilla::gait
