#pragma once
/// \file
/// Link kinematics of the eel chain in the body frame (see eel_parameters.h for frames).
///
/// For link i, beta_i is its orientation relative to the body link and c_i its centre, both
/// in the body frame. Walking outwards from the body link b (beta_b = 0, c_b = 0):
///   tail side (i > b): beta_i = beta_{i-1} + r_j,  c_i = c_{i-1} + d (e(beta_{i-1}) + e(beta_i))
///   head side (i < b): beta_i = beta_{i+1} + r_j,  c_i = c_{i+1} - d (e(beta_{i+1}) + e(beta_i))
/// with e(a) = (cos a, sin a). For n = 5 this is the paper's link-position formula.
/// Templated on the scalar so ceres::Jet passes through.

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "runtime/model/angles.h"
#include "runtime/model/eel_parameters.h"

namespace anguilla::model {

/// Joint index of link i (i != body): joints are ordered by their outer link.
inline int joint_of_link(int link, int body) { return link < body ? link : link - 1; }
/// Outer link of joint j.
inline int link_of_joint(int joint, int body) { return joint < body ? joint : joint + 1; }

/// Poses of every link in the body frame.
template <typename T>
struct LinkPoses {
  int n = 0;
  std::array<T, kMaxLinks> beta;      ///< orientation relative to the body link [rad]
  std::array<T, kMaxLinks> cx;        ///< centre, body-frame x
  std::array<T, kMaxLinks> cy;        ///< centre, body-frame y
  std::array<T, kMaxLinks> cos_beta;  ///< cos(beta), kept: every user needs it
  std::array<T, kMaxLinks> sin_beta;
};

/// Velocities of every link in the body frame caused by the shape velocity u = rdot alone
/// (body frame held fixed): S_i(r) u, where S_i is link i's shape Jacobian.
template <typename T>
struct LinkShapeVelocities {
  std::array<T, kMaxLinks> beta_dot;
  std::array<T, kMaxLinks> cx_dot;
  std::array<T, kMaxLinks> cy_dot;
};

/// Link poses in the body frame for joint angles r (length n - 1).
template <typename T>
LinkPoses<T> link_poses_in_body_frame(const EelParameters& params, const T* r) {
  const int n = params.n_links;
  const int b = params.body();
  const double d = params.half_length;
  LinkPoses<T> p;
  p.n = n;
  p.beta[b] = T(0.0);
  p.cos_beta[b] = T(1.0);
  p.sin_beta[b] = T(0.0);
  p.cx[b] = T(0.0);
  p.cy[b] = T(0.0);
  for (int i = b + 1; i < n; ++i) {
    p.beta[i] = p.beta[i - 1] + r[joint_of_link(i, b)];
    sin_cos(p.beta[i], &p.sin_beta[i], &p.cos_beta[i]);
    p.cx[i] = p.cx[i - 1] + d * (p.cos_beta[i - 1] + p.cos_beta[i]);
    p.cy[i] = p.cy[i - 1] + d * (p.sin_beta[i - 1] + p.sin_beta[i]);
  }
  for (int i = b - 1; i >= 0; --i) {
    p.beta[i] = p.beta[i + 1] + r[joint_of_link(i, b)];
    sin_cos(p.beta[i], &p.sin_beta[i], &p.cos_beta[i]);
    p.cx[i] = p.cx[i + 1] - d * (p.cos_beta[i + 1] + p.cos_beta[i]);
    p.cy[i] = p.cy[i + 1] - d * (p.sin_beta[i + 1] + p.sin_beta[i]);
  }
  return p;
}

/// S_i(r) u for every link: the time derivative of link_poses_in_body_frame along r' = u.
template <typename T>
LinkShapeVelocities<T> link_shape_velocities(const EelParameters& params, const LinkPoses<T>& p,
                                             const T* u) {
  const int n = params.n_links;
  const int b = params.body();
  const double d = params.half_length;
  LinkShapeVelocities<T> v;
  v.beta_dot[b] = T(0.0);
  v.cx_dot[b] = T(0.0);
  v.cy_dot[b] = T(0.0);
  // d/dt e(beta) = beta_dot * (-sin beta, cos beta)
  for (int i = b + 1; i < n; ++i) {
    v.beta_dot[i] = v.beta_dot[i - 1] + u[joint_of_link(i, b)];
    v.cx_dot[i] = v.cx_dot[i - 1] -
                  d * (v.beta_dot[i - 1] * p.sin_beta[i - 1] + v.beta_dot[i] * p.sin_beta[i]);
    v.cy_dot[i] = v.cy_dot[i - 1] +
                  d * (v.beta_dot[i - 1] * p.cos_beta[i - 1] + v.beta_dot[i] * p.cos_beta[i]);
  }
  for (int i = b - 1; i >= 0; --i) {
    v.beta_dot[i] = v.beta_dot[i + 1] + u[joint_of_link(i, b)];
    v.cx_dot[i] = v.cx_dot[i + 1] +
                  d * (v.beta_dot[i + 1] * p.sin_beta[i + 1] + v.beta_dot[i] * p.sin_beta[i]);
    v.cy_dot[i] = v.cy_dot[i + 1] -
                  d * (v.beta_dot[i + 1] * p.cos_beta[i + 1] + v.beta_dot[i] * p.cos_beta[i]);
  }
  return v;
}

/// Shape Jacobian of link i: the 3 x (n-1) matrix S_i with (cx_dot, cy_dot, beta_dot) = S_i u.
template <typename T>
Eigen::Matrix<T, 3, Eigen::Dynamic, 0, 3, kMaxLinks - 1> link_shape_jacobian(
    const EelParameters& params, const LinkPoses<T>& poses, int link) {
  const int s = params.shape_dim();
  Eigen::Matrix<T, 3, Eigen::Dynamic, 0, 3, kMaxLinks - 1> jac(3, s);
  std::array<T, kMaxLinks - 1> unit;
  for (int j = 0; j < s; ++j) {
    unit.fill(T(0.0));
    unit[j] = T(1.0);
    const LinkShapeVelocities<T> v = link_shape_velocities(params, poses, unit.data());
    jac(0, j) = v.cx_dot[link];
    jac(1, j) = v.cy_dot[link];
    jac(2, j) = v.beta_dot[link];
  }
  return jac;
}

/// Converts relative angles psi_k = theta_{k+1} - theta_k (k along the chain, head to tail)
/// to joint angles r in the paper's convention: head-side joints flip sign.
template <typename T>
void joint_angles_from_relative(const EelParameters& params, const T* psi, T* r) {
  const int b = params.body();
  for (int j = 0; j < params.shape_dim(); ++j) r[j] = j < b ? T(-psi[j]) : T(psi[j]);
}

/// Inverse of joint_angles_from_relative (the map is its own inverse).
template <typename T>
void relative_angles_from_joint(const EelParameters& params, const T* r, T* psi) {
  joint_angles_from_relative(params, r, psi);
}

}  // namespace anguilla::model
