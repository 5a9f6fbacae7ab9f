#pragma once
/// \file
/// The end-state Jacobian by automatic differentiation through the RK4 integrator: the whole
/// integration runs on ceres::Jet<double, N> with N = alpha_dim. The same discrete map as
/// GaitFlow, so the two agree to rounding; kept as the test (and benchmark rival) of
/// GaitFlow's forward sensitivities.

#include <cmath>
#include <stdexcept>

#include <ceres/jet.h>
#include <fmt/format.h>

#include "runtime/gait/gait_flow.h"
#include "runtime/model/integrators.h"
#include "runtime/model/reduced_dynamics.h"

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
  for (int k = 0; k < steps; ++k)
    model::rk4_step(rhs, (k % flow.steps_per_period()) * h, h, z);  // inputs are T-periodic
  end->resize(n);
  jacobian->resize(n, N);
  for (int i = 0; i < n; ++i) {
    (*end)[i] = z[i].a;
    jacobian->row(i) = z[i].v.transpose();
  }
}

}  // namespace anguilla::gait
