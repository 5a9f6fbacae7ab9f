#include "runtime/gait/gait_flow.h"

#include <numbers>

#include <gtest/gtest.h>

#include "runtime/gait/gait.h"
#include "runtime/gait/gait_flow_autodiff.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::gait {
namespace {

Eigen::VectorXd random_alpha(int size, unsigned seed, double scale = 0.5) {
  Eigen::VectorXd a(size);
  for (int k = 0; k < size; ++k) a[k] = scale * std::sin(seed * 12.9898 + 78.233 * k);
  return a;
}

Eigen::MatrixXd finite_difference(const GaitFlow& flow, const Eigen::VectorXd& alpha,
                                  const Eigen::VectorXd& z0) {
  const double h = 1e-6;
  Eigen::MatrixXd jac(flow.state_dim(), flow.alpha_dim());
  for (int k = 0; k < flow.alpha_dim(); ++k) {
    Eigen::VectorXd ap = alpha, am = alpha;
    ap[k] += h;
    am[k] -= h;
    jac.col(k) = (flow.end_state(ap, z0) - flow.end_state(am, z0)) / (2 * h);
  }
  return jac;
}

// The forward sensitivities differentiate the discrete map exactly: they agree with Jets
// carried through the whole integration to rounding, and with finite differences to their
// truncation error.
TEST(GaitFlow, SensitivitiesMatchAutodiffThroughTheIntegrator) {
  model::EelParameters params;
  const auto wave = travelling_wave(params, Primitive::kForward, 5, 2 * std::numbers::pi);
  for (model::Integrator method :
       {model::Integrator::kRk4, model::Integrator::kRk6, model::Integrator::kRk8}) {
    for (int periods : {1, 2}) {
      GaitFlow flow(params, wave.gait.basis, periods, 64, method);
      const Eigen::VectorXd alpha = wave.gait.alpha + random_alpha(40, 3, 0.2);
      const Eigen::VectorXd z0 = rest_state(params, wave.shape0);
      Eigen::VectorXd end, end_ad;
      Eigen::MatrixXd jac, jac_ad;
      flow.end_state_and_jacobian(alpha, z0, &end, &jac);
      end_state_and_jacobian_autodiff<40>(flow, alpha, z0, &end_ad, &jac_ad);
      EXPECT_LT((end - end_ad).norm(), 1e-12) << model::to_string(method);
      EXPECT_LT((end - flow.end_state(alpha, z0)).norm(), 1e-13) << model::to_string(method);
      EXPECT_LT((jac - jac_ad).norm(), 1e-13 * jac.norm())
          << model::to_string(method) << " periods " << periods;
      EXPECT_GT(jac.norm(), 1.0);
    }
  }
}

TEST(GaitFlow, SensitivitiesMatchFiniteDifferencesForOtherChains) {
  // Seven links, quadratic drag, an off-centre body link: not the REEL II special case.
  model::EelParameters params;
  params.n_links = 7;
  params.body_link = 2;
  params.drag = model::DragLaw::kQuadratic;
  const FourierBasis basis(2, 2 * std::numbers::pi);
  GaitFlow flow(params, basis, 1, 256);
  const Eigen::VectorXd alpha = random_alpha(flow.alpha_dim(), 5);
  ASSERT_TRUE(flow.end_state(alpha, Eigen::VectorXd::Zero(params.state_dim())).allFinite());
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(params.state_dim());
  z0[3] = 0.2;
  z0[8] = 0.3;
  z0[2] = 0.4;
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  flow.end_state_and_jacobian(alpha, z0, &end, &jac);
  const Eigen::MatrixXd fd = finite_difference(flow, alpha, z0);
  EXPECT_LT((jac - fd).norm(), 1e-6 * fd.norm());
  EXPECT_LT((end - flow.end_state(alpha, z0)).norm(), 1e-13);
}

// The solver's flow is the same RK4 map as the generic simulation.
TEST(GaitFlow, EndStateEqualsTheGenericSimulation) {
  model::EelParameters params;
  const auto wave = travelling_wave(params, Primitive::kTurn, 3, 2 * std::numbers::pi);
  Gait g = wave.gait;
  g.alpha += random_alpha(g.alpha.size(), 9, 0.3);
  const Eigen::VectorXd z0 = rest_state(params, wave.shape0);
  SimulationOptions options;
  options.periods = 2;
  options.steps_per_period = 100;
  const GaitFlow flow(params, g.basis, 2, 100);
  EXPECT_LT((flow.end_state(g.alpha, z0) - simulate_gait(params, g, z0, options)).norm(), 1e-12);
}

TEST(GaitFlow, RejectsMismatchedSizes) {
  model::EelParameters params;
  const GaitFlow flow(params, FourierBasis(5, 1.0), 1, 32);
  EXPECT_THROW(flow.end_state(Eigen::VectorXd::Zero(39), Eigen::VectorXd::Zero(10)),
               std::invalid_argument);
  EXPECT_THROW(GaitFlow(params, FourierBasis(5, 1.0), 0, 32), std::invalid_argument);
}

}  // namespace
}  // namespace anguilla::gait
