#include "runtime/gait/basis_solver.h"

#include <chrono>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>
#include <Eigen/SVD>

#include "runtime/gait/gait.h"
#include "runtime/gait/gait_ranges.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;

PrimitiveProblem paper(Primitive p) {
  PrimitiveRequest request;
  request.primitive = p;
  request.target_from_wave = true;
  return make_primitive_problem(kReel, request);
}

SolveReport solve(const PrimitiveProblem& problem, SolveOptions options = {}) {
  options.weights = problem.weights;
  BasisSolver solver(kReel, problem.wave.gait.basis, options);
  return solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
}

// First-order optimality of min |alpha|^2 s.t. z(T; alpha) = z_f: alpha lies in the row
// space of the constraint Jacobian A (alpha = A^T y), i.e. its component in null(A) vanishes.
double null_space_fraction(const PrimitiveProblem& problem, const Eigen::VectorXd& alpha) {
  GaitFlow flow(kReel, problem.wave.gait.basis, 1, 128);
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  flow.end_state_and_jacobian(alpha, problem.z0, &end, &jac);
  const Eigen::MatrixXd a = jac.topRows(6);  // pose and momentum; the shape rows are zero
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::MatrixXd null_basis = svd.matrixV().rightCols(alpha.size() - 6);
  return (null_basis.transpose() * alpha).norm() / alpha.norm();
}

class PaperProblem : public ::testing::TestWithParam<Primitive> {};

TEST_P(PaperProblem, OptimalGaitMeetsTheTargetCheaperAndIsStationary) {
  const PrimitiveProblem problem = paper(GetParam());
  const SolveReport report = solve(problem);
  ASSERT_TRUE(report.success) << report.message;
  EXPECT_LE(report.terminal_error, 1e-6);
  // Independent re-simulation of the returned gait reaches the target.
  GaitFlow flow(kReel, problem.wave.gait.basis, 1, 128);
  const Eigen::VectorXd end = flow.end_state(report.alpha, problem.z0);
  EXPECT_LE(BasisSolver::state_error(end, problem.z_target).norm(), 1e-6);
  EXPECT_NEAR(report.j, report.alpha.squaredNorm(), 1e-12);
  EXPECT_LT(report.j, 0.9 * problem.wave.gait.cost());
  // The SQP finish's Jacobians come from the coarse model (~1e-3 relative off), so the
  // stationarity on the model itself holds to ~1e-2, and J is within ~4e-5 (relative) of the
  // exactly stationary optimum (the finish on the model's own Jacobians, tight KKT test).
  EXPECT_LT(null_space_fraction(problem, report.alpha), 1e-2);
  SolveOptions exact;
  exact.sqp_coarse_jacobian = false;
  exact.sqp.kkt_tolerance = 1e-6;
  const SolveReport tight = solve(problem, exact);
  ASSERT_TRUE(tight.success) << tight.message;
  EXPECT_LT(null_space_fraction(problem, tight.alpha), 1e-5);
  EXPECT_NEAR(report.j, tight.j, 1e-4 * tight.j);
  EXPECT_GE(report.j, tight.j - 1e-9);  // the tight one is the optimum
  EXPECT_GT(null_space_fraction(problem, problem.wave.gait.alpha), 0.1);  // the wave is not optimal
}

INSTANTIATE_TEST_SUITE_P(Primitives, PaperProblem,
                         ::testing::Values(Primitive::kForward, Primitive::kTurn,
                                           Primitive::kParallel),
                         [](const ::testing::TestParamInfo<Primitive>& info) {
                           return std::string(to_string(info.param));  // "forward", ...
                         });

// The steering stage's Broyden Jacobians (SolveOptions::steer_jacobian_refresh) against the
// loser they replaced, every Jacobian integrated: the same optimum, fewer Jacobians. Counted,
// not timed (a loaded machine blurs times, not counts).
TEST_P(PaperProblem, BroydenSteeringReachesTheSameOptimumWithFewerJacobians) {
  const PrimitiveProblem problem = paper(GetParam());
  SolveOptions integrated;
  integrated.steer_jacobian_refresh = 1;
  const SolveReport plain = solve(problem, integrated);
  const SolveReport broyden = solve(problem);  // the default
  ASSERT_TRUE(plain.success) << plain.message;
  ASSERT_TRUE(broyden.success) << broyden.message;
  EXPECT_NEAR(broyden.j, plain.j, 1e-4 * plain.j);
  EXPECT_LE(broyden.terminal_error, 1e-6);
  // The counts are the solve's own: both models' integrations and Jacobians.
  EXPECT_GT(plain.coarse_work.jacobians, 0);
  EXPECT_GT(broyden.model_work.end_states, 0);
  EXPECT_EQ(broyden.model_work.jacobians, 0);  // the SQP finish takes the coarse model's
  EXPECT_LT(broyden.coarse_work.jacobians, plain.coarse_work.jacobians);
  // A Broyden step costs one integration where a Jacobian would have been integrated.
  EXPECT_GT(broyden.coarse_work.end_states, 0);
  // Counted per solve, not per solver: a second solve on the same solver counts the same.
  SolveOptions o;
  o.weights = problem.weights;
  BasisSolver solver(kReel, problem.wave.gait.basis, o);
  const SolveReport first = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
  const SolveReport second = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
  EXPECT_EQ(first.coarse_work.jacobians, second.coarse_work.jacobians);
  EXPECT_EQ(first.coarse_work.end_states, second.coarse_work.end_states);
  EXPECT_EQ(first.model_work.end_states, second.model_work.end_states);
  EXPECT_EQ(first.coarse_work.jacobians, broyden.coarse_work.jacobians);
}

// Theorem 4.1's penalty: as gamma grows, J_gamma rises to J* and the terminal error falls ~1/gamma.
TEST(BasisSolver, PenaltyErrorFallsAsOneOverGamma) {
  const PrimitiveProblem problem = paper(Primitive::kForward);
  Eigen::VectorXd alpha = problem.wave.gait.alpha;
  std::vector<double> errors, costs;
  for (double gamma : {1e4, 1e5, 1e6}) {
    SolveOptions o;
    o.weights = problem.weights;
    o.gamma_initial = gamma;
    o.gamma_max = gamma;
    o.sqp_finish_gamma = 0.0;
    o.tolerance = kMinTolerance;  // one stage at exactly gamma
    o.function_tolerance = 1e-12;
    BasisSolver solver(kReel, problem.wave.gait.basis, o);
    const SolveReport r = solver.solve(problem.z0, problem.z_target, alpha);
    alpha = r.alpha;
    errors.push_back(r.terminal_error);
    costs.push_back(r.j);
  }
  for (int i = 0; i + 1 < 3; ++i) {
    EXPECT_NEAR(errors[i] / errors[i + 1], 10.0, 1.0) << i;
    EXPECT_LE(costs[i], costs[i + 1] + 1e-9);
  }
}

TEST(BasisSolver, ReachesPoseTargetsOfEachPrimitive) {
  struct Case {
    Primitive p;
    std::optional<double> distance, angle;
  };
  for (const Case& c : {Case{Primitive::kForward, 1.5, {}}, Case{Primitive::kTurn, {}, 0.8},
                        Case{Primitive::kParallel, -0.6, {}}}) {
    PrimitiveRequest request;
    request.primitive = c.p;
    request.distance = c.distance;
    request.angle = c.angle;
    const PrimitiveProblem problem = make_primitive_problem(kReel, request);
    const SolveReport report = solve(problem);
    EXPECT_TRUE(report.success) << to_string(c.p) << ": " << report.message;
    EXPECT_LE(report.terminal_error, 1e-6);
    EXPECT_NEAR(report.end_state[2], problem.z_target[2], 1e-6);
  }
}

// Other periods: the step, not the step count, is what the stiffness limits, so the
// default step count scales with T and the solve still works.
TEST(BasisSolver, SolvesForOtherPeriods) {
  for (double period : {3.0, 12.566370614359172}) {
    PrimitiveRequest request;
    request.primitive = Primitive::kTurn;
    request.angle = -0.5;
    request.period = period;
    const PrimitiveProblem problem = make_primitive_problem(kReel, request);
    SolveOptions options;
    options.weights = problem.weights;
    BasisSolver solver(kReel, problem.wave.gait.basis, options);
    EXPECT_EQ(solver.flow().steps_per_period(), default_steps_per_period(period));
    const SolveReport report = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
    EXPECT_TRUE(report.success) << "T = " << period << ": " << report.message;
    EXPECT_NEAR(report.end_state[2], -0.5, 1e-6);
  }
  EXPECT_EQ(default_steps_per_period(kPaperPeriod), 96);  // rk8
  EXPECT_EQ(default_steps_per_period(kPaperPeriod, model::Integrator::kRk4), 128);
  EXPECT_EQ(default_steps_per_period(kPaperPeriod, model::Integrator::kRk4, 0.5), 64);
  EXPECT_EQ(default_steps_per_period(4 * kPaperPeriod), 384);
}

// A target beyond reach comes back as a failure with the best gait, never as a silent success.
TEST(BasisSolver, UnreachableTargetFailsClearlyWithTheBestGait) {
  PrimitiveRequest request;
  request.distance = 60.0;
  const PrimitiveProblem problem = make_primitive_problem(kReel, request);
  SolveOptions options;
  options.max_jacobians = 300;  // work, not time: the same failure on any host
  const SolveReport report = solve(problem, options);
  EXPECT_FALSE(report.success);
  // Either the model misses by far, or (rk8 at 64 steps can be outrun by a fast enough gait,
  // whose discrete end state then leaves the exact one) the model's own error says so.
  EXPECT_GT(report.terminal_error + report.model_error, 1.0);
  EXPECT_NE(report.message.find("target not reached"), std::string::npos) << report.message;
  EXPECT_TRUE(report.alpha.allFinite());
}

// The work budget (SolveOptions::max_jacobians) ends a solve at the same gait on every run and
// host, says so, and counts what it allowed; a budget the solve does not reach changes nothing.
TEST(BasisSolver, AWorkBudgetCutsTheSolveTheSameWayEveryTime) {
  const PrimitiveProblem problem = paper(Primitive::kForward);
  SolveOptions cut;
  cut.weights = problem.weights;
  cut.max_jacobians = 5;
  auto run = [&](const SolveOptions& o) {
    BasisSolver solver(kReel, problem.wave.gait.basis, o);
    return solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
  };
  const SolveReport a = run(cut), b = run(cut);
  EXPECT_FALSE(a.success);
  EXPECT_NE(a.message.find("work budget of 5 Jacobians hit"), std::string::npos) << a.message;
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.iterations, b.iterations);
  const long used = a.model_work.jacobians + a.coarse_work.jacobians;
  EXPECT_GE(used, 5);
  EXPECT_LE(used, 5 + 2) << "checked after every iteration: at most one iteration's worth over";
  SolveOptions free = cut;
  free.max_jacobians = 0;
  SolveOptions roomy = cut;
  roomy.max_jacobians = 100000;
  const SolveReport f = run(free), r = run(roomy);
  ASSERT_TRUE(f.success) << f.message;
  EXPECT_EQ(f.alpha, r.alpha);
  EXPECT_EQ(f.j, r.j);
  SolveOptions bad = cut;
  bad.max_jacobians = -1;
  EXPECT_THROW(BasisSolver(kReel, problem.wave.gait.basis, bad), model::FieldError);
}

TEST(BasisSolver, RejectsMalformedInputNamingIt) {
  const PrimitiveProblem problem = paper(Primitive::kForward);
  BasisSolver solver(kReel, problem.wave.gait.basis, {});
  Eigen::VectorXd bad = problem.z0;
  bad[4] = std::nan("");
  try {
    solver.solve(bad, problem.z_target, {});
    FAIL() << "NaN z0 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("z0[4]"), std::string::npos) << e.what();
  }
  Eigen::VectorXd other_shape = problem.z_target;
  other_shape[7] += 0.1;
  EXPECT_THROW(solver.solve(problem.z0, other_shape, {}), std::invalid_argument);
  SolveOptions negative;
  negative.weights = Eigen::VectorXd::Constant(10, -1.0);
  EXPECT_THROW(BasisSolver(kReel, problem.wave.gait.basis, negative), std::invalid_argument);
  SolveOptions never_finishes;
  never_finishes.sqp_finish_gamma = 1e12;  // above gamma_max: every stage would stay coarse
  EXPECT_THROW(BasisSolver(kReel, problem.wave.gait.basis, never_finishes), std::invalid_argument);
  for (const int refresh : {0, -3, 1'001}) {
    SolveOptions o;
    o.steer_jacobian_refresh = refresh;
    try {
      BasisSolver(kReel, problem.wave.gait.basis, o);
      FAIL() << "steer_jacobian_refresh " << refresh << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("steer_jacobian_refresh"), std::string::npos)
          << e.what();
    }
  }
}

// An evaluation still running at the flow's deadline stops (the clock is read inside it), and
// one without a deadline runs to the end. Deterministic: the deadline is already past.
TEST(GaitFlow, DeadlineStopsAnEvaluationFromInside) {
  const PrimitiveProblem problem = paper(Primitive::kForward);
  GaitFlow flow(kReel, problem.wave.gait.basis, 1, 128);
  flow.set_deadline(std::chrono::steady_clock::now() - std::chrono::seconds(1));
  Eigen::VectorXd end;
  Eigen::MatrixXd jac;
  EXPECT_THROW(flow.end_state(problem.wave.gait.alpha, problem.z0), TimeLimitReached);
  EXPECT_THROW(flow.end_state_and_jacobian(problem.wave.gait.alpha, problem.z0, &end, &jac),
               TimeLimitReached);
  flow.set_deadline(std::nullopt);
  EXPECT_TRUE(flow.end_state(problem.wave.gait.alpha, problem.z0).allFinite());
}

// A solve whose time is up before it starts (its clock started long ago) returns at once with
// the evaluated start gait and says why; it neither throws nor runs a stage to its end.
TEST(BasisSolver, TimeLimitHoldsWhenTheTimeIsUpAtTheStart) {
  PrimitiveRequest request;
  request.distance = 3.0;
  const PrimitiveProblem problem = make_primitive_problem(kReel, request);
  SolveOptions options;
  options.weights = problem.weights;
  options.time_limit_s = 1.0;
  options.clock_start = std::chrono::steady_clock::now() - std::chrono::hours(1);
  BasisSolver solver(kReel, problem.wave.gait.basis, options);
  const SolveReport report = solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
  EXPECT_FALSE(report.success);
  EXPECT_NE(report.message.find("time limit 1 s hit"), std::string::npos) << report.message;
  EXPECT_EQ(report.alpha, problem.wave.gait.alpha);  // nothing accepted after the deadline
  EXPECT_TRUE(std::isfinite(report.terminal_error));
  EXPECT_LE(report.iterations, 1);
}

// The arithmetic of a far start cannot resolve the tolerance: refused, not a J = 0 "success".
TEST(BasisSolver, RefusesATargetTheDoublesCannotResolve) {
  PrimitiveRequest request;
  request.distance = 1.0;
  Eigen::VectorXd z0 = make_primitive_problem(kReel, request).z0;
  z0[0] = 1e6;
  request.z0 = z0;
  const PrimitiveProblem problem = make_primitive_problem(kReel, request);
  SolveOptions options;
  options.weights = problem.weights;
  options.tolerance = 1e-10;  // doubles near 1e6 are 1.2e-10 apart
  BasisSolver solver(kReel, problem.wave.gait.basis, options);
  try {
    solver.solve(problem.z0, problem.z_target, problem.wave.gait.alpha);
    FAIL() << "accepted";
  } catch (const model::FieldError& e) {
    EXPECT_EQ(e.field(), "z0");
    EXPECT_NE(std::string(e.what()).find("apart"), std::string::npos) << e.what();
  }
  options.tolerance = 1e-6;  // the same start with a resolvable tolerance is fine
  BasisSolver fine(kReel, problem.wave.gait.basis, options);
  EXPECT_NO_THROW(fine.solve(problem.z0, problem.z_target, problem.wave.gait.alpha));
}

TEST(BasisSolver, WeightsThatTargetNothingAreRefused) {
  const PrimitiveProblem problem = paper(Primitive::kForward);
  SolveOptions options;
  options.weights = Eigen::VectorXd::Zero(10);
  options.weights.tail(4).setOnes();  // shape only: met by every gait
  EXPECT_THROW(BasisSolver(kReel, problem.wave.gait.basis, options), model::FieldError);
}

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_NEAR(wrap_angle(3 * std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(-std::numbers::pi), std::numbers::pi, 1e-12);
  EXPECT_NEAR(wrap_angle(0.5 - 4 * std::numbers::pi), 0.5, 1e-12);
}

}  // namespace
}  // namespace anguilla::gait
