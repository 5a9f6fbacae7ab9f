// Solves REEL II's forward gait (the paper's 1 m per period from rest) with the installed
// Basis Algorithm and prints what a user checks: success, J and the terminal error.
#include <cstdio>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/primitive.h"
#include "runtime/model/eel_parameters.h"

int main() {
  using namespace anguilla;
  const model::EelParameters reel;  // the paper's nondimensional REEL II
  gait::PrimitiveRequest request;
  request.distance = 1.0;
  const gait::PrimitiveProblem p = gait::make_primitive_problem(reel, request);
  gait::SolveOptions options;
  options.weights = p.weights;
  gait::BasisSolver solver(reel, p.wave.gait.basis, options);
  const gait::SolveReport r = solver.solve(p.z0, p.z_target, p.wave.gait.alpha);
  std::printf("success %d j %.6f terminal_error %.3g\n", r.success ? 1 : 0, r.j, r.terminal_error);
  return r.success ? 0 : 1;
}
