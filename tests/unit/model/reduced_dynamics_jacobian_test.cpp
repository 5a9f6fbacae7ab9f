#include "runtime/model/reduced_dynamics_jacobian.h"

#include <array>
#include <random>

#include <ceres/jet.h>
#include <gtest/gtest.h>

#include "runtime/model/reduced_dynamics.h"

namespace anguilla::model {
namespace {

// Reference: the same derivatives by forward-mode automatic differentiation, one Jet
// direction per column (z entries and u entries).
void jacobians_by_jets(const EelParameters& params, const double* z, const double* u,
                       Eigen::MatrixXd* f_z, Eigen::MatrixXd* f_u) {
  using Jet = ceres::Jet<double, 1>;
  const int nz = params.state_dim(), s = params.shape_dim();
  f_z->resize(nz, nz);
  f_u->resize(nz, s);
  for (int dir = 0; dir < nz + s; ++dir) {
    std::array<Jet, kMaxLinks + 5> zj, out;
    std::array<Jet, kMaxLinks> uj;
    for (int i = 0; i < nz; ++i) zj[i] = i == dir ? Jet(z[i], 0) : Jet(z[i]);
    for (int j = 0; j < s; ++j) uj[j] = nz + j == dir ? Jet(u[j], 0) : Jet(u[j]);
    state_derivative(params, zj.data(), uj.data(), out.data());
    for (int i = 0; i < nz; ++i) {
      if (dir < nz)
        (*f_z)(i, dir) = out[i].v[0];
      else
        (*f_u)(i, dir - nz) = out[i].v[0];
    }
  }
}

struct Case {
  int n_links;
  int body;
  DragLaw drag;
};

class JacobianAgainstJets : public ::testing::TestWithParam<Case> {};

TEST_P(JacobianAgainstJets, EveryEntryAgrees) {
  EelParameters params;
  params.n_links = GetParam().n_links;
  params.body_link = GetParam().body;
  params.drag = GetParam().drag;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> dist(-1.0, 1.0);
  for (int trial = 0; trial < 10; ++trial) {
    std::vector<double> z(params.state_dim()), u(params.shape_dim()), zdot(params.state_dim()),
        reference(params.state_dim());
    for (double& v : z) v = dist(rng);
    for (double& v : u) v = 2.0 * dist(rng);
    Eigen::MatrixXd f_z, f_u, ref_z, ref_u;
    state_derivative_and_jacobians(params, z.data(), u.data(), zdot.data(), &f_z, &f_u);
    jacobians_by_jets(params, z.data(), u.data(), &ref_z, &ref_u);
    state_derivative(params, z.data(), u.data(), reference.data());
    for (int i = 0; i < params.state_dim(); ++i) EXPECT_NEAR(zdot[i], reference[i], 1e-13);
    EXPECT_LT((f_z - ref_z).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + ref_z.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\nanalytic\n"
        << f_z << "\njets\n"
        << ref_z;
    EXPECT_LT((f_u - ref_u).cwiseAbs().maxCoeff(), 1e-11 * (1.0 + ref_u.cwiseAbs().maxCoeff()))
        << "trial " << trial << "\nanalytic\n"
        << f_u << "\njets\n"
        << ref_u;
    EXPECT_GT(f_z.cwiseAbs().maxCoeff(), 1.0);  // not vacuous
  }
}

INSTANTIATE_TEST_SUITE_P(Chains, JacobianAgainstJets,
                         ::testing::Values(Case{5, -1, DragLaw::kLinear},
                                           Case{5, -1, DragLaw::kQuadratic},
                                           Case{7, 2, DragLaw::kLinear},
                                           Case{4, 0, DragLaw::kQuadratic},
                                           Case{3, 2, DragLaw::kLinear}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           // "links5_body_middle_quadratic"
                           const Case& c = info.param;
                           return "links" + std::to_string(c.n_links) + "_body_" +
                                  (c.body < 0 ? std::string("middle") : std::to_string(c.body)) +
                                  "_" + to_string(c.drag);
                         });

}  // namespace
}  // namespace anguilla::model
