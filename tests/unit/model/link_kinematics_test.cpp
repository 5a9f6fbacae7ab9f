#include "runtime/model/link_kinematics.h"

#include <random>

#include <gtest/gtest.h>

#include "runtime/model/reduced_dynamics.h"
#include "tests/unit/model/paper_chain.h"

namespace anguilla::model {
namespace {

// Link poses in the body frame equal the paper's world formula at g = identity.
TEST(LinkKinematics, MatchesThePapersLinkPositionFormula) {
  EelParameters params;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-1.2, 1.2);
  for (int trial = 0; trial < 20; ++trial) {
    double r[4];
    for (double& v : r) v = angle(rng);
    const LinkPoses<double> poses = link_poses_in_body_frame(params, r);
    const double q[7] = {0, 0, 0, r[0], r[1], r[2], r[3]};
    for (int i = 1; i <= 5; ++i) {
      double x, y, th;
      testing::paper_link_pose(q, i, params.half_length, &x, &y, &th);
      EXPECT_NEAR(poses.cx[i - 1], x, 1e-14) << "link " << i;
      EXPECT_NEAR(poses.cy[i - 1], y, 1e-14) << "link " << i;
      EXPECT_NEAR(poses.beta[i - 1], th, 1e-14) << "link " << i;
    }
  }
}

// Consecutive link ends meet: the chain is connected, every link is 2d long.
TEST(LinkKinematics, ChainIsConnectedForAnyLinkCountAndBody) {
  for (int n : {3, 4, 6, 9}) {
    for (int b : {0, n / 2, n - 1}) {
      EelParameters params;
      params.n_links = n;
      params.body_link = b;
      params.half_length = 0.7;
      std::vector<double> r(n - 1);
      for (int j = 0; j < n - 1; ++j) r[j] = 0.3 * std::sin(1.7 * j + n);
      const auto p = link_poses_in_body_frame(params, r.data());
      EXPECT_DOUBLE_EQ(p.beta[b], 0.0);
      for (int i = 0; i + 1 < n; ++i) {
        const double ex = p.cx[i] + 0.7 * std::cos(p.beta[i]);
        const double ey = p.cy[i] + 0.7 * std::sin(p.beta[i]);
        const double sx = p.cx[i + 1] - 0.7 * std::cos(p.beta[i + 1]);
        const double sy = p.cy[i + 1] - 0.7 * std::sin(p.beta[i + 1]);
        EXPECT_NEAR(ex, sx, 1e-14) << "n=" << n << " b=" << b << " i=" << i;
        EXPECT_NEAR(ey, sy, 1e-14) << "n=" << n << " b=" << b << " i=" << i;
      }
    }
  }
}

// S_i(r) u equals the central finite difference of the poses along u.
TEST(LinkKinematics, ShapeVelocitiesAreTheDerivativeOfThePoses) {
  EelParameters params;
  params.n_links = 7;
  params.body_link = 2;  // off-centre body link
  const double r[6] = {0.4, -0.2, 0.9, -1.1, 0.3, 0.05};
  const double u[6] = {1.0, 0.5, -0.7, 0.2, -1.3, 0.8};
  const auto poses = link_poses_in_body_frame(params, r);
  const auto v = link_shape_velocities(params, poses, u);
  const double h = 1e-6;
  double rp[6], rm[6];
  for (int j = 0; j < 6; ++j) {
    rp[j] = r[j] + h * u[j];
    rm[j] = r[j] - h * u[j];
  }
  const auto pp = link_poses_in_body_frame(params, rp);
  const auto pm = link_poses_in_body_frame(params, rm);
  for (int i = 0; i < 7; ++i) {
    EXPECT_NEAR(v.cx_dot[i], (pp.cx[i] - pm.cx[i]) / (2 * h), 1e-8) << i;
    EXPECT_NEAR(v.cy_dot[i], (pp.cy[i] - pm.cy[i]) / (2 * h), 1e-8) << i;
    EXPECT_NEAR(v.beta_dot[i], (pp.beta[i] - pm.beta[i]) / (2 * h), 1e-8) << i;
  }
  const auto jac = link_shape_jacobian(params, poses, 6);
  Eigen::Map<const Eigen::Matrix<double, 6, 1>> um(u);
  const Eigen::Vector3d s_u = jac * um;
  EXPECT_NEAR(s_u[0], v.cx_dot[6], 1e-14);
  EXPECT_NEAR(s_u[2], v.beta_dot[6], 1e-14);
}

// psi_k = theta_{k+1} - theta_k relates to the paper's angles with a sign flip on the head side.
TEST(LinkKinematics, RelativeAnglesFlipSignOnTheHeadSide) {
  EelParameters params;
  const double r[4] = {0.1, 0.2, 0.3, 0.4};
  const auto poses = link_poses_in_body_frame(params, r);
  double psi[4];
  relative_angles_from_joint(params, r, psi);
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(psi[k], poses.beta[k + 1] - poses.beta[k], 1e-15);
  EXPECT_DOUBLE_EQ(psi[0], -0.1);
  EXPECT_DOUBLE_EQ(psi[3], 0.4);
  double back[4];
  joint_angles_from_relative(params, psi, back);
  for (int k = 0; k < 4; ++k) EXPECT_DOUBLE_EQ(back[k], r[k]);
}

TEST(EelParameters, RejectsBadValuesNamingThem) {
  EelParameters params;
  params.n_links = 2;
  EXPECT_THROW(
      {
        try {
          params.validate();
        } catch (const std::invalid_argument& e) {
          EXPECT_NE(std::string(e.what()).find("n_links = 2"), std::string::npos) << e.what();
          throw;
        }
      },
      std::invalid_argument);
  params = EelParameters{};
  params.mass = std::nan("");
  EXPECT_THROW(params.validate(), std::invalid_argument);
  params = EelParameters{};
  params.body_link = 5;
  EXPECT_THROW(params.validate(), std::invalid_argument);
  EXPECT_THROW(drag_law_from_string("cubic"), std::invalid_argument);
  EXPECT_EQ(drag_law_from_string("quadratic"), DragLaw::kQuadratic);
  EXPECT_NO_THROW(EelParameters{}.validate());
}

}  // namespace
}  // namespace anguilla::model
