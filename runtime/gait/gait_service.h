#pragma once
/// \file
/// GaitService: gaits on demand, solved on a worker thread ahead of time, cached, and never
/// missing: a solve that fails, misses its deadline or leaves the joint limits is replaced by a
/// fallback (the cached gait for the nearest start state, else the primitive's travelling
/// wave), and the plan says which and why.
///
/// A query is one gait (one period, `SolveOptions::periods`) from a start state z0 to a pose
/// target, in model units and the world frame (primitive.h conventions). The service solves
/// its canonical, quantised form (gait_cache.h) with the BasisSolver, warm-started from the
/// nominal table where it applies (nominal_gaits.h), else from the primitive's wave (never from
/// another cached gait: see solve()), and checks the result against
/// the joint limits (gait_limits.h) before handing it out.
///
/// Threads: submit(), poll(), take() and fallback() may be called from any thread (the control
/// loop calls submit() and poll(); it never calls take(), which blocks: take() is for stepped
/// runs, where simulated time waits for the solve).
///
/// Example:
///   GaitService service(params, basis, solve_options, limits, units, {.directory = dir});
///   auto ticket = service.submit({Primitive::kForward, z0, z_target, weights});
///   ... at the next period start:
///   GaitPlan plan = service.poll(ticket).value_or(service.fallback(query, "deadline missed"));

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <thread>

#include <Eigen/Core>

#include "runtime/gait/basis_solver.h"
#include "runtime/gait/gait.h"
#include "runtime/gait/gait_cache.h"
#include "runtime/gait/travelling_wave.h"
#include "runtime/model/joint_limits.h"
#include "runtime/model/units.h"

namespace anguilla::gait {

struct GaitQuery {
  Primitive primitive = Primitive::kForward;
  Eigen::VectorXd z0;        ///< start state (model units, world frame)
  Eigen::VectorXd z_target;  ///< target (weights say which components count)
  Eigen::VectorXd weights;   ///< state_dim entries >= 0
};

/// Where a plan came from (the run log's "source").
enum class GaitSource { kSolved, kCache, kFallback, kWave };
const char* to_string(GaitSource source);

struct GaitPlan {
  Primitive primitive = Primitive::kForward;
  Gait gait;  ///< joint velocities over one period (model units)
  GaitSource source = GaitSource::kWave;
  double solve_ms = 0.0;        ///< wall time of the solve (0 for cache and fallbacks)
  double j = 0.0;               ///< |alpha|^2
  double terminal_error = 0.0;  ///< of the planning model, canonical query
  std::string note;             ///< why a fallback was used ("" otherwise)
};

struct GaitServiceStats {
  std::uint64_t submitted = 0, solved = 0, cache_hits = 0, failed = 0, limit_rejections = 0;
  std::uint64_t fallbacks = 0;
};

class GaitService {
 public:
  /// `params` is the planning model; `limits` are SI (converted with `units`). Starts the
  /// worker. Throws std::invalid_argument for invalid parameters.
  GaitService(const model::EelParameters& params, const FourierBasis& basis,
              const SolveOptions& options, const model::JointLimits& limits,
              const model::Units& units, const GaitCacheOptions& cache);
  ~GaitService();
  GaitService(const GaitService&) = delete;
  GaitService& operator=(const GaitService&) = delete;

  using Ticket = std::uint64_t;
  /// Queues a solve (a cache hit is answered at once). Throws std::invalid_argument for a
  /// malformed query (sizes, non-finite values).
  Ticket submit(const GaitQuery& query);
  /// The plan if the solve has finished (success or not: a failed solve comes back as a
  /// fallback plan). Each ticket's plan is handed out once.
  std::optional<GaitPlan> poll(Ticket ticket);
  /// Blocks until the solve has finished (stepped runs only). Throws std::logic_error naming
  /// the ticket if it has no plan coming (unknown, cancelled, already handed out, or the
  /// service is shutting down) instead of waiting forever.
  GaitPlan take(Ticket ticket);
  /// Drops the ticket (a late solve still fills the cache). Unknown tickets are ignored.
  void cancel(Ticket ticket);
  /// A plan at once without solving: the cached gait for the nearest start state of the same
  /// primitive, else the primitive's wave; `why` goes into its note.
  GaitPlan fallback(const GaitQuery& query, const std::string& why);

  GaitServiceStats stats() const;
  const GaitCache& cache() const { return cache_; }
  const model::EelParameters& parameters() const { return params_; }
  const FourierBasis& basis() const { return basis_; }

 private:
  struct Job {
    GaitQuery query;
    CanonicalQuery canonical;
  };
  void run();
  GaitPlan solve(const Job& job);
  GaitPlan plan_from_cache(const CachedGait& hit, Primitive primitive, GaitSource source,
                           const std::string& note) const;
  void check_query(const GaitQuery& query) const;

  model::EelParameters params_;
  FourierBasis basis_;
  SolveOptions options_;
  model::JointLimits limits_;
  model::Units units_;
  GaitCacheOptions cache_options_;
  GaitCache cache_;
  mutable std::mutex mutex_;
  std::condition_variable wake_, done_;
  std::deque<std::pair<Ticket, Job>> queue_;
  std::map<Ticket, GaitPlan> results_;
  std::map<Ticket, bool> cancelled_;
  std::set<Ticket> pending_;  ///< queued or being solved
  Ticket next_ticket_ = 1;
  GaitServiceStats stats_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace anguilla::gait
