#include "runtime/model/fnv1a.h"
#include "runtime/gait/nominal_gaits.h"

#include <cmath>
#include <cstring>
#include <numbers>

#include "runtime/gait/gait.h"
#include "runtime/gait/primitive.h"
#include "runtime/model/angles.h"

namespace anguilla::gait {

namespace {

namespace si = model::state_index;

struct TableRow {
  Primitive primitive;
  double amount;
  double j;
  double alpha[kNominalTableAlpha];
};

// The shipped data: REEL II's planning model (linear drag, defaults of eel_parameters.h),
// F = 5, T = 2 pi, one period, REEL II's joint limits (reel2.yaml), tolerance 1e-6.
constexpr TableRow kTable[] = {
#include "runtime/gait/nominal_gaits_table.inc"
};

}  // namespace

std::vector<double> nominal_amounts(Primitive primitive) {
  std::vector<double> grid;
  switch (primitive) {
    case Primitive::kForward:
      grid = {0.1, 0.25, 0.5, 0.75, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0};
      break;
    case Primitive::kTurn:
      grid = {0.05, 0.1, 0.25, 0.5, 0.75, 1.0, 1.5, 2.0, 2.5, std::numbers::pi};
      break;
    case Primitive::kParallel:
      grid = {0.05, 0.1, 0.25, 0.4, 0.55, 0.7, 0.85, 1.0};
      break;
  }
  std::vector<double> both = grid;
  for (double a : grid) both.push_back(-a);
  return both;
}

const std::vector<NominalGait>& nominal_table() {
  static const std::vector<NominalGait> table = [] {
    std::vector<NominalGait> t;
    for (const TableRow& row : kTable)
      t.push_back(
          {row.primitive, row.amount, Eigen::Map<const Eigen::VectorXd>(row.alpha, kNominalTableAlpha), row.j});
    return t;
  }();
  return table;
}

std::uint64_t nominal_table_fingerprint() {
  static const std::uint64_t hash = [] {
    std::uint64_t h = model::kFnvOffsetBasis;
    auto add = [&](double x) {
      char bytes[sizeof x];
      std::memcpy(bytes, &x, sizeof x);
      h = model::fnv1a(std::string_view(bytes, sizeof bytes), h);
    };
    for (const TableRow& row : kTable) {
      add(static_cast<double>(row.primitive));
      add(row.amount);
      add(row.j);
      for (double a : row.alpha) add(a);
    }
    return h;
  }();
  return hash;
}

bool nominal_table_applies(const model::EelParameters& params, const FourierBasis& basis,
                           int periods) {
  return periods == 1 && basis.harmonics() == kNominalTableHarmonics &&
         std::abs(basis.period() - kPaperPeriod) < 1e-12 &&
         params == model::EelParameters{};
}

double target_amount(Primitive primitive, const Eigen::VectorXd& z0,
                     const Eigen::VectorXd& z_target) {
  const double th = z0[si::kTheta];
  const double dx = z_target[si::kX] - z0[si::kX], dy = z_target[si::kY] - z0[si::kY];
  switch (primitive) {
    case Primitive::kForward:  // towards the head: -x of the body frame
      return -(std::cos(th) * dx + std::sin(th) * dy);
    case Primitive::kParallel:  // +y of the body frame
      return -std::sin(th) * dx + std::cos(th) * dy;
    case Primitive::kTurn:
      return model::wrap_angle(z_target[si::kTheta] - th);
  }
  return 0.0;
}

SolveOptions nominal_solve_options(SolveOptions options) {
  options.steer_max_iterations = kNominalSteerIterations;
  options.steer_error = 1e6;  // the largest the solver accepts (basis_solver.cpp)
  return options;
}

std::optional<Eigen::VectorXd> nominal_warm_start(const model::EelParameters& params,
                                                  const FourierBasis& basis, int periods,
                                                  Primitive primitive, const Eigen::VectorXd& z0,
                                                  const Eigen::VectorXd& z_target) {
  if (!nominal_table_applies(params, basis, periods)) return std::nullopt;
  // Written so that a NaN (which maxCoeff passes over) fails it too.
  if (!(z0.tail(params.shape_dim()).cwiseAbs().maxCoeff() <= kNominalStraightShape) ||
      !z0.allFinite())
    return std::nullopt;
  const double amount = target_amount(primitive, z0, z_target);
  // The entries of the target's direction around |amount| (a zero amount: the positive side).
  const NominalGait* below = nullptr;
  const NominalGait* above = nullptr;
  for (const NominalGait& e : nominal_table()) {
    if (e.primitive != primitive || (e.amount < 0.0) != (amount < 0.0)) continue;
    const double size = std::abs(e.amount);
    if (size <= std::abs(amount) && (!below || size > std::abs(below->amount))) below = &e;
    if (size >= std::abs(amount) && (!above || size < std::abs(above->amount))) above = &e;
  }
  if (!below && !above) return std::nullopt;
  if (!below || below == above) return above->alpha;
  if (!above) return below->alpha;
  const double t = (amount - below->amount) / (above->amount - below->amount);
  return Eigen::VectorXd((1.0 - t) * below->alpha + t * above->alpha);
}

const NominalGait* nominal_entry(Primitive primitive, double amount) {
  for (const NominalGait& e : nominal_table())
    if (e.primitive == primitive && e.amount == amount) return &e;
  return nullptr;
}

PrimitiveRequest nominal_request(const model::EelParameters& params, const FourierBasis& basis,
                                 Primitive primitive, double amount) {
  PrimitiveRequest request;
  request.primitive = primitive;
  if (primitive == Primitive::kTurn)
    request.angle = amount;
  else
    request.distance = amount;
  request.harmonics = basis.harmonics();
  request.period = basis.period();
  request.z0 = rest_state(params, Eigen::VectorXd::Zero(params.shape_dim()));
  return request;
}

bool mirror_symmetric(const ShapeLimits& limits) {
  return limits.empty() || (limits.min_angle + limits.max_angle).cwiseAbs().maxCoeff() == 0.0;
}

std::vector<NominalGait> solve_nominal_table(
    const model::EelParameters& params, const FourierBasis& basis, const SolveOptions& options,
    const std::function<void(const NominalGait&, const SolveReport&)>& progress) {
  std::vector<NominalGait> table;
  auto solve = [&](Primitive primitive, double amount, const Eigen::VectorXd* from) {
    const PrimitiveProblem p =
        make_primitive_problem(params, nominal_request(params, basis, primitive, amount));
    SolveOptions o = options;
    o.periods = 1;
    o.weights = p.weights;
    const SolveReport report =
        BasisSolver(params, basis, o).solve(p.z0, p.z_target, from ? *from : p.wave.gait.alpha);
    if (progress) progress({primitive, amount, report.alpha, report.j}, report);
    return report;
  };
  for (Primitive primitive : {Primitive::kForward, Primitive::kTurn, Primitive::kParallel}) {
    const std::vector<double> amounts = nominal_amounts(primitive);
    for (const bool negative : {false, true}) {
      // Each direction outwards from its smallest amount; an entry whose solve from the wave
      // fails is solved from its smaller neighbour's gait, or (the smallest) its larger one's.
      std::vector<double> grid;
      for (double a : amounts)
        if ((a < 0.0) == negative) grid.push_back(a);
      std::vector<std::optional<NominalGait>> solved(grid.size());
      for (std::size_t i = 0; i < grid.size(); ++i) {
        SolveReport r = solve(primitive, grid[i], nullptr);
        if (!r.success && i > 0 && solved[i - 1])
          r = solve(primitive, grid[i], &solved[i - 1]->alpha);
        if (r.success) solved[i] = NominalGait{primitive, grid[i], r.alpha, r.j};
      }
      for (std::size_t i = grid.size() - 1; i-- > 0;) {
        if (solved[i] || !solved[i + 1]) continue;
        const SolveReport r = solve(primitive, grid[i], &solved[i + 1]->alpha);
        if (r.success) solved[i] = NominalGait{primitive, grid[i], r.alpha, r.j};
      }
      // A forward step from a straight body at rest has two optima of equal J, mirror images
      // (y -> -y, theta -> -theta: the joint angles and alpha change sign; the target and
      // symmetric limits are unchanged), and the solver may land on either. The table keeps
      // each entry on its smaller neighbour's side, so that interpolating between neighbours
      // (nominal_warm_start) stays between optima of one family (neighbours of mixed sides
      // interpolate to a start near neither).
      if (primitive == Primitive::kForward && mirror_symmetric(options.limits)) {
        for (std::size_t i = 1; i < grid.size(); ++i) {
          if (!solved[i] || !solved[i - 1]) continue;
          const Eigen::VectorXd& previous = solved[i - 1]->alpha;
          Eigen::VectorXd& alpha = solved[i]->alpha;
          if ((alpha + previous).norm() < (alpha - previous).norm()) alpha = -alpha;
        }
      }
      for (const auto& e : solved)
        if (e) table.push_back(*e);
    }
  }
  return table;
}

}  // namespace anguilla::gait
