// The nominal table (nominal_gaits.h): every shipped entry is a gait that reaches its target
// from a straight body at rest on the exact dynamics (the adaptive reference, not the
// solver's flow) within REEL II's joint limits; the table is what the solver gives today
// (re-solved entries match); the warm start interpolates it and applies only where it was
// solved for.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait.h"
#include "runtime/gait/gait_limits.h"
#include "runtime/gait/nominal_gaits.h"
#include "runtime/gait/primitive.h"

namespace anguilla::gait {
namespace {

namespace si = model::state_index;
const model::EelParameters kReel;
const FourierBasis kBasis(5, kPaperPeriod);
// REEL II's joint limits (reel2.yaml), units 1.
const model::JointLimits kLimits = model::JointLimits::uniform(4, 1.4, 2.5, 20.0);

Eigen::VectorXd straight_rest() { return rest_state(kReel, Eigen::VectorXd::Zero(4)); }

// The target pose of `amount` of `primitive` from straight_rest() (primitive.h conventions).
Eigen::Vector3d target_pose(Primitive primitive, double amount) {
  switch (primitive) {
    case Primitive::kForward:
      return {-amount, 0.0, 0.0};
    case Primitive::kParallel:
      return {0.0, amount, 0.0};
    case Primitive::kTurn:
      return {0.0, 0.0, amount};
  }
  return {};
}

TEST(NominalGaits, EveryEntryReachesItsTargetExactlyWithinTheLimits) {
  const auto& table = nominal_table();
  // Every grid point of every primitive and direction is in the table.
  std::size_t grid = 0;
  for (Primitive p : {Primitive::kForward, Primitive::kTurn, Primitive::kParallel})
    grid += nominal_amounts(p).size();
  ASSERT_EQ(table.size(), grid);
  SimulationOptions reference;
  reference.adaptive = true;
  for (const NominalGait& e : table) {
    const std::string name = fmt::format("{} {}", to_string(e.primitive), e.amount);
    const Gait gait{kBasis, 4, e.alpha};
    const Eigen::VectorXd end = simulate_gait(kReel, gait, straight_rest(), reference);
    Eigen::Vector3d error = end.head<3>() - target_pose(e.primitive, e.amount);
    error[2] = wrap_angle(error[2]);
    EXPECT_LE(error.norm(), 1e-6) << name;
    EXPECT_NEAR(e.j, e.alpha.squaredNorm(), 1e-12) << name;
    const auto why = gait_limit_violation(gait, Eigen::VectorXd::Zero(4), kLimits, model::Units{});
    EXPECT_FALSE(why) << name << ": " << why.value_or("");
  }
}

TEST(NominalGaits, ShippedEntriesAreTheSolversOwn) {
  // One entry per primitive, re-solved as `gait nominal` does (from the wave).
  SolveOptions options;
  options.limits = shape_limits_from(kLimits, model::Units{});
  for (const auto& [primitive, amount] :
       {std::pair{Primitive::kForward, 1.0}, std::pair{Primitive::kTurn, -0.5},
        std::pair{Primitive::kParallel, 0.25}}) {
    const NominalGait* shipped = nominal_entry(primitive, amount);
    ASSERT_NE(shipped, nullptr);
    const PrimitiveProblem p =
        make_primitive_problem(kReel, nominal_request(kReel, kBasis, primitive, amount));
    ASSERT_LT((p.z0 - straight_rest()).norm(), 1e-15) << "from a straight body at rest";
    SolveOptions o = options;
    o.weights = p.weights;
    const SolveReport r = BasisSolver(kReel, kBasis, o).solve(p.z0, p.z_target, p.wave.gait.alpha);
    ASSERT_TRUE(r.success) << r.message;
    EXPECT_NEAR(r.j, shipped->j, 1e-6 * shipped->j)
        << to_string(primitive) << ": regenerate with `gait nominal --cpp`";
    // A forward entry may be the solve's mirror image (-alpha, the same J: solve_nominal_table
    // keeps neighbours on one side).
    const double mirrored = primitive == Primitive::kForward
                                ? (r.alpha + shipped->alpha).norm()
                                : std::numeric_limits<double>::infinity();
    EXPECT_LT(std::min((r.alpha - shipped->alpha).norm(), mirrored), 1e-4) << to_string(primitive);
  }
}

TEST(NominalGaits, ForwardNeighboursAreOptimaOfOneFamily) {
  // The two mirror-image optima of a forward step lie ~2 |alpha| apart; interpolating between
  // neighbours of different sides gave warm starts far from both. Each entry is nearer its
  // neighbour than the neighbour's mirror image is, by a wide margin.
  for (const double sign : {1.0, -1.0}) {
    const NominalGait* previous = nullptr;
    for (const NominalGait& e : nominal_table()) {
      if (e.primitive != Primitive::kForward || e.amount * sign <= 0.0) continue;
      if (previous) {
        const double same = (e.alpha - previous->alpha).norm();
        const double mirror = (e.alpha + previous->alpha).norm();
        EXPECT_LT(same, 0.5 * mirror) << "forward " << previous->amount << " -> " << e.amount;
      }
      previous = &e;
    }
    ASSERT_NE(previous, nullptr);
  }
  EXPECT_TRUE(mirror_symmetric(shape_limits_from(kLimits, model::Units{})));
  ShapeLimits lopsided = shape_limits_from(kLimits, model::Units{});
  lopsided.max_angle[2] += 0.1;
  EXPECT_FALSE(mirror_symmetric(lopsided));
}

TEST(NominalGaits, WarmStartInterpolatesBetweenTheEntriesAroundTheTarget) {
  // A start away from the origin, heading 2: the amount is taken in the start's body frame.
  Eigen::VectorXd z0 = straight_rest();
  z0.head<3>() << 3.0, -1.0, 2.0;
  z0.segment<3>(si::kP) << 0.5, -0.2, 0.1;  // momentum does not change the table's choice
  const double c = std::cos(2.0), s = std::sin(2.0);
  auto target = [&](const Eigen::Vector3d& rel) {
    Eigen::VectorXd t = z0;
    t.head<3>() << z0[0] + c * rel[0] - s * rel[1], z0[1] + s * rel[0] + c * rel[1], 2.0 + rel[2];
    return t;
  };
  auto entry = [](Primitive p, double amount) {
    if (const NominalGait* e = nominal_entry(p, amount)) return e->alpha;
    ADD_FAILURE() << "no entry " << amount;
    return Eigen::VectorXd();
  };
  // Forward 1.1 lies between 1.0 and 1.25: 60 % of the first, 40 % of the second.
  const auto forward =
      nominal_warm_start(kReel, kBasis, 1, Primitive::kForward, z0, target({-1.1, 0.0, 0.0}));
  ASSERT_TRUE(forward);
  EXPECT_LT(
      (*forward - (0.6 * entry(Primitive::kForward, 1.0) + 0.4 * entry(Primitive::kForward, 1.25)))
          .norm(),
      1e-12);
  EXPECT_NEAR(target_amount(Primitive::kForward, z0, target({-1.1, 0.3, 0.0})), 1.1, 1e-12);
  EXPECT_NEAR(target_amount(Primitive::kParallel, z0, target({-1.1, 0.3, 0.0})), 0.3, 1e-12);
  // A grid point gives its entry; beyond the grid, the nearest entry.
  EXPECT_EQ(*nominal_warm_start(kReel, kBasis, 1, Primitive::kTurn, z0, target({0, 0, -0.5})),
            entry(Primitive::kTurn, -0.5));
  EXPECT_EQ(*nominal_warm_start(kReel, kBasis, 1, Primitive::kParallel, z0, target({0, 4.0, 0})),
            entry(Primitive::kParallel, 1.0));
  EXPECT_EQ(*nominal_warm_start(kReel, kBasis, 1, Primitive::kParallel, z0, target({0, 0.01, 0})),
            entry(Primitive::kParallel, 0.05));
  // A heading change beyond -pi wraps: -3.5 rad is a turn of 2 pi - 3.5 the other way.
  EXPECT_NEAR(target_amount(Primitive::kTurn, z0, target({0, 0, -3.5})), 2 * std::numbers::pi - 3.5,
              1e-12);
}

TEST(NominalGaits, TableAppliesOnlyWhereItWasSolved) {
  Eigen::VectorXd z0 = straight_rest();
  Eigen::VectorXd t = z0;
  t[si::kX] = -1.0;
  EXPECT_TRUE(nominal_warm_start(kReel, kBasis, 1, Primitive::kForward, z0, t));
  // A bent start shape.
  Eigen::VectorXd bent = z0;
  bent[si::kR + 1] = 0.4;
  Eigen::VectorXd bent_target = t;
  bent_target[si::kR + 1] = 0.4;
  EXPECT_FALSE(nominal_warm_start(kReel, kBasis, 1, Primitive::kForward, bent, bent_target));
  // A start shape that is not a number (maxCoeff passes over a NaN).
  Eigen::VectorXd nan_shape = z0;
  nan_shape[si::kR + 2] = std::nan("");
  EXPECT_FALSE(nominal_warm_start(kReel, kBasis, 1, Primitive::kForward, nan_shape, t));
  // Another model, basis, period or number of periods.
  model::EelParameters other = kReel;
  other.mu_perp = 20.0;
  EXPECT_FALSE(nominal_warm_start(other, kBasis, 1, Primitive::kForward, z0, t));
  model::EelParameters quadratic = kReel;
  quadratic.drag = model::DragLaw::kQuadratic;
  EXPECT_FALSE(nominal_warm_start(quadratic, kBasis, 1, Primitive::kForward, z0, t));
  EXPECT_FALSE(
      nominal_warm_start(kReel, FourierBasis(4, kPaperPeriod), 1, Primitive::kForward, z0, t));
  EXPECT_FALSE(nominal_warm_start(kReel, FourierBasis(5, 3.0), 1, Primitive::kForward, z0, t));
  EXPECT_FALSE(nominal_warm_start(kReel, kBasis, 2, Primitive::kForward, z0, t));
}

}  // namespace
}  // namespace anguilla::gait
