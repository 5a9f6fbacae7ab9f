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
  const double* r = z + si::kR;

  const LinkPoses<double> poses = link_poses_in_body_frame(params, r);
  const LinkShapeVelocities<double> v = link_shape_velocities(params, poses, u);
  const LockedInertia<double> inertia = locked_inertia(params, poses);
  const Eigen::Vector3d p(z[si::kP], z[si::kP + 1], z[si::kP + 2]);
  const Eigen::Vector3d q = shape_momentum(params, poses, v);
  const Eigen::Vector3d xi = inertia.solve(p - q);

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

  // Per-link drag state at the evaluation point.
  struct LinkDrag {
    double vx, vy, v_par, v_perp, slope_par, slope_perp, fx, fy;
  };
  std::array<LinkDrag, kMaxLinks> link;
  Eigen::Vector3d wrench = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i) {
    LinkDrag& l = link[i];
    const double cb = poses.cos_beta[i], sb = poses.sin_beta[i];
    l.vx = xi[0] - xi[2] * poses.cy[i] + v.cx_dot[i];
    l.vy = xi[1] + xi[2] * poses.cx[i] + v.cy_dot[i];
    l.v_par = l.vx * cb + l.vy * sb;
    l.v_perp = -l.vx * sb + l.vy * cb;
    const double f_par = drag_force(params.drag, params.mu_par, l.v_par);
    const double f_perp = drag_force(params.drag, params.mu_perp, l.v_perp);
    l.slope_par = drag_slope(params.drag, params.mu_par, l.v_par);
    l.slope_perp = drag_slope(params.drag, params.mu_perp, l.v_perp);
    l.fx = f_par * cb - f_perp * sb;
    l.fy = f_par * sb + f_perp * cb;
    wrench += Eigen::Vector3d(l.fx, l.fy, poses.cx[i] * l.fy - poses.cy[i] * l.fx);
  }

  const double ct = std::cos(z[si::kTheta]), st = std::sin(z[si::kTheta]);
  zdot[si::kX] = ct * xi[0] - st * xi[1];
  zdot[si::kY] = st * xi[0] + ct * xi[1];
  zdot[si::kTheta] = xi[2];
  zdot[si::kP] = xi[2] * p[1] + wrench[0];
  zdot[si::kP + 1] = -xi[2] * p[0] + wrench[1];
  zdot[si::kP + 2] = xi[1] * p[0] - xi[0] * p[1] + wrench[2];
  for (int j = 0; j < s; ++j) zdot[si::kR + j] = u[j];

  f_z->setZero(nz, nz);
  f_u->setZero(nz, s);
  // One directional derivative: the link-level derivatives (dbeta, dc, dc_dot, dbeta_dot) are
  // given by callbacks, dp and the derivative of I_A u by the caller.
  auto column = [&](const Eigen::Vector3d& dp, auto&& link_delta, Eigen::Ref<Eigen::VectorXd> out,
                    double dtheta, bool shape_moves) {
    // d(I_A u), dI xi
    Eigen::Vector3d dq = Eigen::Vector3d::Zero();
    double ds_x = 0.0, ds_y = 0.0, dj = 0.0;
    std::array<std::array<double, 6>, kMaxLinks> dl{};  // dbeta, dcx, dcy, dcdx, dcdy, dbetadot
    if (shape_moves) {
      for (int i = 0; i < n; ++i) {
        auto& e = dl[i];
        link_delta(i, e);
        ds_x += m * e[1];
        ds_y += m * e[2];
        dj += 2.0 * m * (poses.cx[i] * e[1] + poses.cy[i] * e[2]);
        dq[0] += m * e[3];
        dq[1] += m * e[4];
        dq[2] += params.inertia * e[5] + m * (e[1] * v.cy_dot[i] + poses.cx[i] * e[4] -
                                              e[2] * v.cx_dot[i] - poses.cy[i] * e[3]);
      }
    }
    const Eigen::Vector3d di_xi(-ds_y * xi[2], ds_x * xi[2],
                                -ds_y * xi[0] + ds_x * xi[1] + dj * xi[2]);
    const Eigen::Vector3d dxi = inertia.solve(dp - dq - di_xi);
    Eigen::Vector3d dw = Eigen::Vector3d::Zero();
    for (int i = 0; i < n; ++i) {
      const LinkDrag& l = link[i];
      const auto& e = dl[i];
      const double cb = poses.cos_beta[i], sb = poses.sin_beta[i];
      const double dvx = dxi[0] - dxi[2] * poses.cy[i] - xi[2] * e[2] + e[3];
      const double dvy = dxi[1] + dxi[2] * poses.cx[i] + xi[2] * e[1] + e[4];
      const double dv_par = dvx * cb + dvy * sb + l.v_perp * e[0];
      const double dv_perp = -dvx * sb + dvy * cb - l.v_par * e[0];
      const double df_par = l.slope_par * dv_par;
      const double df_perp = l.slope_perp * dv_perp;
      const double dfx = df_par * cb - df_perp * sb - l.fy * e[0];
      const double dfy = df_par * sb + df_perp * cb + l.fx * e[0];
      dw[0] += dfx;
      dw[1] += dfy;
      dw[2] += e[1] * l.fy + poses.cx[i] * dfy - e[2] * l.fx - poses.cy[i] * dfx;
    }
    out[si::kX] = ct * dxi[0] - st * dxi[1] - zdot[si::kY] * dtheta;
    out[si::kY] = st * dxi[0] + ct * dxi[1] + zdot[si::kX] * dtheta;
    out[si::kTheta] = dxi[2];
    out[si::kP] = dxi[2] * p[1] + xi[2] * dp[1] + dw[0];
    out[si::kP + 1] = -dxi[2] * p[0] - xi[2] * dp[0] + dw[1];
    out[si::kP + 2] = dxi[1] * p[0] + xi[1] * dp[0] - dxi[0] * p[1] - xi[0] * dp[1] + dw[2];
  };

  const auto no_links = [](int, std::array<double, 6>&) {};
  // theta: only the world-frame pose rate turns.
  column(Eigen::Vector3d::Zero(), no_links, f_z->col(si::kTheta), 1.0, false);
  for (int k = 0; k < 3; ++k)
    column(Eigen::Vector3d::Unit(k), no_links, f_z->col(si::kP + k), 0.0, false);
  for (int k = 0; k < s; ++k) {
    column(
        Eigen::Vector3d::Zero(),
        [&](int i, std::array<double, 6>& e) {
          e = {on_path[i][k] ? 1.0 : 0.0, dcx[i][k], dcy[i][k], dcdx[i][k], dcdy[i][k], 0.0};
        },
        f_z->col(si::kR + k), 0.0, true);
    column(
        Eigen::Vector3d::Zero(),
        [&](int i, std::array<double, 6>& e) {
          e = {0.0, 0.0, 0.0, dcx[i][k], dcy[i][k], on_path[i][k] ? 1.0 : 0.0};
        },
        f_u->col(k), 0.0, true);
    (*f_u)(si::kR + k, k) = 1.0;
  }
}

}  // namespace anguilla::model
