#include "runtime/gait/gait_service.h"

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "runtime/gait/gait_limits.h"
#include "runtime/gait/nominal_gaits.h"

namespace anguilla::gait {
namespace {

namespace fs = std::filesystem;
const model::EelParameters kReel;
const FourierBasis kBasis(5, kPaperPeriod);

model::JointLimits reel_limits() { return model::JointLimits::uniform(4, 1.4, 2.5, 20.0); }

std::unique_ptr<GaitService> service(SolveOptions options = {},
                                     model::JointLimits limits = reel_limits(),
                                     model::Units units = {}, GaitCacheOptions cache = {}) {
  return std::make_unique<GaitService>(kReel, kBasis, options, limits, units, cache);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

Eigen::VectorXd pose_weights() {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(10);
  w.head<3>().setOnes();
  return w;
}

// A start with pose (x, y, theta) and momentum p, shape r (both on the 1e-3 grid, so the
// canonical start is this one moved to the origin, exactly).
Eigen::VectorXd start(double x, double y, double theta, Eigen::Vector3d p = Eigen::Vector3d::Zero(),
                      Eigen::Vector4d r = Eigen::Vector4d::Zero()) {
  Eigen::VectorXd z(10);
  z << x, y, theta, p, r;
  return z;
}

// The pose `rel` (in the start's body frame) in the world: g0 * rel.
Eigen::Vector3d compose(const Eigen::VectorXd& z0, const Eigen::Vector3d& rel) {
  const double c = std::cos(z0[2]), s = std::sin(z0[2]);
  return {z0[0] + c * rel[0] - s * rel[1], z0[1] + s * rel[0] + c * rel[1], z0[2] + rel[2]};
}

GaitQuery query(Primitive p, const Eigen::VectorXd& z0, const Eigen::Vector3d& relative_target) {
  GaitQuery q;
  q.primitive = p;
  q.z0 = z0;
  q.z_target = z0;
  q.z_target.head<3>() = compose(z0, relative_target);
  q.z_target.segment<3>(3).setZero();
  q.weights = pose_weights();
  return q;
}

// Forward D: towards the head, -x of the body frame (primitive.h).
GaitQuery forward(const Eigen::VectorXd& z0, double d) {
  return query(Primitive::kForward, z0, {-d, 0.0, 0.0});
}

double pose_error(const Eigen::VectorXd& z, const Eigen::Vector3d& pose) {
  Eigen::Vector3d e = z.head<3>() - pose;
  e[2] = wrap_angle(e[2]);
  return e.norm();
}

void expect_reaches(const GaitPlan& plan, const GaitQuery& q, const Eigen::Vector3d& relative) {
  // Canonical: from (0, 0, 0, p, r) to the relative target, to the solver's tolerance
  // (re-simulated with simulate_gait, the planning model at the service's steps).
  Eigen::VectorXd zc = q.z0;
  zc.head<3>().setZero();
  const Eigen::VectorXd end_c = simulate_gait(kReel, plan.gait, zc);
  EXPECT_LE(pose_error(end_c, relative), 1e-6 + 1e-9);
  // Real: SE(2) moves the whole solution, so the end is g0 * (canonical end), to rounding,
  // and that is the real target.
  const Eigen::VectorXd end_r = simulate_gait(kReel, plan.gait, q.z0);
  EXPECT_LE(pose_error(end_r, compose(q.z0, end_c.head<3>())), 1e-9);
  EXPECT_LE((end_r.tail<7>() - end_c.tail<7>()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE(pose_error(end_r, q.z_target.head<3>()), 1e-6 + 1e-9);
}

TEST(GaitService, SolvedPlanReachesTheTargetFromTheCanonicalAndTheRealStart) {
  auto s = service();
  // Forward 1.0 from a rotated, translated rest start.
  const GaitQuery f = forward(start(1.5, -2.0, 2.2), 1.0);
  const GaitPlan pf = s->take(s->submit(f));
  ASSERT_EQ(pf.source, GaitSource::kSolved) << pf.note;
  EXPECT_TRUE(pf.note.empty());
  EXPECT_NEAR(pf.j, pf.gait.alpha.squaredNorm(), 1e-12);
  EXPECT_LE(pf.terminal_error, 1e-6);
  expect_reaches(pf, f, {-1.0, 0.0, 0.0});
  // A turn from a moving, bent start (heading past 2 pi: headings are continuous).
  const GaitQuery t =
      query(Primitive::kTurn, start(-3.0, 0.5, 7.0, {0.05, -0.02, 0.01}, {0.1, 0.2, -0.1, 0.05}),
            {0.0, 0.0, -0.5});
  const GaitPlan pt = s->take(s->submit(t));
  ASSERT_EQ(pt.source, GaitSource::kSolved) << pt.note;
  expect_reaches(pt, t, {0.0, 0.0, -0.5});
  EXPECT_FALSE(gait_limit_violation(pt.gait, t.z0.tail(4), reel_limits(), model::Units{}, 1024));
  const GaitServiceStats st = s->stats();
  EXPECT_EQ(st.submitted, 2u);
  EXPECT_EQ(st.solved, 2u);
  EXPECT_EQ(st.failed + st.fallbacks + st.cache_hits, 0u);
}

TEST(GaitService, RepeatedAndMovedQueriesAreCacheHitsWithTheSameGait) {
  auto s = service();
  const GaitQuery q = forward(start(0.3, 0.4, -1.0), 0.8);
  const GaitPlan first = s->take(s->submit(q));
  ASSERT_EQ(first.source, GaitSource::kSolved) << first.note;
  EXPECT_EQ(s->cache().size(), 1u);
  // Answered at submit: poll has it at once.
  const auto again = s->poll(s->submit(q));
  ASSERT_TRUE(again);
  EXPECT_EQ(again->source, GaitSource::kCache);
  EXPECT_EQ(again->gait.alpha, first.gait.alpha);
  EXPECT_EQ(again->solve_ms, 0.0);
  // The same step elsewhere and facing elsewhere is the same canonical query.
  const GaitQuery moved = forward(start(-7.0, 2.0, 2.5), 0.8);
  const auto hit = s->poll(s->submit(moved));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->source, GaitSource::kCache);
  EXPECT_EQ(hit->gait.alpha, first.gait.alpha);
  expect_reaches(*hit, moved, {-0.8, 0.0, 0.0});
  const GaitServiceStats st = s->stats();
  EXPECT_EQ(st.submitted, 3u);
  EXPECT_EQ(st.solved, 1u);
  EXPECT_EQ(st.cache_hits, 2u);
}

TEST(GaitService, StarvedSolverFallsBackToTheWaveAndSaysWhy) {
  // Starved by work (SolveOptions::max_jacobians), which no host's speed changes: a bent
  // start (the nominal table does not apply) takes tens of Jacobians from the wave.
  SolveOptions o;
  o.max_jacobians = 2;
  auto s = service(o);
  const Eigen::Vector4d bent(0.4, -0.4, 0.4, -0.4);
  const GaitQuery q = forward(start(0, 0, 0, Eigen::Vector3d::Zero(), bent), 1.0);
  const GaitPlan p = s->take(s->submit(q));
  EXPECT_EQ(p.source, GaitSource::kWave);
  EXPECT_TRUE(contains(p.note, "solve failed")) << p.note;
  EXPECT_TRUE(contains(p.note, "work budget of 2 Jacobians hit")) << p.note;
  EXPECT_FALSE(contains(p.note, "time limit")) << p.note;
  EXPECT_TRUE(contains(p.note, "forward wave")) << p.note;
  const TravellingWave wave = travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod);
  EXPECT_EQ(p.gait.alpha, wave.gait.alpha);
  EXPECT_NEAR(p.j, wave.gait.cost(), 1e-12);
  // Tail first: the reversed wave.
  const GaitPlan back =
      s->take(s->submit(forward(start(0, 0, 0, Eigen::Vector3d::Zero(), bent), -1.0)));
  EXPECT_EQ(back.gait.alpha,
            travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod, true).gait.alpha);
  EXPECT_EQ(s->cache().size(), 0u) << "a failed solve is not cached";
  const GaitServiceStats st = s->stats();
  EXPECT_EQ(st.failed, 2u);
  EXPECT_EQ(st.fallbacks, 2u);
  EXPECT_EQ(st.solved, 0u);
  // The same query with work to spare is solved: the budget, not the target, starved it.
  auto fed = service();
  EXPECT_EQ(fed->take(fed->submit(q)).source, GaitSource::kSolved);
}

// The wall-clock limit (real-time runs) starves a solve the same way, and says so: a solve
// whose clock started an hour ago is past any limit at once, on any host.
TEST(GaitService, ASolvePastItsTimeLimitSaysTimeLimit) {
  SolveOptions o;
  o.time_limit_s = 1.0;
  o.clock_start = std::chrono::steady_clock::now() - std::chrono::hours(1);
  auto s = service(o);
  const Eigen::Vector4d bent(0.4, -0.4, 0.4, -0.4);
  const GaitPlan p = s->take(s->submit(forward(start(0, 0, 0, Eigen::Vector3d::Zero(), bent), 1.0)));
  EXPECT_EQ(p.source, GaitSource::kWave);
  EXPECT_TRUE(contains(p.note, "time limit 1 s hit")) << p.note;
  EXPECT_FALSE(contains(p.note, "work budget")) << p.note;
}

TEST(GaitService, FallbackPrefersTheNearestCachedGait) {
  const fs::path dir =
      fs::temp_directory_path() / ("anguilla_gait_service_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  GaitCacheOptions cache;
  cache.directory = dir.string();
  GaitPlan solved;
  {
    auto s = service({}, reel_limits(), {}, cache);
    solved = s->take(s->submit(forward(start(0, 0, 0), 1.0)));
    ASSERT_EQ(solved.source, GaitSource::kSolved) << solved.note;
    // Directly: a near query gets that gait, and the note carries the reason.
    const GaitPlan near = s->fallback(forward(start(5, 5, 1), 0.97), "deadline missed");
    EXPECT_EQ(near.source, GaitSource::kFallback);
    EXPECT_EQ(near.gait.alpha, solved.gait.alpha);
    EXPECT_TRUE(contains(near.note, "deadline missed")) << near.note;
    EXPECT_TRUE(contains(near.note, "nearest")) << near.note;
    // Another primitive has no cached neighbour: its wave.
    const GaitPlan turn = s->fallback(query(Primitive::kTurn, start(0, 0, 0), {0, 0, -0.5}), "x");
    EXPECT_EQ(turn.source, GaitSource::kWave);
    EXPECT_TRUE(contains(turn.note, "turn wave")) << turn.note;
  }
  // A starved service over the same folder (neither the work budget nor the iteration caps are
  // part of the context). Starved by work and iterations, never by time: a solve from the
  // nominal table can finish inside the smallest time limit on a fast, idle machine.
  SolveOptions o;
  o.max_jacobians = 1;
  o.steer_max_iterations = 0;
  o.max_iterations_per_stage = 0;
  o.sqp.max_iterations = 0;
  auto s = service(o, reel_limits(), {}, cache);
  EXPECT_EQ(s->cache().size(), 1u);
  const GaitPlan p = s->take(s->submit(forward(start(0, 0, 0), 0.9)));
  EXPECT_EQ(p.source, GaitSource::kFallback);
  EXPECT_EQ(p.gait.alpha, solved.gait.alpha);
  EXPECT_TRUE(contains(p.note, "solve failed")) << p.note;
  fs::remove_all(dir);
}

// A cache file names the numerics that solved it (a version and the integrator): a file
// from an earlier solver (here: the same entry relabelled version 1) is never reused.
TEST(GaitService, CacheFilesFromAnEarlierSolverAreNotReused) {
  const fs::path dir =
      fs::temp_directory_path() / ("anguilla_gait_numerics_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  GaitCacheOptions cache;
  cache.directory = dir.string();
  const GaitQuery q = forward(start(0, 0, 0), 1.0);
  {
    auto s = service({}, reel_limits(), {}, cache);
    ASSERT_EQ(s->take(s->submit(q)).source, GaitSource::kSolved);
  }
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path());
  ASSERT_EQ(files.size(), 1u);
  nlohmann::json j = nlohmann::json::parse(std::ifstream(files[0]));
  std::string key = j.at("cache_key").get<std::string>();
  ASSERT_EQ(key.rfind("num4t", 0), 0u) << key;
  EXPECT_TRUE(contains(key, fmt::format("t{:016x}|", nominal_table_fingerprint()))) << key;
  EXPECT_TRUE(contains(key, "|s96rk8|")) << key;
  {
    auto s = service({}, reel_limits(), {}, cache);  // the same numerics: a hit
    EXPECT_EQ(s->cache().size(), 1u);
    EXPECT_EQ(s->take(s->submit(q)).source, GaitSource::kCache);
  }
  key.replace(0, 4, "num1");
  j["cache_key"] = key;
  std::ofstream(files[0]) << j.dump();
  auto s = service({}, reel_limits(), {}, cache);
  EXPECT_EQ(s->cache().size(), 0u);
  EXPECT_EQ(s->take(s->submit(q)).source, GaitSource::kSolved);
  fs::remove_all(dir);
}

TEST(GaitService, SolvedPlansKeepTightLimitsAndTheWaveIsNamedWhenItLeavesThem) {
  // The forward wave bends every joint to pi/6 = 0.52 rad; the limits allow 0.3.
  const model::JointLimits tight = model::JointLimits::uniform(4, 0.3, 2.5, 20.0);
  ASSERT_TRUE(
      gait_limit_violation(travelling_wave(kReel, Primitive::kForward, 5, kPaperPeriod).gait,
                           Eigen::VectorXd::Zero(4), tight, model::Units{}));
  auto s = service({}, tight);
  const GaitQuery q = forward(start(0, 0, 0), 1.0);
  const GaitPlan p = s->take(s->submit(q));
  ASSERT_EQ(p.source, GaitSource::kSolved) << p.note;
  EXPECT_FALSE(gait_limit_violation(p.gait, q.z0.tail(4), tight, model::Units{}, 1024));
  expect_reaches(p, q, {-1.0, 0.0, 0.0});
  // Starved, the fallback is the wave, and the note says it leaves the limits too.
  SolveOptions o;
  o.max_jacobians = 1;  // and no iterations: starved by work, on any host
  o.steer_max_iterations = 0;
  o.max_iterations_per_stage = 0;
  o.sqp.max_iterations = 0;
  auto starved = service(o, tight);
  const GaitPlan w = starved->take(starved->submit(forward(start(0, 0, 0), 1.1)));
  EXPECT_EQ(w.source, GaitSource::kWave);
  EXPECT_TRUE(contains(w.note, "it too leaves the limits")) << w.note;
  EXPECT_TRUE(contains(w.note, "outside [-0.3, 0.3]")) << w.note;
  // Limits no gait can keep: the solve fails, the note says why.
  auto hopeless = service({}, model::JointLimits::uniform(4, 0.3, 0.02, 20.0));
  const GaitPlan h = hopeless->take(hopeless->submit(forward(start(0, 0, 0), 1.0)));
  EXPECT_NE(h.source, GaitSource::kSolved);
  EXPECT_TRUE(contains(h.note, "solve failed")) << h.note;
  EXPECT_TRUE(contains(h.note, "it too leaves the limits")) << h.note;
  EXPECT_EQ(hopeless->cache().size(), 0u);
}

TEST(GaitService, SiLimitsAreConvertedWithTheTimeUnit) {
  // Two SI seconds per model unit: 0.175 rad/s is 0.35 rad/T, which binds forward 1.0
  // (whose free optimum peaks at 0.38 rad/T).
  const model::Units units{1.0, 2.0, 1.0};
  const model::JointLimits limits = model::JointLimits::uniform(4, 1.4, 0.175, 20.0);
  auto s = service({}, limits, units);
  const GaitQuery q = forward(start(0, 0, 0), 1.0);
  const GaitPlan p = s->take(s->submit(q));
  ASSERT_EQ(p.source, GaitSource::kSolved) << p.note;
  EXPECT_FALSE(gait_limit_violation(p.gait, q.z0.tail(4), limits, units, 1024));
  double peak = 0.0;  // [rad/T]
  for (int k = 0; k < 1024; ++k)
    peak = std::max(peak, p.gait.velocity(kPaperPeriod * k / 1024).cwiseAbs().maxCoeff());
  EXPECT_LE(peak, 0.35);
  EXPECT_GT(peak, 0.97 * 0.35 - 0.01) << "the limit binds at 0.35 rad/T, not 0.175";
}

TEST(GaitService, PollTakeAndCancel) {
  auto s = service();
  EXPECT_FALSE(s->poll(12345)) << "unknown ticket";
  EXPECT_THROW(s->take(12345), std::logic_error) << "take of an unknown ticket must not hang";
  const GaitQuery a = forward(start(0, 0, 0), 0.6);
  const GaitQuery b = forward(start(0, 0, 0), 0.7);
  const GaitService::Ticket ta = s->submit(a);
  s->cancel(ta);  // before or after its solve: either way no plan comes
  const GaitService::Ticket tb = s->submit(b);
  EXPECT_NE(ta, tb);
  const GaitPlan pb = s->take(tb);  // the worker is FIFO: a's solve has finished too
  EXPECT_EQ(pb.source, GaitSource::kSolved) << pb.note;
  EXPECT_FALSE(s->poll(tb)) << "a plan is handed out once";
  EXPECT_THROW(s->take(tb), std::logic_error);
  EXPECT_FALSE(s->poll(ta)) << "cancelled";
  EXPECT_THROW(s->take(ta), std::logic_error);
  // The cancelled solve still filled the cache.
  EXPECT_EQ(s->cache().size(), 2u);
  const auto hit = s->poll(s->submit(a));
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->source, GaitSource::kCache);
  s->cancel(987654);  // unknown: ignored
  // poll() eventually has every submitted plan (no timing assumed: wait via take's order).
  const GaitService::Ticket tc = s->submit(forward(start(0, 0, 0), 0.65));
  const GaitService::Ticket td = s->submit(forward(start(0, 0, 0), 0.75));
  s->take(td);
  const auto pc = s->poll(tc);
  ASSERT_TRUE(pc);
  EXPECT_EQ(pc->source, GaitSource::kSolved);
}

TEST(GaitService, MalformedQueriesThrowNamingTheValue) {
  auto s = service();
  const GaitQuery good = forward(start(0, 0, 0), 1.0);
  auto expect_error = [&](GaitQuery q, const std::string& part) {
    try {
      s->submit(q);
      ADD_FAILURE() << "accepted: expected an error naming " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(), part)) << e.what();
    }
    try {
      s->fallback(q, "x");
      ADD_FAILURE() << "fallback accepted: expected an error naming " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(), part)) << e.what();
    }
  };
  GaitQuery q = good;
  q.z0[3] = std::nan("");
  expect_error(q, "z0[3] = nan");
  q = good;
  q.z_target[1] = std::numeric_limits<double>::infinity();
  expect_error(q, "z_target[1] = inf");
  q = good;
  q.z_target.conservativeResize(9);
  expect_error(q, "z_target has 9 entries, expected 10");
  q = good;
  q.weights = Eigen::VectorXd();
  expect_error(q, "weights has 0 entries");
  q = good;
  q.weights[2] = -1.0;
  expect_error(q, "weights[2] = -1");
  EXPECT_EQ(s->stats().submitted, 0u);
}

TEST(GaitService, InvalidSettingsAreRejectedAtConstruction) {
  auto expect_error = [](auto make, const std::string& part) {
    try {
      make();
      ADD_FAILURE() << "accepted: expected an error naming " << part;
    } catch (const std::invalid_argument& e) {
      EXPECT_TRUE(contains(e.what(), part)) << e.what();
    }
  };
  model::JointLimits three = model::JointLimits::uniform(3, 1.0, 1.0, 1.0);
  expect_error([&] { service({}, three); }, "3 joints");
  model::JointLimits ragged = reel_limits();
  ragged.min_angle.pop_back();
  expect_error([&] { service({}, ragged); }, "3 minimum angles but 4 maximum");
  expect_error(
      [&] {
        service({}, reel_limits(), model::Units{1.0, 0.0, 1.0});
      },
      "seconds_per_unit");
  for (double bad : {0.0, -1.0}) {
    SolveOptions o;
    o.time_limit_s = bad;
    expect_error([&] { service(o); }, "time_limit_s");
  }
  SolveOptions o;
  o.steps_per_period = 4;
  expect_error([&] { service(o); }, "steps_per_period = 4");
}

}  // namespace
}  // namespace anguilla::gait
