#include "runtime/gait/gait_service.h"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/gait/gait_file.h"
#include "runtime/gait/gait_limits.h"
#include "runtime/gait/nominal_gaits.h"

namespace anguilla::gait {

namespace si = model::state_index;

namespace {

// Version 2: rk8 flows exact to ~1e-8, the forward wave's lag pi/3, the two-model SQP finish.
// Version 3: warm starts from the nominal table (nominal_gaits.h). Version 4: the steering
// stage's Broyden Jacobians, the faster model Jacobian.
constexpr int kNumericsVersion = 4;

std::string cache_context(const model::EelParameters& params, const FourierBasis& basis,
                          const SolveOptions& options, const model::JointLimits& limits,
                          const model::Units& units) {
  // Validated first: the context reads every joint's limits (and the cache is built from it
  // before the constructor's body runs).
  params.validate();
  limits.validate();
  units.validate();
  if (limits.joints() != params.shape_dim())
    throw std::invalid_argument(fmt::format("joint limits list {} joints, the model has {}",
                                            limits.joints(), params.shape_dim()));
  std::string lim = fmt::format("v{:g}a{:g}", limits.max_velocity, limits.max_acceleration);
  for (int j = 0; j < limits.joints(); ++j)
    lim += fmt::format(",{:g}:{:g}", limits.min_angle[j], limits.max_angle[j]);
  // kNumericsVersion: bumped whenever the solver's numerics change (integrators, waves, the
  // solve's stages), so that files solved by an earlier version are never reused.
  // The nominal table's fingerprint: a regenerated table (new warm starts) retires the gaits
  // solved from the old one.
  return fmt::format(
      "num{}t{:016x}|{}|F{}|T{:.12g}|n{}|s{}{}|tol{:g}|lim{}|u{:g}", kNumericsVersion,
      nominal_table_fingerprint(),
      model_to_json(params).dump(), basis.harmonics(), basis.period(), options.periods,
      options.steps_per_period > 0 ? options.steps_per_period
                                   : default_steps_per_period(basis.period(), options.integrator),
      model::to_string(options.integrator), options.tolerance, lim, units.seconds_per_unit);
}

/// The wave runs the other way when the canonical target points against the primitive's
/// base direction (travelling_wave.h: forward swims towards -x, turn turns clockwise,
/// parallel moves towards -y).
bool reversed_for(Primitive primitive, const Eigen::VectorXd& canonical_target) {
  switch (primitive) {
    case Primitive::kForward:
      return canonical_target[si::kX] > 0.0;
    case Primitive::kTurn:
      return canonical_target[si::kTheta] > 0.0;
    case Primitive::kParallel:
      return canonical_target[si::kY] > 0.0;
  }
  return false;
}

}  // namespace

const char* to_string(GaitSource source) {
  switch (source) {
    case GaitSource::kSolved:
      return "solved";
    case GaitSource::kCache:
      return "cache";
    case GaitSource::kFallback:
      return "fallback";
    case GaitSource::kWave:
      return "wave";
  }
  return "?";
}

GaitService::GaitService(const model::EelParameters& params, const FourierBasis& basis,
                         const SolveOptions& options, const model::JointLimits& limits,
                         const model::Units& units, const GaitCacheOptions& cache)
    : params_(params),
      basis_(basis),
      options_(options),
      limits_(limits),
      units_(units),
      cache_options_(cache),
      cache_(cache, cache_context(params, basis, options, limits, units)) {
  // The solver options are checked now (naming the field), not on the first solve. The
  // weights and limits are the service's own per query.
  SolveOptions probe = options_;
  probe.weights.resize(0);
  probe.limits = ShapeLimits{};
  [[maybe_unused]] const BasisSolver check_options(params_, basis_, probe);
  worker_ = std::thread([this] { run(); });
}

GaitService::~GaitService() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  done_.notify_all();
  worker_.join();
}

void GaitService::check_query(const GaitQuery& q) const {
  const int n = params_.state_dim();
  auto check = [&](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != n)
      throw std::invalid_argument(
          fmt::format("gait query: {} has {} entries, expected {}", what, v.size(), n));
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(v[i]))
        throw std::invalid_argument(
            fmt::format("gait query: {}[{}] = {} is not finite", what, i, v[i]));
  };
  check(q.z0, "z0");
  check(q.z_target, "z_target");
  check(q.weights, "weights");
  for (int i = 0; i < n; ++i)
    if (q.weights[i] < 0.0)
      throw std::invalid_argument(
          fmt::format("gait query: weights[{}] = {} must be >= 0", i, q.weights[i]));
}

GaitService::Ticket GaitService::submit(const GaitQuery& query) {
  check_query(query);
  Job job{query, canonical_query(query.primitive, query.z0, query.z_target, query.weights,
                                 cache_options_.quantum)};
  std::optional<CachedGait> hit = cache_.find(job.canonical);
  std::lock_guard lock(mutex_);
  const Ticket t = next_ticket_++;
  ++stats_.submitted;
  if (hit) {
    ++stats_.cache_hits;
    results_[t] = plan_from_cache(*hit, query.primitive, GaitSource::kCache, "");
    return t;
  }
  queue_.emplace_back(t, std::move(job));
  pending_.insert(t);
  wake_.notify_one();
  return t;
}

std::optional<GaitPlan> GaitService::poll(Ticket ticket) {
  std::lock_guard lock(mutex_);
  auto it = results_.find(ticket);
  if (it == results_.end()) return std::nullopt;
  GaitPlan plan = std::move(it->second);
  results_.erase(it);
  return plan;
}

GaitPlan GaitService::take(Ticket ticket) {
  std::unique_lock lock(mutex_);
  done_.wait(lock, [&] { return results_.count(ticket) > 0 || !pending_.count(ticket) || stop_; });
  if (results_.count(ticket) == 0)
    throw std::logic_error(fmt::format(
        "gait service: ticket {} has no plan coming (unknown, cancelled, already handed out or "
        "shutting down)",
        ticket));
  GaitPlan plan = std::move(results_[ticket]);
  results_.erase(ticket);
  return plan;
}

void GaitService::cancel(Ticket ticket) {
  std::lock_guard lock(mutex_);
  if (results_.erase(ticket) == 0 && pending_.count(ticket)) cancelled_[ticket] = true;
}

void GaitService::run() {
  for (;;) {
    std::pair<Ticket, Job> item;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [&] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      item = std::move(queue_.front());
      queue_.pop_front();
    }
    GaitPlan plan = solve(item.second);
    {
      std::lock_guard lock(mutex_);
      pending_.erase(item.first);
      if (cancelled_.erase(item.first) == 0) results_[item.first] = std::move(plan);
    }
    done_.notify_all();
  }
}

GaitPlan GaitService::solve(const Job& job) {
  const CanonicalQuery& q = job.canonical;
  const bool reverse = reversed_for(q.primitive, q.z_target);
  const TravellingWave wave =
      travelling_wave(params_, q.primitive, basis_.harmonics(), basis_.period(), reverse);
  // From the nominal table (nominal_gaits.h) where it applies, else the wave; never from
  // another cached gait: the problem is not convex, and such a warm start would make the result
  // depend on what the cache holds (a cached gait must be the gait a fresh solve of its key
  // gives, so that runs are the same with a cold, warm or no cache).
  const std::optional<Eigen::VectorXd> nominal =
      nominal_warm_start(params_, basis_, options_.periods, q.primitive, q.z0, q.z_target);
  const Eigen::VectorXd alpha0 = nominal.value_or(wave.gait.alpha);

  SolveOptions options = nominal ? nominal_solve_options(options_) : options_;
  options.weights = q.weights;
  // The joint limits in model units (gait_limits.h checks the result in SI afterwards).
  const ShapeLimits limits = shape_limits_from(limits_, units_);
  options.limits.min_angle = limits.min_angle;
  options.limits.max_angle = limits.max_angle;
  options.limits.max_velocity = limits.max_velocity;
  options.limits.max_acceleration = limits.max_acceleration;
  const auto start = std::chrono::steady_clock::now();
  SolveReport report;
  std::string failure;
  try {
    // Inside the try: anything the solver throws becomes a fallback, never an exception on
    // the worker thread (which would terminate the process).
    BasisSolver solver(params_, basis_, options);
    report = solver.solve(q.z0, q.z_target, alpha0);
    if (!report.success) failure = report.message;
  } catch (const std::exception& e) {
    failure = e.what();
  }
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();

  Gait gait;
  gait.basis = basis_;
  gait.joints = params_.shape_dim();
  if (failure.empty()) {
    gait.alpha = report.alpha;
    if (auto why = gait_limit_violation(gait, q.z0.tail(gait.joints), limits_, units_)) {
      std::lock_guard lock(mutex_);
      ++stats_.limit_rejections;
      failure = "the solved gait leaves the joint limits: " + *why;
    }
  }
  if (!failure.empty()) {
    {
      std::lock_guard lock(mutex_);
      ++stats_.failed;
    }
    GaitPlan plan = fallback(job.query, "solve failed: " + failure);
    plan.solve_ms = ms;
    return plan;
  }
  CachedGait entry;
  entry.query = q;
  entry.file.gait = gait;
  entry.file.params = params_;
  entry.file.primitive = to_string(q.primitive);
  entry.file.periods = options.periods;
  entry.file.steps_per_period = options.steps_per_period;
  entry.file.integrator = options.integrator;
  entry.file.z0 = q.z0;
  entry.file.z_target = q.z_target;
  entry.file.zT = report.end_state;
  entry.file.weights = q.weights;
  entry.file.component_error = report.component_error;
  entry.file.j = report.j;
  entry.file.terminal_error = report.terminal_error;
  entry.file.iterations = report.iterations;
  entry.file.solve_time_s = ms / 1000.0;
  entry.file.gamma = report.gamma;
  entry.file.j_wave = wave.gait.cost();
  entry.file.wave_alpha = wave.gait.alpha;
  entry.file.wave_z0 = rest_state(params_, wave.shape0);
  entry.file.success = true;
  cache_.store(entry);
  {
    std::lock_guard lock(mutex_);
    ++stats_.solved;
  }
  GaitPlan plan = plan_from_cache(entry, q.primitive, GaitSource::kSolved, "");
  plan.solve_ms = ms;
  return plan;
}

GaitPlan GaitService::plan_from_cache(const CachedGait& hit, Primitive primitive, GaitSource source,
                                      const std::string& note) const {
  GaitPlan plan;
  plan.primitive = primitive;
  plan.gait = hit.file.gait;
  plan.source = source;
  plan.j = hit.file.j;
  plan.terminal_error = hit.file.terminal_error;
  plan.note = note;
  return plan;
}

GaitPlan GaitService::fallback(const GaitQuery& query, const std::string& why) {
  check_query(query);
  const CanonicalQuery q = canonical_query(query.primitive, query.z0, query.z_target, query.weights,
                                           cache_options_.quantum);
  {
    std::lock_guard lock(mutex_);
    ++stats_.fallbacks;
  }
  const Eigen::VectorXd r0 = query.z0.tail(params_.shape_dim());
  if (auto near = cache_.nearest(q)) {
    if (!gait_limit_violation(near->file.gait, r0, limits_, units_))
      return plan_from_cache(*near, query.primitive, GaitSource::kFallback,
                             why + "; played the cached gait for the nearest start state");
  }
  const TravellingWave wave =
      travelling_wave(params_, query.primitive, basis_.harmonics(), basis_.period(),
                      reversed_for(query.primitive, q.z_target));
  GaitPlan plan;
  plan.primitive = query.primitive;
  plan.gait = wave.gait;
  plan.source = GaitSource::kWave;
  plan.j = wave.gait.cost();
  plan.note = why + "; played the " + std::string(to_string(query.primitive)) + " wave";
  if (auto bad = gait_limit_violation(wave.gait, r0, limits_, units_))
    plan.note += " (it too leaves the limits: " + *bad + ")";
  return plan;
}

GaitServiceStats GaitService::stats() const {
  std::lock_guard lock(mutex_);
  return stats_;
}

}  // namespace anguilla::gait
