#pragma once
/// \file
/// Reduced dynamics of the eel: the affine control system zdot = f(z) + B(z) u.
///
/// State z = (g, p, r) (layout in eel_parameters.h), input u = rdot (joint velocities).
/// With body velocity xi = g^-1 gdot = (v_x, v_y, omega) in the body frame,
///   xi   = I(r)^-1 (p - I_A(r) u) = -A(r) u + I(r)^-1 p     local connection A = I^-1 I_A
///   pdot = ad*_xi p + W_drag(r, u, xi)
///   rdot = u
/// where I(r) is the locked inertia (whole chain, body frame, about the body link centre),
/// I_A(r) the inertia coupling of shape velocity into body momentum, and for SE(2)
///   ad*_xi p = (omega p_y, -omega p_x, v_y p_x - v_x p_y)
/// (the body-frame form of conservation of world linear and angular momentum).
/// W_drag is the wrench about the body link centre of the point drag forces at the link
/// centres, each split parallel/perpendicular to its link.
///
/// For linear drag zdot is affine in u: f(z) = zdot(z, 0) and B(z) e_j = zdot(z, e_j) - f(z).
/// For quadratic drag it is not affine; state_derivative is the general form.

#include <cmath>

#include <Eigen/Core>

#include "runtime/model/angles.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/link_kinematics.h"

namespace anguilla::model {

template <typename T>
using StateVector = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMaxLinks + 5, 1>;
template <typename T>
using ShapeVector = Eigen::Matrix<T, Eigen::Dynamic, 1, 0, kMaxLinks - 1, 1>;
template <typename T>
using ConnectionMatrix = Eigen::Matrix<T, 3, Eigen::Dynamic, 0, 3, kMaxLinks - 1>;

/// Mass-weighted sums of the link poses that make up the locked inertia
///   I = [[M, 0, -S_y], [0, M, S_x], [-S_y, S_x, J_tot]]
/// with M = n m, S = m sum c_i, J_tot = sum (J + m |c_i|^2).
template <typename T>
struct LockedInertia {
  double total_mass;
  T s_x, s_y, j_total;

  Eigen::Matrix<T, 3, 3> matrix() const {
    Eigen::Matrix<T, 3, 3> m;
    m << T(total_mass), T(0.0), -s_y, T(0.0), T(total_mass), s_x, -s_y, s_x, j_total;
    return m;
  }

  /// I^-1 q by the Schur complement on the angular row (I is symmetric positive definite).
  Eigen::Matrix<T, 3, 1> solve(const Eigen::Matrix<T, 3, 1>& q) const {
    const T schur = j_total - (s_x * s_x + s_y * s_y) / total_mass;
    const T omega = (q[2] - (-s_y * q[0] + s_x * q[1]) / total_mass) / schur;
    Eigen::Matrix<T, 3, 1> xi;
    xi[0] = (q[0] + s_y * omega) / total_mass;
    xi[1] = (q[1] - s_x * omega) / total_mass;
    xi[2] = omega;
    return xi;
  }
};

template <typename T>
LockedInertia<T> locked_inertia(const EelParameters& params, const LinkPoses<T>& poses) {
  LockedInertia<T> inertia;
  inertia.total_mass = params.n_links * params.mass;
  inertia.s_x = T(0.0);
  inertia.s_y = T(0.0);
  inertia.j_total = T(0.0);
  for (int i = 0; i < poses.n; ++i) {
    inertia.s_x += params.mass * poses.cx[i];
    inertia.s_y += params.mass * poses.cy[i];
    inertia.j_total +=
        params.inertia + params.mass * (poses.cx[i] * poses.cx[i] + poses.cy[i] * poses.cy[i]);
  }
  return inertia;
}

/// I_A(r) u: body momentum carried by the shape velocity alone (xi = 0).
template <typename T>
Eigen::Matrix<T, 3, 1> shape_momentum(const EelParameters& params, const LinkPoses<T>& poses,
                                      const LinkShapeVelocities<T>& v) {
  Eigen::Matrix<T, 3, 1> q = Eigen::Matrix<T, 3, 1>::Zero();
  for (int i = 0; i < poses.n; ++i) {
    q[0] += params.mass * v.cx_dot[i];
    q[1] += params.mass * v.cy_dot[i];
    q[2] += params.inertia * v.beta_dot[i] +
            params.mass * (poses.cx[i] * v.cy_dot[i] - poses.cy[i] * v.cx_dot[i]);
  }
  return q;
}

/// Local form of the mechanical connection A(r) (3 x s): xi = -A(r) u + I(r)^-1 p.
template <typename T>
ConnectionMatrix<T> local_connection(const EelParameters& params, const T* r) {
  const LinkPoses<T> poses = link_poses_in_body_frame(params, r);
  const LockedInertia<T> inertia = locked_inertia(params, poses);
  const int s = params.shape_dim();
  ConnectionMatrix<T> a(3, s);
  std::array<T, kMaxLinks - 1> unit;
  for (int j = 0; j < s; ++j) {
    unit.fill(T(0.0));
    unit[j] = T(1.0);
    const auto v = link_shape_velocities(params, poses, unit.data());
    a.col(j) = inertia.solve(shape_momentum(params, poses, v));
  }
  return a;
}

/// Drag force law applied to one velocity component.
template <typename T>
T drag_force(DragLaw law, double mu, const T& v) {
  using std::abs;
  return law == DragLaw::kLinear ? T(-mu * v) : T(-mu * v * abs(v));
}

/// The chain's motion at momentum p, shape r and shape velocity u: link poses and shape
/// velocities (body frame), the locked inertia, and the body velocity
/// xi = I(r)^-1 (p - I_A(r) u) = (v_x, v_y, omega) in the body frame. Computed once, shared by
/// state_derivative and its hand-derived Jacobian (reduced_dynamics_jacobian.h).
template <typename T>
struct BodyMotion {
  /// Members built in place (no copies of the link arrays: this runs 4 times per RK4 step).
  BodyMotion(const EelParameters& params, const T* momentum, const T* r, const T* u)
      : poses(link_poses_in_body_frame(params, r)),
        shape_velocities(link_shape_velocities(params, poses, u)),
        inertia(locked_inertia(params, poses)),
        p(momentum[0], momentum[1], momentum[2]),
        xi(inertia.solve(p - shape_momentum(params, poses, shape_velocities))) {}

  LinkPoses<T> poses;
  LinkShapeVelocities<T> shape_velocities;
  LockedInertia<T> inertia;
  Eigen::Matrix<T, 3, 1> p;   ///< body momentum (p_x, p_y, p_theta)
  Eigen::Matrix<T, 3, 1> xi;  ///< body velocity (v_x, v_y, omega)
};

template <typename T>
BodyMotion<T> body_motion(const EelParameters& params, const T* p, const T* r, const T* u) {
  return BodyMotion<T>(params, p, r, u);
}

/// Body velocity xi (body frame) from the momentum p, the shape r and the shape velocity u.
template <typename T>
Eigen::Matrix<T, 3, 1> body_velocity(const EelParameters& params, const T* p, const T* r,
                                     const T* u) {
  return body_motion(params, p, r, u).xi;
}

/// The drag on one link: its centre's velocity (v_x, v_y in the body frame) split along the
/// link (v_par) and across it (v_perp), the drag forces along those directions and the force
/// in the body frame (f_x, f_y).
template <typename T>
struct LinkDrag {
  T vx, vy;
  T v_par, v_perp;
  T f_par, f_perp;
  T fx, fy;
};

/// The drag on link i under the motion m (point drag at the link centre, drag_force per
/// direction).
template <typename T>
LinkDrag<T> link_drag(const EelParameters& params, const BodyMotion<T>& m, int i) {
  const LinkPoses<T>& poses = m.poses;
  const LinkShapeVelocities<T>& v = m.shape_velocities;
  LinkDrag<T> d;
  d.vx = m.xi[0] - m.xi[2] * poses.cy[i] + v.cx_dot[i];
  d.vy = m.xi[1] + m.xi[2] * poses.cx[i] + v.cy_dot[i];
  const T& cb = poses.cos_beta[i];
  const T& sb = poses.sin_beta[i];
  d.v_par = d.vx * cb + d.vy * sb;
  d.v_perp = -d.vx * sb + d.vy * cb;
  d.f_par = drag_force(params.drag, params.mu_par, d.v_par);
  d.f_perp = drag_force(params.drag, params.mu_perp, d.v_perp);
  d.fx = d.f_par * cb - d.f_perp * sb;
  d.fy = d.f_par * sb + d.f_perp * cb;
  return d;
}

/// The drag wrench (f_x, f_y, torque) about the body link centre in the body frame: the sum
/// of link_drag over the links; `links` (optional, n_links entries) receives each link's.
template <typename T>
Eigen::Matrix<T, 3, 1> drag_wrench(const EelParameters& params, const BodyMotion<T>& m,
                                   LinkDrag<T>* links = nullptr) {
  Eigen::Matrix<T, 3, 1> wrench = Eigen::Matrix<T, 3, 1>::Zero();
  for (int i = 0; i < m.poses.n; ++i) {
    const LinkDrag<T> d = link_drag(params, m, i);
    wrench[0] += d.fx;
    wrench[1] += d.fy;
    wrench[2] += m.poses.cx[i] * d.fy - m.poses.cy[i] * d.fx;
    if (links) links[i] = d;
  }
  return wrench;
}

/// The last step of state_derivative: gdot = g xi, pdot = ad*_xi p + W, rdot = u.
template <typename T>
void assemble_state_derivative(int shape_dim, const T& theta, const Eigen::Matrix<T, 3, 1>& xi,
                               const Eigen::Matrix<T, 3, 1>& p,
                               const Eigen::Matrix<T, 3, 1>& wrench, const T* u, T* zdot) {
  namespace si = state_index;
  T ct, st;
  sin_cos(theta, &st, &ct);
  zdot[si::kX] = ct * xi[0] - st * xi[1];
  zdot[si::kY] = st * xi[0] + ct * xi[1];
  zdot[si::kTheta] = xi[2];
  zdot[si::kP] = xi[2] * p[1] + wrench[0];
  zdot[si::kP + 1] = -xi[2] * p[0] + wrench[1];
  zdot[si::kP + 2] = xi[1] * p[0] - xi[0] * p[1] + wrench[2];
  for (int j = 0; j < shape_dim; ++j) zdot[si::kR + j] = u[j];
}

/// zdot = f(z) + B(z) u for the state z (length params.state_dim()) and joint velocities u.
template <typename T>
void state_derivative(const EelParameters& params, const T* z, const T* u, T* zdot) {
  namespace si = state_index;
  const BodyMotion<T> m = body_motion(params, z + si::kP, z + si::kR, u);
  assemble_state_derivative(params.shape_dim(), z[si::kTheta], m.xi, m.p, drag_wrench(params, m), u,
                            zdot);
}

/// Drift f(z) (linear drag: the exact affine split; quadratic drag: zdot at u = 0).
template <typename T>
StateVector<T> drift(const EelParameters& params, const StateVector<T>& z) {
  StateVector<T> f(params.state_dim());
  const ShapeVector<T> zero = ShapeVector<T>::Zero(params.shape_dim());
  state_derivative(params, z.data(), zero.data(), f.data());
  return f;
}

/// Control matrix B(z) (state_dim x s) for linear drag, where zdot is affine in u.
template <typename T>
Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLinks + 5, kMaxLinks - 1> control_matrix(
    const EelParameters& params, const StateVector<T>& z) {
  const int s = params.shape_dim();
  const StateVector<T> f = drift(params, z);
  Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, 0, kMaxLinks + 5, kMaxLinks - 1> b(
      params.state_dim(), s);
  StateVector<T> zdot(params.state_dim());
  for (int j = 0; j < s; ++j) {
    ShapeVector<T> e = ShapeVector<T>::Zero(s);
    e[j] = T(1.0);
    state_derivative(params, z.data(), e.data(), zdot.data());
    b.col(j) = zdot - f;
  }
  return b;
}

/// Momentum of the whole chain in the world frame: (P_x, P_y, L) with L the angular momentum
/// about the world origin. Conserved when there is no drag.
template <typename T>
Eigen::Matrix<T, 3, 1> world_momentum(const T* z) {
  namespace si = state_index;
  T ct, st;
  sin_cos(z[si::kTheta], &st, &ct);
  const T px = ct * z[si::kP] - st * z[si::kP + 1];
  const T py = st * z[si::kP] + ct * z[si::kP + 1];
  Eigen::Matrix<T, 3, 1> w;
  w << px, py, z[si::kP + 2] + z[si::kX] * py - z[si::kY] * px;
  return w;
}

}  // namespace anguilla::model
