#include "runtime/model/reduced_dynamics_jacobian.h"

#include <array>
#include <cmath>

#include <Eigen/LU>

#include "runtime/model/link_kinematics.h"
#include "runtime/model/reduced_dynamics.h"

namespace anguilla::model {

namespace {

constexpr int kMaxJoints = kMaxLinks - 1;

// Derivative of the drag force law with respect to the velocity component.
double drag_slope(DragLaw law, double mu, double v) {
  return law == DragLaw::kLinear ? -mu : -2.0 * mu * std::abs(v);
}

}  // namespace

void state_derivative_and_jacobians(const EelParameters& params, const double* z, const double* u,
                                    double* zdot, Eigen::MatrixXd* f_z, Eigen::MatrixXd* f_u) {
  namespace si = state_index;
  const int n = params.n_links;
  const int s = params.shape_dim();
  const int b = params.body();
  const int nz = params.state_dim();
  const double d = params.half_length;
  const double m = params.mass;

  // The motion and the drag are those of state_derivative (reduced_dynamics.h), computed once.
  const BodyMotion<double> motion = body_motion(params, z + si::kP, z + si::kR, u);
  const LinkPoses<double>& poses = motion.poses;
  const LinkShapeVelocities<double>& v = motion.shape_velocities;
  const LockedInertia<double>& inertia = motion.inertia;
  const Eigen::Vector3d& p = motion.p;
  const Eigen::Vector3d& xi = motion.xi;
  std::array<LinkDrag<double>, kMaxLinks> link;
  const Eigen::Vector3d wrench = drag_wrench(params, motion, link.data());

  // dc[i][k] = d c_i / d r_k (also d c_dot_i / d u_k); dcd[i][k] = d c_dot_i / d r_k. Joint k
  // lies between link i and the body link (d beta_i / d r_k = 1) for the links beyond it
  // only, first_moved[k] .. last_moved[k]; the others' entries are zero.
  std::array<std::array<double, kMaxJoints>, kMaxLinks> dcx, dcy, dcdx, dcdy;
  std::array<int, kMaxJoints> first_moved{}, last_moved{};
  for (int k = 0; k < s; ++k) {
    const int outer = link_of_joint(k, b);
    first_moved[k] = outer > b ? outer : 0;
    last_moved[k] = outer > b ? n - 1 : outer;
    dcx[b][k] = dcy[b][k] = dcdx[b][k] = dcdy[b][k] = 0.0;
  }
  auto moves = [&](int i, int k) { return first_moved[k] <= i && i <= last_moved[k]; };
  auto walk = [&](int i, int inner, double sign) {
    for (int k = 0; k < s; ++k) {
      if (!moves(i, k)) {
        dcx[i][k] = dcy[i][k] = dcdx[i][k] = dcdy[i][k] = 0.0;
        continue;
      }
      const double mi = moves(inner, k) ? 1.0 : 0.0;
      // c_i = c_inner + sign d (e_inner + e_i); d e / d beta = (-sin, cos).
      dcx[i][k] = dcx[inner][k] - sign * d * (mi * poses.sin_beta[inner] + poses.sin_beta[i]);
      dcy[i][k] = dcy[inner][k] + sign * d * (mi * poses.cos_beta[inner] + poses.cos_beta[i]);
      // c_dot_i = c_dot_inner + sign d (beta_dot_inner e_perp_inner + beta_dot_i e_perp_i),
      // d e_perp / d beta = -e.
      dcdx[i][k] = dcdx[inner][k] - sign * d *
                                        (mi * v.beta_dot[inner] * poses.cos_beta[inner] +
                                         v.beta_dot[i] * poses.cos_beta[i]);
      dcdy[i][k] = dcdy[inner][k] - sign * d *
                                        (mi * v.beta_dot[inner] * poses.sin_beta[inner] +
                                         v.beta_dot[i] * poses.sin_beta[i]);
    }
  };
  for (int i = b + 1; i < n; ++i) walk(i, i - 1, 1.0);
  for (int i = b - 1; i >= 0; --i) walk(i, i + 1, -1.0);

  assemble_state_derivative(s, z[si::kTheta], xi, p, wrench, u, zdot);
  double ct, st;
  sin_cos(z[si::kTheta], &st, &ct);

  // Every column is linear in its direction's dp and link variations. The drag's response to
  // a body-velocity change dxi is one 3 x 3 matrix D (each link's centre velocity changes by
  // T_i dxi, T_i = [[1, 0, -cy_i], [0, 1, cx_i]]; its force by K_i = R_i diag(slope_par,
  // slope_perp) R_i^T times that; D = sum T_i^T K_i T_i). A link's own variation adds
  // K_i dv + beta g_i, g_i the force's change when the link turns at fixed velocity.
  struct LinkTerms {
    double kxx, kxy, kyy, gx, gy;
  };
  std::array<LinkTerms, kMaxLinks> terms;
  Eigen::Matrix3d drag_response = Eigen::Matrix3d::Zero();
  for (int i = 0; i < n; ++i) {
    const LinkDrag<double>& l = link[i];
    const double cb = poses.cos_beta[i], sb = poses.sin_beta[i];
    // d f / d v along and across the link.
    const double sp = drag_slope(params.drag, params.mu_par, l.v_par);
    const double sq = drag_slope(params.drag, params.mu_perp, l.v_perp);
    LinkTerms& t = terms[i];
    t.kxx = sp * cb * cb + sq * sb * sb;
    t.kxy = (sp - sq) * cb * sb;
    t.kyy = sp * sb * sb + sq * cb * cb;
    t.gx = cb * sp * l.v_perp + sb * sq * l.v_par - l.fy;
    t.gy = sb * sp * l.v_perp - cb * sq * l.v_par + l.fx;
    const double cx = poses.cx[i], cy = poses.cy[i];
    const double a0 = t.kxx, a1 = t.kxy, a2 = -cy * t.kxx + cx * t.kxy;
    const double b0 = t.kxy, b1 = t.kyy, b2 = -cy * t.kxy + cx * t.kyy;
    drag_response(0, 0) += a0;
    drag_response(0, 1) += a1;
    drag_response(0, 2) += a2;
    drag_response(1, 0) += b0;
    drag_response(1, 1) += b1;
    drag_response(1, 2) += b2;
    drag_response(2, 0) += -cy * a0 + cx * b0;
    drag_response(2, 1) += -cy * a1 + cx * b1;
    drag_response(2, 2) += -cy * a2 + cx * b2;
  }
  const Eigen::Matrix3d inertia_inverse = inertia.matrix().inverse();

  f_z->setZero(nz, nz);
  f_u->setZero(nz, s);
  // The column of (dp, dq + dI xi, the links' own drag change dw_links): dxi = I^-1 (dp - dq -
  // dI xi), dw = D dxi + dw_links.
  auto finish = [&](const Eigen::Vector3d& dp, const Eigen::Vector3d& dq_di,
                    const Eigen::Vector3d& dw_links, Eigen::Ref<Eigen::VectorXd> out) {
    const Eigen::Vector3d dxi = inertia_inverse * (dp - dq_di);
    const Eigen::Vector3d dw = drag_response * dxi + dw_links;
    out[si::kX] = ct * dxi[0] - st * dxi[1];
    out[si::kY] = st * dxi[0] + ct * dxi[1];
    out[si::kTheta] = dxi[2];
    out[si::kP] = dxi[2] * p[1] + xi[2] * dp[1] + dw[0];
    out[si::kP + 1] = -dxi[2] * p[0] - xi[2] * dp[0] + dw[1];
    out[si::kP + 2] = dxi[1] * p[0] + xi[1] * dp[0] - dxi[0] * p[1] - xi[0] * dp[1] + dw[2];
  };
  // theta: only the world-frame pose rate turns.
  (*f_z)(si::kX, si::kTheta) = -zdot[si::kY];
  (*f_z)(si::kY, si::kTheta) = zdot[si::kX];
  for (int k = 0; k < 3; ++k)
    finish(Eigen::Vector3d::Unit(k), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
           f_z->col(si::kP + k));
  // A shape direction: link i (of the moved ones) varies by (beta, cx, cy, cx_dot, cy_dot,
  // beta_dot) = e.
  auto shape_column = [&](int k, bool velocity, Eigen::Ref<Eigen::VectorXd> out) {
    double dq0 = 0.0, dq1 = 0.0, dq2 = 0.0, ds_x = 0.0, ds_y = 0.0, dj = 0.0;
    Eigen::Vector3d dw_links = Eigen::Vector3d::Zero();
    for (int i = first_moved[k]; i <= last_moved[k]; ++i) {
      const double beta = velocity ? 0.0 : 1.0, beta_dot = velocity ? 1.0 : 0.0;
      const double ex = velocity ? 0.0 : dcx[i][k], ey = velocity ? 0.0 : dcy[i][k];
      const double exd = velocity ? dcx[i][k] : dcdx[i][k];
      const double eyd = velocity ? dcy[i][k] : dcdy[i][k];
      const double cx = poses.cx[i], cy = poses.cy[i];
      ds_x += m * ex;
      ds_y += m * ey;
      dj += 2.0 * m * (cx * ex + cy * ey);
      dq0 += m * exd;
      dq1 += m * eyd;
      dq2 += params.inertia * beta_dot +
             m * (ex * v.cy_dot[i] + cx * eyd - ey * v.cx_dot[i] - cy * exd);
      const LinkTerms& t = terms[i];
      const double dvx = -xi[2] * ey + exd, dvy = xi[2] * ex + eyd;
      const double dfx = t.kxx * dvx + t.kxy * dvy + beta * t.gx;
      const double dfy = t.kxy * dvx + t.kyy * dvy + beta * t.gy;
      const LinkDrag<double>& l = link[i];
      dw_links[0] += dfx;
      dw_links[1] += dfy;
      dw_links[2] += ex * l.fy + cx * dfy - ey * l.fx - cy * dfx;
    }
    const Eigen::Vector3d dq_di(dq0 - ds_y * xi[2], dq1 + ds_x * xi[2],
                                dq2 - ds_y * xi[0] + ds_x * xi[1] + dj * xi[2]);
    finish(Eigen::Vector3d::Zero(), dq_di, dw_links, out);
  };
  for (int k = 0; k < s; ++k) {
    shape_column(k, false, f_z->col(si::kR + k));
    shape_column(k, true, f_u->col(k));
    (*f_u)(si::kR + k, k) = 1.0;
  }
}

}  // namespace anguilla::model
