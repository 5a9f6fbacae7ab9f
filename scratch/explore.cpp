#include <cstdio>
#include <numbers>
#include "runtime/gait/gait.h"
#include "runtime/model/link_kinematics.h"
using namespace anguilla;
int main(int argc, char** argv) {
  model::EelParameters p;
  gait::Gait g;
  g.alpha.setZero();
  const double a = std::numbers::pi / 6;
  Eigen::VectorXd psi0(4);
  for (int k = 0; k < 4; ++k) {
    double ph = k * std::numbers::pi / 2;
    // psi = a sin(t - ph); u_psi = a cos(t - ph) = a cos t cos ph + a sin t sin ph
    double sa = a * std::sqrt(std::numbers::pi) * std::sin(ph);
    double ca = a * std::sqrt(std::numbers::pi) * std::cos(ph);
    double sign = k < 2 ? -1 : 1;
    g.alpha[k * 10 + 0] = sign * sa;
    g.alpha[k * 10 + 5] = sign * ca;
    psi0[k] = -a * std::sin(ph);
  }
  Eigen::VectorXd r0(4);
  model::joint_angles_from_relative(p, psi0.data(), r0.data());
  auto z0 = gait::rest_state(p, r0);
  for (int steps : {32, 64, 128, 256, 512}) {
    gait::SimulationOptions o; o.steps_per_period = steps;
    auto z = gait::simulate_gait(p, g, z0, o);
    printf("%4d:", steps); for (int i = 0; i < 10; ++i) printf(" %.10f", z[i]); printf("\n");
  }
  gait::SimulationOptions o; o.adaptive = true;
  auto z = gait::simulate_gait(p, g, z0, o);
  printf("adap:"); for (int i = 0; i < 10; ++i) printf(" %.10f", z[i]); printf("\n");
  printf("J=%f\n", g.cost());
}
