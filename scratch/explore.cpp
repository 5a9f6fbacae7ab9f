#include <cstdio>
#include <chrono>
#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait_flow_autodiff.h"
#include "runtime/gait/travelling_wave.h"
using namespace anguilla;
int main() {
  model::EelParameters p;
  auto wave = gait::travelling_wave(p, gait::Primitive::kForward, 5, 2 * M_PI);
  auto z0 = gait::rest_state(p, wave.shape0);
  gait::GaitFlow flow(p, wave.gait.basis, 1, 128);
  auto zf = flow.end_state(wave.gait.alpha, z0);
  for (double g0 : {10.0, 1e3, 1e5}) for (double fac : {10.0, 100.0}) for (double ftol : {1e-6, 1e-8, 1e-10, 1e-12}) {
    gait::SolveOptions o; o.gamma_initial = g0; o.gamma_factor = fac; o.function_tolerance = ftol;
    gait::BasisSolver solver(p, wave.gait.basis, o);
    auto r = solver.solve(z0, zf, wave.gait.alpha);
    printf("g0 %g fac %g ftol %g: J=%.7f err=%.3g it=%d t=%.1f ms stages %zu\n", g0, fac, ftol, r.j, r.terminal_error, r.iterations, r.time_s*1e3, r.stages.size());
  }
}
