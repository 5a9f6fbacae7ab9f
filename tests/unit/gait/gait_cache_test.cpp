#include "runtime/gait/gait_cache.h"

#include <unistd.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/gait/basis_solver.h"

namespace anguilla::gait {
namespace {

namespace fs = std::filesystem;
constexpr double kQuantum = 1e-3;
const model::EelParameters kReel;

// A fresh folder per test, removed afterwards.
class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(fs::temp_directory_path() /
              ("anguilla_gait_cache_" + name + "_" + std::to_string(::getpid()))) {
    fs::remove_all(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string str() const { return path_.string(); }
  fs::path path() const { return path_; }

 private:
  fs::path path_;
};

Eigen::VectorXd state(double x, double y, double theta, double px, double py, double pt,
                      double r1 = 0.1, double r2 = -0.2, double r3 = 0.3, double r4 = 0.05) {
  Eigen::VectorXd z(10);
  z << x, y, theta, px, py, pt, r1, r2, r3, r4;
  return z;
}

Eigen::VectorXd pose_weights() {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(10);
  w.head<3>().setOnes();
  return w;
}

// The rigid motion (rotation phi about the origin, then translation (tx, ty)) applied to the
// pose part of z; momentum (body frame) and shape unchanged.
Eigen::VectorXd moved(const Eigen::VectorXd& z, double phi, double tx, double ty) {
  Eigen::VectorXd m = z;
  const double c = std::cos(phi), s = std::sin(phi);
  m[0] = c * z[0] - s * z[1] + tx;
  m[1] = s * z[0] + c * z[1] + ty;
  m[2] = z[2] + phi;
  return m;
}

GaitCacheOptions on_disk(const std::string& directory) {
  GaitCacheOptions o;
  o.directory = directory;
  return o;
}

GaitCacheOptions disabled() {
  GaitCacheOptions o;
  o.enabled = false;
  return o;
}

// A stored entry for q with a gait of its own (seeded coefficients).
CachedGait entry(const CanonicalQuery& q, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  CachedGait g;
  g.query = q;
  for (int k = 0; k < g.file.gait.alpha.size(); ++k) g.file.gait.alpha[k] = uniform(rng);
  g.file.params = kReel;
  g.file.primitive = to_string(q.primitive);
  g.file.z0 = q.z0;
  g.file.z_target = q.z_target;
  g.file.zT = q.z_target;
  g.file.weights = q.weights;
  g.file.component_error = Eigen::VectorXd::Zero(q.z0.size());
  g.file.j = g.file.gait.cost();
  return g;
}

CanonicalQuery query(const Eigen::VectorXd& z0, const Eigen::VectorXd& target,
                     Primitive p = Primitive::kForward,
                     const Eigen::VectorXd& weights = pose_weights()) {
  return canonical_query(p, z0, target, weights, kQuantum);
}

TEST(GaitCache, CanonicalQueryIsTheTargetInTheStartsBodyFrameAndSe2Invariant) {
  const Eigen::VectorXd z0 = state(1.3, -0.4, 0.7, 0.2, -0.1, 0.05);
  const Eigen::VectorXd target = state(0.2, 0.9, 1.9, 0, 0, 0);
  const CanonicalQuery q = query(z0, target);
  // Independent: R(-theta0) (target - start), heading difference.
  const double c = std::cos(0.7), s = std::sin(0.7);
  const double dx = 0.2 - 1.3, dy = 0.9 + 0.4;
  EXPECT_NEAR(q.z_target[0], c * dx + s * dy, kQuantum / 2);
  EXPECT_NEAR(q.z_target[1], -s * dx + c * dy, kQuantum / 2);
  EXPECT_NEAR(q.z_target[2], 1.2, kQuantum / 2);
  EXPECT_EQ(q.z0.head<3>(), Eigen::Vector3d::Zero());
  EXPECT_LE((q.z0.tail<7>() - z0.tail<7>()).cwiseAbs().maxCoeff(), kQuantum / 2);
  // On the grid.
  for (int i = 0; i < 10; ++i) {
    EXPECT_NEAR(q.z0[i] / kQuantum, std::round(q.z0[i] / kQuantum), 1e-9) << i;
    EXPECT_NEAR(q.z_target[i] / kQuantum, std::round(q.z_target[i] / kQuantum), 1e-9) << i;
  }
  GaitCache cache({}, "test");
  // Rotated (past 2 pi too) and translated copies: the same canonical query and key.
  for (double phi : {0.3, -2.0, 3.1, 5.5, 4 * std::numbers::pi + 1.0}) {
    const CanonicalQuery m = query(moved(z0, phi, 5.0, -7.0), moved(target, phi, 5.0, -7.0));
    EXPECT_EQ(m.z0, q.z0) << "phi " << phi;
    EXPECT_EQ(m.z_target, q.z_target) << "phi " << phi;
    EXPECT_EQ(cache.key(m), cache.key(q)) << "phi " << phi;
  }
  // A different relative target is a different key.
  EXPECT_NE(cache.key(query(z0, state(0.2, 0.95, 1.9, 0, 0, 0))), cache.key(q));
}

TEST(GaitCache, QuantisationMergesNearbyQueriesAndSeparatesOthers) {
  GaitCache cache({}, "test");
  const Eigen::VectorXd z0 = state(0, 0, 0, 0.2004, -0.1, 0.05);
  const Eigen::VectorXd target = state(-1.0002, 0.3, 0.1, 0, 0, 0);
  const std::string k = cache.key(query(z0, target));
  // Within the same quantum cell (|change| < 1e-4, values 4e-4 and 2e-4 from the cell edge).
  Eigen::VectorXd z0b = z0, targetb = target;
  z0b[3] += 0.5e-4;
  z0b[7] -= 0.9e-4;
  targetb[0] += 0.9e-4;
  EXPECT_EQ(cache.key(query(z0b, targetb)), k);
  // One quantum away, in any component: another key.
  for (int i : {0, 1, 2}) {
    Eigen::VectorXd t = target;
    t[i] += kQuantum;
    EXPECT_NE(cache.key(query(z0, t)), k) << "target " << i;
  }
  for (int i = 3; i < 10; ++i) {
    Eigen::VectorXd z = z0;
    z[i] += kQuantum;
    EXPECT_NE(cache.key(query(z, target)), k) << "z0 " << i;
  }
  // Free target components (weight 0) do not matter ...
  Eigen::VectorXd free_target = target;
  free_target.segment<3>(3) << 0.5, 0.5, 0.5;
  EXPECT_EQ(cache.key(query(z0, free_target)), k);
  // ... weighted ones do: a target momentum is part of the query.
  const Eigen::VectorXd all = Eigen::VectorXd::Ones(10);
  Eigen::VectorXd shaped0 = z0, shaped_target = target;
  shaped_target.tail<4>() = shaped0.tail<4>();
  Eigen::VectorXd other_target = shaped_target;
  other_target[3] += 0.1;
  EXPECT_NE(cache.key(query(shaped0, shaped_target, Primitive::kForward, all)),
            cache.key(query(shaped0, other_target, Primitive::kForward, all)));
  // And the primitive and the weights are.
  EXPECT_NE(cache.key(query(z0, target, Primitive::kTurn)), k);
  Eigen::VectorXd w = pose_weights();
  w[2] = 2.0;
  EXPECT_NE(cache.key(query(z0, target, Primitive::kForward, w)), k);
  w[2] = 1.0 + 1e-9;
  EXPECT_NE(cache.key(query(z0, target, Primitive::kForward, w)), k)
      << "a weight that differs in the 9th digit solves another problem";
}

TEST(GaitCache, FindReturnsTheStoredEntryAndNothingElse) {
  GaitCache cache({}, "test");
  const Eigen::VectorXd z0 = state(0, 0, 0, 0, 0, 0);
  const CanonicalQuery a = query(z0, state(-1.0, 0.0, 0.0, 0, 0, 0));
  const CanonicalQuery b = query(z0, state(-0.5, 0.1, 0.0, 0, 0, 0));
  cache.store(entry(a, 1));
  cache.store(entry(b, 2));
  EXPECT_EQ(cache.size(), 2u);
  const auto hit = cache.find(a);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->file.gait.alpha, entry(a, 1).file.gait.alpha);
  EXPECT_EQ(cache.find(b)->file.gait.alpha, entry(b, 2).file.gait.alpha);
  EXPECT_FALSE(cache.find(query(z0, state(-0.7, 0.0, 0.0, 0, 0, 0))));
  EXPECT_FALSE(cache.find(query(z0, state(-1.0, 0.0, 0.0, 0, 0, 0), Primitive::kTurn)));
  // Storing the same key again replaces the entry.
  cache.store(entry(a, 3));
  EXPECT_EQ(cache.size(), 2u);
  EXPECT_EQ(cache.find(a)->file.gait.alpha, entry(a, 3).file.gait.alpha);
  // A disabled cache stores and finds nothing.
  GaitCache off(disabled(), "test");
  off.store(entry(a, 1));
  EXPECT_FALSE(off.find(a));
  EXPECT_FALSE(off.nearest(a));
  EXPECT_EQ(off.size(), 0u);
}

TEST(GaitCache, NearestIsTheClosestInFeatureSpaceWithDeterministicTies) {
  const Eigen::VectorXd z0 = state(0, 0, 0, 0, 0, 0);
  std::vector<CanonicalQuery> stored;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int k = 0; k < 12; ++k) {
    const Eigen::VectorXd start = state(0, 0, 0, 0.2 * uniform(rng), 0.2 * uniform(rng), 0,
                                        0.3 * uniform(rng), 0.3 * uniform(rng));
    stored.push_back(query(start, state(uniform(rng), uniform(rng), uniform(rng), 0, 0, 0)));
  }
  GaitCache cache({}, "test");
  for (std::size_t k = 0; k < stored.size(); ++k)
    cache.store(entry(stored[k], static_cast<unsigned>(k)));
  // Not stored: another primitive (never returned) and other weights.
  cache.store(entry(query(z0, state(0.01, 0.01, 0.01, 0, 0, 0), Primitive::kTurn), 99));
  Eigen::VectorXd w2 = pose_weights();
  w2[2] = 3.0;
  cache.store(entry(query(z0, state(0.01, 0.01, 0.01, 0, 0, 0), Primitive::kForward, w2), 98));
  for (int trial = 0; trial < 20; ++trial) {
    const CanonicalQuery q = query(state(0, 0, 0, 0.2 * uniform(rng), 0, 0, 0.3 * uniform(rng)),
                                   state(uniform(rng), uniform(rng), uniform(rng), 0, 0, 0));
    // Independent nearest: brute force over what was stored with this primitive and weights.
    std::size_t best = 0;
    for (std::size_t k = 1; k < stored.size(); ++k)
      if ((stored[k].features() - q.features()).norm() <
          (stored[best].features() - q.features()).norm())
        best = k;
    const auto near = cache.nearest(q);
    ASSERT_TRUE(near);
    EXPECT_EQ(near->file.gait.alpha,
              entry(stored[best], static_cast<unsigned>(best)).file.gait.alpha)
        << "trial " << trial;
  }
  EXPECT_FALSE(cache.nearest(query(z0, state(0, 0, 0, 0, 0, 0), Primitive::kParallel)));

  // Ties: two entries at the same distance; the answer depends on neither insertion order nor
  // the hash map's, and it is the entry with the smaller key.
  const CanonicalQuery left = query(z0, state(-0.1, 0.0, 0.0, 0, 0, 0));
  const CanonicalQuery right = query(z0, state(0.1, 0.0, 0.0, 0, 0, 0));
  const CanonicalQuery middle = query(z0, state(0.0, 0.0, 0.0, 0, 0, 0));
  GaitCache ab({}, "test"), ba({}, "test");
  ab.store(entry(left, 1));
  ab.store(entry(right, 2));
  ba.store(entry(right, 2));
  ba.store(entry(left, 1));
  const auto x = ab.nearest(middle), y = ba.nearest(middle);
  ASSERT_TRUE(x && y);
  EXPECT_EQ(x->file.gait.alpha, y->file.gait.alpha);
  const CanonicalQuery& smaller = ab.key(left) < ab.key(right) ? left : right;
  EXPECT_EQ(ab.key(x->query), ab.key(smaller));
}

TEST(GaitCache, EntriesSurviveOnDiskAsGaitFiles) {
  TempDir dir("round_trip");
  const CanonicalQuery q = query(state(2, 3, 1, 0.1, 0, 0), state(1, 2, 0.5, 0, 0, 0));
  const CachedGait e = entry(q, 5);
  std::string key;
  {
    GaitCache cache(on_disk(dir.str()), "ctx-A");
    cache.store(e);
    key = cache.key(q);
    EXPECT_EQ(cache.disk_errors(), 0u);
  }
  // One file, named by 16 hex digits, a valid gait file holding the key.
  std::vector<fs::path> files;
  for (const auto& f : fs::directory_iterator(dir.path())) files.push_back(f.path());
  ASSERT_EQ(files.size(), 1u) << "no temporary file left behind";
  const std::string name = files[0].filename().string();
  EXPECT_EQ(name.size(), 16u + 5u) << name;
  EXPECT_EQ(name.find_first_not_of("0123456789abcdef"), 16u) << name;
  const GaitFile file = read_gait_file(files[0].string());
  EXPECT_EQ(file.gait.alpha, e.file.gait.alpha);
  EXPECT_EQ(file.z0, q.z0);
  EXPECT_EQ(file.z_target, q.z_target);
  EXPECT_EQ(file.primitive, "forward");
  std::ifstream in(files[0]);
  EXPECT_EQ(nlohmann::json::parse(in).at("cache_key").get<std::string>(), key);

  GaitCache again(on_disk(dir.str()), "ctx-A");
  EXPECT_EQ(again.size(), 1u);
  EXPECT_EQ(again.disk_errors(), 0u);
  const auto hit = again.find(q);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->file.gait.alpha, e.file.gait.alpha) << "bit-identical after the round trip";
  // Another context over the same folder never sees it (and it is not an error).
  GaitCache other(on_disk(dir.str()), "ctx-B");
  EXPECT_EQ(other.size(), 0u);
  EXPECT_EQ(other.disk_errors(), 0u);
  EXPECT_FALSE(other.find(q));
  EXPECT_FALSE(other.nearest(q));
  // Nor does a context that only starts like it.
  GaitCache longer(on_disk(dir.str()), "ctx");
  EXPECT_FALSE(longer.find(q));
}

TEST(GaitCache, CorruptAndForeignFilesAreSkippedAndCounted) {
  TempDir dir("corrupt");
  const CanonicalQuery q = query(state(0, 0, 0, 0, 0, 0), state(-1, 0, 0, 0, 0, 0));
  std::string good_file;
  {
    GaitCache cache(on_disk(dir.str()), "ctx");
    cache.store(entry(q, 1));
    for (const auto& f : fs::directory_iterator(dir.path())) good_file = f.path().string();
  }
  std::ifstream in(good_file);
  const nlohmann::json good = nlohmann::json::parse(in);
  auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir.path() / name) << text;
  };
  write("truncated.json", good.dump().substr(0, 200));
  write("not_json.json", "this is not JSON");
  write("foreign.json", R"({"hello": "world"})");  // no cache_key
  write("array.json", "[1, 2, 3]");
  nlohmann::json tampered = good;
  tampered["z0"][3] = 0.5;  // the key no longer matches its query
  write("tampered.json", tampered.dump());
  nlohmann::json no_target = good;  // the key's context, but no target to key on
  no_target.erase("z_target");
  no_target.erase("weights");
  write("no_target.json", no_target.dump());
  nlohmann::json bad_alpha = good;
  bad_alpha["alpha"] = {1, 2, 3};
  write("bad_alpha.json", bad_alpha.dump());
  write("notes.txt", "not an entry: ignored");
  write(".hidden.json", "temporary files are ignored");
  fs::create_directory(dir.path() / "folder.json");

  GaitCache cache(on_disk(dir.str()), "ctx");
  EXPECT_EQ(cache.size(), 1u);
  EXPECT_EQ(cache.disk_errors(), 7u);
  ASSERT_TRUE(cache.find(q));
  EXPECT_EQ(cache.find(q)->file.gait.alpha, entry(q, 1).file.gait.alpha);
}

TEST(GaitCache, FolderErrorsAreCountedAndTheCacheGoesOnInMemory) {
  TempDir dir("errors");
  fs::create_directories(dir.path());
  std::ofstream(dir.path() / "plain_file") << "x";
  const std::string bad = (dir.path() / "plain_file" / "cache").string();
  {
    // A folder that cannot be made costs the cache its disk, not the run: memory only,
    // counted (and warned about, naming the folder).
    GaitCache cache(on_disk(bad), "ctx");
    EXPECT_EQ(cache.disk_errors(), 1u);
    const CanonicalQuery q = query(state(0, 0, 0, 0, 0, 0), state(-1, 0, 0, 0, 0, 0));
    cache.store(entry(q, 1));
    EXPECT_TRUE(cache.find(q));
    EXPECT_EQ(cache.disk_errors(), 1u) << "memory only: no write was tried";
    EXPECT_FALSE(fs::exists(bad));
  }
  // The folder disappears under a running cache: stores count errors, memory still works.
  const std::string gone = (dir.path() / "gone").string();
  GaitCache cache(on_disk(gone), "ctx");
  fs::remove_all(gone);
  const CanonicalQuery q = query(state(0, 0, 0, 0, 0, 0), state(-1, 0, 0, 0, 0, 0));
  cache.store(entry(q, 1));
  EXPECT_EQ(cache.disk_errors(), 1u);
  EXPECT_TRUE(cache.find(q));
}

TEST(GaitCache, ConcurrentStoresOfTheSameEntryNeverCollide) {
  // Two caches of one process over one folder (two services) storing the same key: each
  // write goes to a temporary file of its own before the rename.
  TempDir dir("concurrent");
  const CanonicalQuery q = query(state(0, 0, 0, 0, 0, 0), state(-1, 0, 0, 0, 0, 0));
  GaitCache a(on_disk(dir.str()), "ctx"), b(on_disk(dir.str()), "ctx");
  auto hammer = [&](GaitCache& c, unsigned seed) {
    for (int k = 0; k < 300; ++k) c.store(entry(q, seed));
  };
  std::thread ta(hammer, std::ref(a), 1u), tb(hammer, std::ref(b), 2u);
  ta.join();
  tb.join();
  EXPECT_EQ(a.disk_errors() + b.disk_errors(), 0u);
  GaitCache reader(on_disk(dir.str()), "ctx");
  EXPECT_EQ(reader.disk_errors(), 0u);
  ASSERT_TRUE(reader.find(q));
  const Eigen::VectorXd alpha = reader.find(q)->file.gait.alpha;
  EXPECT_TRUE(alpha == entry(q, 1).file.gait.alpha || alpha == entry(q, 2).file.gait.alpha);
}

TEST(GaitCache, MalformedQueriesAreRejectedNamingTheSizes) {
  const Eigen::VectorXd z0 = state(0, 0, 0, 0, 0, 0);
  try {
    canonical_query(Primitive::kForward, z0, Eigen::VectorXd::Zero(9), pose_weights(), kQuantum);
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("10, 9 and 10"), std::string::npos) << e.what();
  }
  for (double quantum : {0.0, -1.0, std::nan("")}) {
    try {
      canonical_query(Primitive::kForward, z0, z0, pose_weights(), quantum);
      ADD_FAILURE() << quantum;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("quantum"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace anguilla::gait
