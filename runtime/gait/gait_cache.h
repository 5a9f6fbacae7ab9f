#pragma once
/// \file
/// GaitCache: solved gaits kept in memory and on disk, so a repeated mission solves nothing.
///
/// The reduced dynamics are invariant under SE(2) (moving and rotating the whole problem moves
/// and rotates its solution), so a gait query is stored in the start's body frame: the
/// *canonical query* has z0 = (0, 0, 0, p, r) and the target pose expressed relative to the
/// start, (R(-theta0) (x_f - x0, y_f - y0), wrap(theta_f - theta0)). Its components (target
/// pose, momentum p, shape r) are quantised to `quantum` (model units, default 1e-3), and the
/// key is those integers plus everything else the solution depends on: the planning model's
/// parameters, the basis (F, T), the integrator and its steps, the numerics version, the
/// weights, the solver tolerance and the primitive. The solver is run on the quantised canonical query itself, so a cached gait is
/// exactly the gait a fresh solve of that key would give (runs stay deterministic whether
/// the cache is cold or warm).
///
/// On disk each entry is one gait file (gait_file.h format, readable by `anguilla gait
/// simulate`) named <dir>/<16 hex digits of the key's hash>.json, with the key text in
/// "cache_key". Files are written to a temporary name and renamed, so a crash never leaves a
/// half-written entry; an unreadable or mismatching file is skipped with a warning.
///
/// Example:
///   GaitCache cache({.directory = "~/.cache/anguilla/gaits"});
///   CanonicalQuery q = canonical_query(primitive, z0, z_target, weights, quantum);
///   if (auto hit = cache.find(context, q)) play(hit->alpha);

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "runtime/gait/gait_file.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::gait {

/// A query in the start's body frame, quantised (see the file comment).
struct CanonicalQuery {
  Primitive primitive = Primitive::kForward;
  Eigen::VectorXd z0;        ///< (0, 0, 0, p, r), quantised
  Eigen::VectorXd z_target;  ///< (dx, dy, dtheta, ...) in the start's body frame, quantised
  Eigen::VectorXd weights;
  /// The point in query space used for nearest-neighbour fallbacks: (target pose, p, r).
  Eigen::VectorXd features() const;
};

/// Builds the canonical query of a world-frame query (z0, z_target in model units).
CanonicalQuery canonical_query(Primitive primitive, const Eigen::VectorXd& z0,
                               const Eigen::VectorXd& z_target, const Eigen::VectorXd& weights,
                               double quantum);

struct GaitCacheOptions {
  bool enabled = true;
  std::string directory;  ///< "" = memory only
  double quantum = 1e-3;  ///< model units
};

/// One stored gait: its canonical query and the solve's gait file (z0, z_target canonical).
struct CachedGait {
  CanonicalQuery query;
  GaitFile file;
};

class GaitCache {
 public:
  /// `context` names everything besides the query that a solution depends on (model, basis,
  /// steps, tolerance); entries with another context are never returned. Loads the directory's
  /// entries for this context (creating the directory if needed). A folder that cannot be
  /// created or written is warned about (naming it and why) and the cache keeps its gaits in
  /// memory only (reading what a read-only folder holds): a run never fails for its cache.
  GaitCache(const GaitCacheOptions& options, std::string context);

  std::optional<CachedGait> find(const CanonicalQuery& q) const;
  /// The stored gait of the same primitive and weights whose features are nearest to q's.
  std::optional<CachedGait> nearest(const CanonicalQuery& q) const;
  /// Stores in memory and (if a directory is set) on disk. Thread-safe.
  void store(const CachedGait& gait);

  std::size_t size() const;
  std::uint64_t disk_errors() const;
  /// The key text of q (context + quantised integers), the file name's hash source.
  std::string key(const CanonicalQuery& q) const;

 private:
  void load_directory();
  GaitCacheOptions options_;
  std::string context_;
  mutable std::mutex mutex_;
  std::unordered_map<std::string, CachedGait> entries_;
  std::uint64_t disk_errors_ = 0;
  bool read_only_ = false;  ///< the folder could be read, not written: nothing is stored there
};

}  // namespace anguilla::gait
