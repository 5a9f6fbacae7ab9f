#include "runtime/model/reduced_dynamics_jacobian.h"

#include <array>
#include <cmath>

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
  std::array<double, kMaxLinks> slope_par{}, slope_perp{};  // d f / d v per link and direction
  for (int i = 0; i < n; ++i) {
    slope_par[i] = drag_slope(params.drag, params.mu_par, link[i].v_par);
    slope_perp[i] = drag_slope(params.drag, params.mu_perp, link[i].v_perp);
  }

  // on_path[i][k]: joint k lies between link i and the body link (d beta_i / d r_k).
  // dc[i][k] = d c_i / d r_k (also d c_dot_i / d u_k); dcd[i][k] = d c_dot_i / d r_k.
  std::array<std::array<bool, kMaxJoints>, kMaxLinks> on_path{};
  std::array<std::array<double, kMaxJoints>, kMaxLinks> dcx{}, dcy{}, dcdx{}, dcdy{};
  auto walk = [&](int i, int inner, double sign) {
    const int own = joint_of_link(i, b);
    for (int k = 0; k < s; ++k) {
      on_path[i][k] = on_path[inner][k] || k == own;
      const double mi = on_path[inner][k] ? 1.0 : 0.0;
      const double mo = on_path[i][k] ? 1.0 : 0.0;
      // c_i = c_inner + sign d (e_inner + e_i); d e / d beta = (-sin, cos).
      dcx[i][k] = dcx[inner][k] - sign * d * (mi * poses.sin_beta[inner] + mo * poses.sin_beta[i]);
      dcy[i][k] = dcy[inner][k] + sign * d * (mi * poses.cos_beta[inner] + mo * poses.cos_beta[i]);
      // c_dot_i = c_dot_inner + sign d (beta_dot_inner e_perp_inner + beta_dot_i e_perp_i),
      // d e_perp / d beta = -e.
      dcdx[i][k] = dcdx[inner][k] - sign * d *
                                        (mi * v.beta_dot[inner] * poses.cos_beta[inner] +
                                         mo * v.beta_dot[i] * poses.cos_beta[i]);
      dcdy[i][k] = dcdy[inner][k] - sign * d *
                                        (mi * v.beta_dot[inner] * poses.sin_beta[inner] +
                                         mo * v.beta_dot[i] * poses.sin_beta[i]);
    }
  };
  for (int i = b + 1; i < n; ++i) walk(i, i - 1, 1.0);
  for (int i = b - 1; i >= 0; --i) walk(i, i + 1, -1.0);

  assemble_state_derivative(s, z[si::kTheta], xi, p, wrench, u, zdot);
  const double ct = std::cos(z[si::kTheta]), st = std::sin(z[si::kTheta]);

  f_z->setZero(nz, nz);
  f_u->setZero(nz, s);
  // The derivative of link i's quantities along one direction (a joint angle r_k or a joint
  // velocity u_k): its angle beta, centre c, centre velocity c_dot and angular velocity.
  struct LinkVariation {
    double beta = 0.0, cx = 0.0, cy = 0.0, cx_dot = 0.0, cy_dot = 0.0, beta_dot = 0.0;
  };
  // One directional derivative: the link variations are given by `link_variation(i)`, dp and
  // dtheta by the caller; d(I_A u) and dI xi follow from the link variations.
  auto column = [&](const Eigen::Vector3d& dp, auto&& link_variation,
                    Eigen::Ref<Eigen::VectorXd> out, double dtheta, bool shape_moves) {
    Eigen::Vector3d dq = Eigen::Vector3d::Zero();  // d(I_A u)
    double ds_x = 0.0, ds_y = 0.0, dj = 0.0;       // dI
    std::array<LinkVariation, kMaxLinks> dl{};
    if (shape_moves) {
      for (int i = 0; i < n; ++i) {
        LinkVariation& e = dl[i];
        e = link_variation(i);
        ds_x += m * e.cx;
        ds_y += m * e.cy;
        dj += 2.0 * m * (poses.cx[i] * e.cx + poses.cy[i] * e.cy);
        dq[0] += m * e.cx_dot;
        dq[1] += m * e.cy_dot;
        dq[2] += params.inertia * e.beta_dot + m * (e.cx * v.cy_dot[i] + poses.cx[i] * e.cy_dot -
                                                    e.cy * v.cx_dot[i] - poses.cy[i] * e.cx_dot);
      }
    }
    const Eigen::Vector3d di_xi(-ds_y * xi[2], ds_x * xi[2],
                                -ds_y * xi[0] + ds_x * xi[1] + dj * xi[2]);
    const Eigen::Vector3d dxi = inertia.solve(dp - dq - di_xi);
    Eigen::Vector3d dw = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const LinkDrag<double>& l = link[i];
      const LinkVariation& e = dl[i];
      const double cb = poses.cos_beta[i], sb = poses.sin_beta[i];
      const double dvx = dxi[0] - dxi[2] * poses.cy[i] - xi[2] * e.cy + e.cx_dot;
      const double dvy = dxi[1] + dxi[2] * poses.cx[i] + xi[2] * e.cx + e.cy_dot;
      const double dv_par = dvx * cb + dvy * sb + l.v_perp * e.beta;
      const double dv_perp = -dvx * sb + dvy * cb - l.v_par * e.beta;
      const double df_par = slope_par[i] * dv_par;
      const double df_perp = slope_perp[i] * dv_perp;
      const double dfx = df_par * cb - df_perp * sb - l.fy * e.beta;
      const double dfy = df_par * sb + df_perp * cb + l.fx * e.beta;
      dw[0] += dfx;
      dw[1] += dfy;
      dw[2] += e.cx * l.fy + poses.cx[i] * dfy - e.cy * l.fx - poses.cy[i] * dfx;
    }
    out[si::kX] = ct * dxi[0] - st * dxi[1] - zdot[si::kY] * dtheta;
    out[si::kY] = st * dxi[0] + ct * dxi[1] + zdot[si::kX] * dtheta;
    out[si::kTheta] = dxi[2];
    out[si::kP] = dxi[2] * p[1] + xi[2] * dp[1] + dw[0];
    out[si::kP + 1] = -dxi[2] * p[0] - xi[2] * dp[0] + dw[1];
    out[si::kP + 2] = dxi[1] * p[0] + xi[1] * dp[0] - dxi[0] * p[1] - xi[0] * dp[1] + dw[2];
  };

  const auto no_links = [](int) { return LinkVariation{}; };
  // theta: only the world-frame pose rate turns.
  column(Eigen::Vector3d::Zero(), no_links, f_z->col(si::kTheta), 1.0, false);
  for (int k = 0; k < 3; ++k)
    column(Eigen::Vector3d::Unit(k), no_links, f_z->col(si::kP + k), 0.0, false);
  for (int k = 0; k < s; ++k) {
    column(
        Eigen::Vector3d::Zero(),
        [&](int i) {
          return LinkVariation{
              on_path[i][k] ? 1.0 : 0.0, dcx[i][k], dcy[i][k], dcdx[i][k], dcdy[i][k], 0.0};
        },
        f_z->col(si::kR + k), 0.0, true);
    column(
        Eigen::Vector3d::Zero(),
        [&](int i) {
          return LinkVariation{0.0, 0.0, 0.0, dcx[i][k], dcy[i][k], on_path[i][k] ? 1.0 : 0.0};
        },
        f_u->col(k), 0.0, true);
    (*f_u)(si::kR + k, k) = 1.0;
  }
}

}  // namespace anguilla::model
