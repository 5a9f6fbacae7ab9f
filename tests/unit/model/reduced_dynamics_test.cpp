#include "runtime/model/reduced_dynamics.h"

#include <ceres/jet.h>
#include <gtest/gtest.h>
#include <Eigen/Dense>

#include "runtime/model/integrators.h"
#include "tests/unit/model/paper_chain.h"
#include "tests/unit/model/periodic_input.h"

namespace anguilla::model {
namespace {

using Vec = StateVector<double>;
constexpr double kTwoPi = 6.283185307179586;

Vec simulate_reduced(const EelParameters& params, const testing::PeriodicInput& in, Vec z0,
                     double t1) {
  auto rhs = [&](double t, const Vec& z, Vec& zdot) {
    double u[kMaxLinks];
    in.velocity(t, u);
    state_derivative(params, z.data(), u, zdot.data());
  };
  return integrate_adaptive(rhs, z0, 0.0, t1);
}

Vec initial_state(const EelParameters& params, const testing::PeriodicInput& in,
                  const Eigen::Vector3d& pose, const Eigen::Vector3d& p) {
  Vec z = Vec::Zero(params.state_dim());
  z.head<3>() = pose;
  z.segment<3>(state_index::kP) = p;
  for (int j = 0; j < params.shape_dim(); ++j) z[state_index::kR + j] = in.r0[j];
  return z;
}

// With no drag the chain's world momentum (linear and angular about the origin) is a
// constant of the motion whatever the shape does.
TEST(ReducedDynamics, ConservesWorldMomentumWithoutDrag) {
  EelParameters params;
  params.mu_par = 0.0;
  params.mu_perp = 0.0;
  for (unsigned seed : {1u, 2u, 3u}) {
    const testing::PeriodicInput in(4, 3, seed);
    const Vec z0 = initial_state(params, in, {0.3, -0.2, 0.5}, {0.4, -0.1, 0.25});
    const Vec z1 = simulate_reduced(params, in, z0, kTwoPi);
    const Eigen::Vector3d m0 = world_momentum(z0.data());
    const Eigen::Vector3d m1 = world_momentum(z1.data());
    EXPECT_LT((m1 - m0).norm(), 1e-10) << "seed " << seed << " drift " << (m1 - m0).transpose();
    // The test can fail: the body did move and the body-frame momentum did change.
    EXPECT_GT((z1.head<3>() - z0.head<3>()).norm(), 0.1);
    EXPECT_GT((z1.segment<3>(3) - z0.segment<3>(3)).norm(), 1e-3);
  }
}

// --- An independent formulation: Euler-Lagrange in generalised coordinates q = (x, y, theta, r)
// with the world-frame kinetic energy T(q, qdot) summed over links (paper_chain.h), drag as
// generalised forces Q = sum J_i^T F_i, the shape prescribed. With P = dT/dqdot_g the momenta
// conjugate to g = (x, y, theta), the group rows of the Euler-Lagrange equations read
//   dP/dt = dT/dg + Q_g,   dT/dx = dT/dy = 0 (translation invariance),
// dT/dtheta != 0 in general (x, y velocities are world-frame). The state is
// w = (x, y, theta, P_x, P_y, P_theta): P_x, P_y the world linear momentum, P_theta the angular
// momentum about the body link centre. Link Jacobians come from ceres::Jet; dT/dtheta from a
// fourth-order central difference (h = 1e-3: truncation ~1e-12, far below the 1e-8 checked).
struct EulerLagrangeEel {
  const EelParameters& params;
  const testing::PeriodicInput& input;

  using Jet = ceres::Jet<double, 7>;

  struct Links {
    Eigen::Matrix<double, 3, 7> jac[5];  // d(x_i, y_i, theta_i)/dq
    double heading[5];
  };

  Links links(const double* qd) const {
    Jet q[7];
    for (int k = 0; k < 7; ++k) q[k] = Jet(qd[k], k);
    Links out;
    for (int i = 1; i <= 5; ++i) {
      Jet xi, yi, thi;
      testing::paper_link_pose(q, i, params.half_length, &xi, &yi, &thi);
      out.jac[i - 1].row(0) = xi.v.transpose();
      out.jac[i - 1].row(1) = yi.v.transpose();
      out.jac[i - 1].row(2) = thi.v.transpose();
      out.heading[i - 1] = thi.a;
    }
    return out;
  }

  double kinetic_energy(const double* q, const Eigen::Matrix<double, 7, 1>& qdot) const {
    const Links l = links(q);
    double t = 0.0;
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector3d v = l.jac[i] * qdot;
      t += 0.5 * params.mass * v.head<2>().squaredNorm() + 0.5 * params.inertia * v[2] * v[2];
    }
    return t;
  }

  void operator()(double t, const Eigen::Matrix<double, 6, 1>& w,
                  Eigen::Matrix<double, 6, 1>& wdot) const {
    double r[4], rdot[4];
    input.shape(t, r);
    input.velocity(t, rdot);
    const double q[7] = {w[0], w[1], w[2], r[0], r[1], r[2], r[3]};
    const Links l = links(q);
    Eigen::Matrix<double, 7, 7> mass = Eigen::Matrix<double, 7, 7>::Zero();
    const Eigen::Vector3d m(params.mass, params.mass, params.inertia);
    for (int i = 0; i < 5; ++i) mass += l.jac[i].transpose() * m.asDiagonal() * l.jac[i];
    const Eigen::Map<const Eigen::Vector4d> rd(rdot);
    const Eigen::Vector3d gdot =
        mass.topLeftCorner<3, 3>().ldlt().solve(w.tail<3>() - mass.topRightCorner<3, 4>() * rd);
    Eigen::Matrix<double, 7, 1> qdot;
    qdot << gdot, rd;
    Eigen::Vector3d q_force = Eigen::Vector3d::Zero();
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector2d v = l.jac[i].topRows<2>() * qdot;
      const Eigen::Vector2d e(std::cos(l.heading[i]), std::sin(l.heading[i]));
      const Eigen::Vector2d n(-e[1], e[0]);
      const Eigen::Vector2d f = drag_force(params.drag, params.mu_par, v.dot(e)) * e +
                                drag_force(params.drag, params.mu_perp, v.dot(n)) * n;
      q_force += (l.jac[i].topRows<2>().transpose() * f).head<3>();
    }
    const double h = 1e-3;
    auto t_at = [&](double dtheta) {
      double qs[7];
      std::copy(q, q + 7, qs);
      qs[2] += dtheta;
      return kinetic_energy(qs, qdot);
    };
    const double dt_dtheta = (t_at(-2 * h) - 8 * t_at(-h) + 8 * t_at(h) - t_at(2 * h)) / (12 * h);
    wdot << gdot, q_force + Eigen::Vector3d(0.0, 0.0, dt_dtheta);
  }
};

class AgainstEulerLagrange : public ::testing::TestWithParam<DragLaw> {};

TEST_P(AgainstEulerLagrange, BodyTrajectoryMatchesTo1e8) {
  EelParameters params;
  params.drag = GetParam();
  const testing::PeriodicInput in(4, 3, 11);
  const Eigen::Vector3d pose(0.2, 0.1, -0.4);
  const Eigen::Vector3d p(0.3, 0.2, -0.1);
  const Vec z0 = initial_state(params, in, pose, p);
  const auto conjugate_momentum = [](const Vec& z) {
    const Eigen::Vector3d world = world_momentum(z.data());
    return Eigen::Vector3d(world[0], world[1], z[state_index::kP + 2]);
  };
  Eigen::Matrix<double, 6, 1> w0;
  w0 << pose, conjugate_momentum(z0);
  const EulerLagrangeEel el{params, in};
  for (double t1 : {1.0, kTwoPi}) {
    const Vec z1 = simulate_reduced(params, in, z0, t1);
    const Eigen::Matrix<double, 6, 1> w1 = integrate_adaptive(el, w0, 0.0, t1);
    EXPECT_LT((z1.head<3>() - w1.head<3>()).norm(), 1e-8)
        << "t=" << t1 << " reduced " << z1.head<3>().transpose() << " EL "
        << w1.head<3>().transpose();
    EXPECT_LT((conjugate_momentum(z1) - w1.tail<3>()).norm(), 1e-8) << "t=" << t1;
  }
}

INSTANTIATE_TEST_SUITE_P(DragLaws, AgainstEulerLagrange,
                         ::testing::Values(DragLaw::kLinear, DragLaw::kQuadratic),
                         [](const ::testing::TestParamInfo<DragLaw>& info) {
                           return std::string(to_string(info.param));  // "linear", "quadratic"
                         });

// Reflecting the shape and its motion (r -> -r) reflects the path about the x axis.
TEST(ReducedDynamics, MirroredGaitGivesTheMirroredPath) {
  EelParameters params;
  const testing::PeriodicInput in(4, 2, 5);
  const testing::PeriodicInput mirror = in.mirrored();
  const Vec z =
      simulate_reduced(params, in, initial_state(params, in, {0, 0, 0}, {0, 0, 0}), kTwoPi);
  const Vec zm =
      simulate_reduced(params, mirror, initial_state(params, mirror, {0, 0, 0}, {0, 0, 0}), kTwoPi);
  EXPECT_NEAR(zm[0], z[0], 1e-11);
  EXPECT_NEAR(zm[1], -z[1], 1e-11);
  EXPECT_NEAR(zm[2], -z[2], 1e-11);
  EXPECT_NEAR(zm[3], z[3], 1e-11);
  EXPECT_NEAR(zm[4], -z[4], 1e-11);
  EXPECT_NEAR(zm[5], -z[5], 1e-11);
  EXPECT_GT(std::abs(z[1]) + std::abs(z[2]), 1e-3);  // the path is not trivially symmetric
}

// xi = -A(r) u + I(r)^-1 p, and I(r) is the sum of the links' inertias seen from the body.
TEST(ReducedDynamics, ConnectionFormMatchesBodyVelocity) {
  EelParameters params;
  params.n_links = 6;
  const double r[5] = {0.3, -0.5, 0.8, 0.1, -0.2};
  const double u[5] = {0.7, 0.1, -0.4, 1.1, 0.5};
  const double p[3] = {0.2, -0.3, 0.4};
  const Eigen::Vector3d xi = body_velocity(params, p, r, u);
  const auto a = local_connection(params, r);
  const auto poses = link_poses_in_body_frame(params, r);
  const Eigen::Matrix3d inertia = locked_inertia(params, poses).matrix();
  const Eigen::Map<const Eigen::Matrix<double, 5, 1>> um(u);
  const Eigen::Vector3d expected = -a * um + inertia.inverse() * Eigen::Vector3d(p[0], p[1], p[2]);
  EXPECT_LT((xi - expected).norm(), 1e-13);
  // ...and state_derivative, which computes xi on its own, agrees (at theta = 0, gdot = xi).
  double z[11] = {0.0, 0.0, 0.0, p[0], p[1], p[2]};
  std::copy(r, r + 5, z + 6);
  double zdot[11];
  state_derivative(params, z, u, zdot);
  EXPECT_LT((Eigen::Vector3d(zdot[0], zdot[1], zdot[2]) - expected).norm(), 1e-13);
  // Locked inertia from its definition sum T_i^T M_i T_i.
  Eigen::Matrix3d direct = Eigen::Matrix3d::Zero();
  for (int i = 0; i < 6; ++i) {
    Eigen::Matrix3d ti;
    ti << 1, 0, -poses.cy[i], 0, 1, poses.cx[i], 0, 0, 1;
    direct += ti.transpose() *
              Eigen::Vector3d(params.mass, params.mass, params.inertia).asDiagonal() * ti;
  }
  EXPECT_LT((direct - inertia).norm(), 1e-13);
}

// zdot = f(z) + B(z) u exactly for linear drag; quadratic drag is not affine in u.
TEST(ReducedDynamics, LinearDragIsAffineInTheInput) {
  EelParameters params;
  Vec z(10);
  z << 0.1, 0.2, 0.3, 0.4, -0.5, 0.6, 0.2, -0.3, 0.4, 0.1;
  Vec u(4);
  u << 0.9, -0.2, 0.3, 1.5;
  Vec zdot(10);
  state_derivative(params, z.data(), u.data(), zdot.data());
  EXPECT_LT((drift(params, z) + control_matrix(params, z) * u - zdot).norm(), 1e-8);
  params.drag = DragLaw::kQuadratic;
  state_derivative(params, z.data(), u.data(), zdot.data());
  EXPECT_GT((drift(params, z) + control_matrix(params, z) * u - zdot).norm(), 1e-3);
}

}  // namespace
}  // namespace anguilla::model
