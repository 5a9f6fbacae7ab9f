#include "runtime/gait/gait_cache.h"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <stdexcept>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include "runtime/gait/basis_solver.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/fnv1a.h"
#include "runtime/model/replace_file.h"

namespace anguilla::gait {

namespace si = model::state_index;
namespace fs = std::filesystem;

namespace {

double quantise(double v, double quantum) { return std::round(v / quantum) * quantum; }

// The cache's file names have always hashed from this basis (a digit short of FNV's own):
// kept, so that the caches already on disk keep their names.
constexpr std::uint64_t kFileNameBasis = 1469598103934665603ull;

}  // namespace

Eigen::VectorXd CanonicalQuery::features() const {
  const int s = static_cast<int>(z0.size()) - si::kR;
  Eigen::VectorXd f(6 + s);
  f.head<3>() = z_target.head<3>();
  f.segment<3>(3) = z0.segment<3>(si::kP);
  f.tail(s) = z0.tail(s);
  return f;
}

CanonicalQuery canonical_query(Primitive primitive, const Eigen::VectorXd& z0,
                               const Eigen::VectorXd& z_target, const Eigen::VectorXd& weights,
                               double quantum) {
  if (z0.size() != z_target.size() || z0.size() != weights.size() || z0.size() <= si::kR)
    throw std::invalid_argument(
        fmt::format("gait query: z0, z_target and weights have {}, {} and {} entries", z0.size(),
                    z_target.size(), weights.size()));
  if (!(quantum > 0.0) || !std::isfinite(quantum))
    throw std::invalid_argument(fmt::format("gait cache quantum = {:g} must be > 0", quantum));
  CanonicalQuery q;
  q.primitive = primitive;
  q.weights = weights;
  const double c = std::cos(z0[si::kTheta]), s = std::sin(z0[si::kTheta]);
  const double dx = z_target[si::kX] - z0[si::kX], dy = z_target[si::kY] - z0[si::kY];
  q.z0 = z0;
  q.z0.head<3>().setZero();
  for (int i = si::kP; i < z0.size(); ++i) q.z0[i] = quantise(z0[i], quantum);
  q.z_target = z_target;
  q.z_target[si::kX] = quantise(c * dx + s * dy, quantum);
  q.z_target[si::kY] = quantise(-s * dx + c * dy, quantum);
  q.z_target[si::kTheta] = quantise(wrap_angle(z_target[si::kTheta] - z0[si::kTheta]), quantum);
  // Free components (weight 0) do not matter: keep them out of the key.
  for (int i = si::kP; i < z0.size(); ++i)
    q.z_target[i] = weights[i] == 0.0 ? 0.0 : quantise(z_target[i], quantum);
  return q;
}

GaitCache::GaitCache(const GaitCacheOptions& options, std::string context)
    : options_(options), context_(std::move(context)) {
  if (options_.enabled && !options_.directory.empty()) load_directory();
}

std::string GaitCache::key(const CanonicalQuery& q) const {
  // Weights in full (round-trip) precision: "1" and "0" stay as they are, but weights that
  // differ in the 7th digit are different problems.
  std::string k = fmt::format("{}|{}|w", context_, to_string(q.primitive));
  for (int i = 0; i < q.weights.size(); ++i) k += fmt::format(",{:.17g}", q.weights[i]);
  k += "|q";
  const Eigen::VectorXd f = q.features();
  for (int i = 0; i < f.size(); ++i)
    k += fmt::format(",{}", static_cast<long long>(std::llround(f[i] / options_.quantum)));
  // Weighted target components beyond the pose (momentum, shape) are part of the query too;
  // pose-only targets (the runtime's) add nothing, so their keys are unchanged.
  std::string target;
  for (int i = si::kP; i < q.z_target.size() && i < q.weights.size(); ++i)
    if (q.weights[i] != 0.0)
      target += fmt::format(",{}:{}", i,
                            static_cast<long long>(std::llround(q.z_target[i] / options_.quantum)));
  if (!target.empty()) k += "|t" + target;
  return k;
}

std::optional<CachedGait> GaitCache::find(const CanonicalQuery& q) const {
  if (!options_.enabled) return std::nullopt;
  const std::string k = key(q);
  std::lock_guard lock(mutex_);
  const auto it = entries_.find(k);
  if (it == entries_.end()) return std::nullopt;
  return it->second;
}

std::optional<CachedGait> GaitCache::nearest(const CanonicalQuery& q) const {
  if (!options_.enabled) return std::nullopt;
  const Eigen::VectorXd f = q.features();
  std::lock_guard lock(mutex_);
  const CachedGait* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const auto& [k, g] : entries_) {
    if (g.query.primitive != q.primitive || g.query.weights != q.weights) continue;
    const double d = (g.query.features() - f).squaredNorm();
    // Ties broken by key, so the choice does not depend on the hash map's order.
    if (d < best_d || (d == best_d && best && k < key(best->query))) {
      best_d = d;
      best = &g;
    }
  }
  if (!best) return std::nullopt;
  return *best;
}

void GaitCache::store(const CachedGait& gait) {
  if (!options_.enabled) return;
  const std::string k = key(gait.query);
  {
    std::lock_guard lock(mutex_);
    entries_[k] = gait;
  }
  if (options_.directory.empty() || read_only_) return;
  const fs::path dir(options_.directory);
  const fs::path final_path = dir / fmt::format("{:016x}.json", model::fnv1a(k, kFileNameBasis));
  nlohmann::json j = to_json(gait.file);
  j["primitive"] = to_string(gait.query.primitive);
  j["cache_key"] = k;
  // Written beside and renamed (model/replace_file.h): a reader never sees half a file, and
  // two caches storing the same key do not write into one temporary.
  const std::string why = model::try_replace_file(final_path.string(), j.dump(1) + "\n");
  if (!why.empty()) {
    std::lock_guard lock(mutex_);
    ++disk_errors_;
    spdlog::warn("gait cache: cannot write {}: {}", final_path.string(), why);
  }
}

void GaitCache::load_directory() {
  const fs::path dir(options_.directory);
  std::error_code ec;
  fs::create_directories(dir, ec);
  // A folder that cannot be made or written (a read-only root, a HOME of another user) costs
  // the cache its disk, not the run: memory only, said once.
  std::string why;
  if (ec)
    why = fmt::format("cannot create the folder {}: {}", dir.string(), ec.message());
  else if (::access(dir.c_str(), W_OK | X_OK) != 0)
    why = fmt::format("cannot write in the folder {}: {}", dir.string(), std::strerror(errno));
  if (!why.empty()) {
    spdlog::warn("gait cache: {}; gaits are kept in memory only for this run", why);
    ++disk_errors_;
    // Still read what is there (a read-only cache filled earlier is worth having).
    if (!fs::is_directory(dir, ec)) {
      options_.directory.clear();
      return;
    }
    read_only_ = true;
  }
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (!entry.is_regular_file() || entry.path().extension() != ".json") continue;
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".")) continue;
    try {
      std::ifstream in(entry.path());
      const nlohmann::json j = nlohmann::json::parse(in);
      const std::string k = j.at("cache_key").get<std::string>();
      if (!k.starts_with(context_ + "|")) continue;  // another robot or setting
      CachedGait g;
      g.file = gait_file_from_json(j);
      g.query.primitive = primitive_from_string(j.at("primitive").get<std::string>());
      g.query.z0 = g.file.z0;
      g.query.z_target = g.file.z_target;
      g.query.weights = g.file.weights;
      // features() and key() index these: a file without them is not an entry.
      const auto n = g.file.params.state_dim();
      if (g.query.z0.size() != n || g.query.z_target.size() != n || g.query.weights.size() != n)
        throw std::invalid_argument(
            fmt::format("z0, z_target and weights have {}, {} and {} entries, expected {}",
                        g.query.z0.size(), g.query.z_target.size(), g.query.weights.size(), n));
      if (key(g.query) != k) throw std::invalid_argument("its cache_key does not match its query");
      entries_[k] = std::move(g);
    } catch (const std::exception& e) {
      ++disk_errors_;
      spdlog::warn("gait cache: skipping {}: {}", entry.path().string(), e.what());
    }
  }
}

std::size_t GaitCache::size() const {
  std::lock_guard lock(mutex_);
  return entries_.size();
}

std::uint64_t GaitCache::disk_errors() const {
  std::lock_guard lock(mutex_);
  return disk_errors_;
}

}  // namespace anguilla::gait
