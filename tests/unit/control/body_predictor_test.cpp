#include "runtime/control/body_predictor.h"

#include <cmath>
#include <numbers>
#include <optional>
#include <stdexcept>

#include <gtest/gtest.h>

#include "runtime/gait/gait.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::control {
namespace {

constexpr double kPi = std::numbers::pi;
const model::EelParameters kReel;

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

// A start that is not at rest and not at the origin: pose (0.7, -1.2, 2.0), momentum
// (0.3, -0.2, 0.1) (body frame), shape from the timeline.
Eigen::VectorXd moving_start(const Eigen::VectorXd& r) {
  Eigen::VectorXd z = gait::rest_state(kReel, r);
  z.head<6>() << 0.7, -1.2, 2.0, 0.3, -0.2, 0.1;
  return z;
}

// The forward wave played twice from its own shape, the second period starting at t0 (SI).
// The first period absorbs the blend from the initial hold; the second starts with
// u(0) = u(T) and has none, so from t0 the timeline is the gait itself.
struct Played {
  gait::TravellingWave wave;
  SetpointTimeline timeline;
  double t0;
};
Played play_wave(const model::Units& units) {
  gait::TravellingWave wave =
      gait::travelling_wave(kReel, gait::Primitive::kForward, 5, gait::kPaperPeriod);
  SetpointTimeline tl(wave.shape0, 0.0, units);
  const double t0 = tl.append_gait(wave.gait, 0.0);
  tl.append_gait(wave.gait);
  return {wave, tl, t0};
}

// z(t) of the gait from z0 at model time t = k T / 4096 (RK4, 4096 steps per period: ~1e-11
// from the adaptive reference, integrators_test's 16x law from 2e-5 at 128 steps).
Eigen::VectorXd reference_at(const gait::Gait& g, const Eigen::VectorXd& z0, double t) {
  std::optional<Eigen::VectorXd> at;
  gait::SimulationOptions o;
  o.steps_per_period = 4096;
  const Eigen::VectorXd end =
      gait::simulate_gait(kReel, g, z0, o, [&](double tt, const Eigen::VectorXd& z) {
        if (std::abs(tt - t) < 1e-9) at = z;
      });
  if (std::abs(t - g.basis.period()) < 1e-9) return end;
  EXPECT_TRUE(at.has_value()) << "t = " << t << " is not on the reference grid";
  return at.value_or(end);
}

TEST(BodyPredictor, AlongAGaitEqualsTheGaitsSimulationAndConvergesAtFourthOrder) {
  const model::Units units;
  const Played p = play_wave(units);
  const Eigen::VectorXd z0 = moving_start(p.wave.shape0);
  gait::SimulationOptions adaptive;
  adaptive.adaptive = true;
  const Eigen::VectorXd reference = gait::simulate_gait(kReel, p.wave.gait, z0, adaptive);
  const double t1 = p.t0 + units.time_to_si(gait::kPaperPeriod);
  const Eigen::VectorXd fine = predict_state(kReel, units, p.timeline, z0, p.t0, t1, 0.02);
  const Eigen::VectorXd coarse = predict_state(kReel, units, p.timeline, z0, p.t0, t1, 0.04);
  const double e_fine = max_abs(fine - reference), e_coarse = max_abs(coarse - reference);
  // 315 RK4 steps: (0.049 / 0.02)^4 = 36 times less than 128 steps' 2e-5 (measured 3.2e-7).
  EXPECT_LE(e_fine, 1e-6);
  EXPECT_GT(e_coarse / e_fine, 12.0) << "RK4: half the step, 1/16 the error (measured 18.6)";
  EXPECT_LT(e_coarse / e_fine, 22.0);
  // The body really moved (the comparison is not between two states at rest).
  EXPECT_GT(std::hypot(fine[0] - z0[0], fine[1] - z0[1]), 1.0);
  EXPECT_LE(max_abs(fine.tail(4) - p.wave.shape0), 1e-12);

  // Half a period: the shape part is the timeline's, the rest the reference's.
  const double t_half = p.t0 + units.time_to_si(gait::kPaperPeriod / 2);
  const Eigen::VectorXd half = predict_state(kReel, units, p.timeline, z0, p.t0, t_half, 0.02);
  const Eigen::VectorXd ref_half = reference_at(p.wave.gait, z0, gait::kPaperPeriod / 2);
  EXPECT_LE(max_abs(half - ref_half), 1e-6);
  EXPECT_LE(max_abs(half.tail(4) - p.timeline.sample(t_half).position), 1e-15);
}

TEST(BodyPredictor, ScalesWithTheTimeUnit) {
  // The same model-unit motion played on a slower or faster SI clock: the prediction over
  // the same model time is the same state (model units), to rounding.
  const Played one = play_wave(model::Units{});
  const Eigen::VectorXd z0 = moving_start(one.wave.shape0);
  const double tm = 0.37 * gait::kPaperPeriod;
  const Eigen::VectorXd base =
      predict_state(kReel, model::Units{}, one.timeline, z0, one.t0, one.t0 + tm);
  // Against the reference at a point of its grid (0.375 T = 1536 of its 4096 steps).
  const Eigen::VectorXd ref = reference_at(one.wave.gait, z0, gait::kPaperPeriod * 0.375);
  const Eigen::VectorXd at_grid = predict_state(kReel, model::Units{}, one.timeline, z0, one.t0,
                                                one.t0 + gait::kPaperPeriod * 0.375);
  EXPECT_LE(max_abs(at_grid - ref), 5e-7);  // measured 1.2e-7
  for (double spu : {2.0, 0.25, 3.7}) {
    const model::Units units{1.0, spu, 1.0};
    const Played p = play_wave(units);
    EXPECT_NEAR(p.t0, spu * gait::kPaperPeriod, 1e-12);
    const Eigen::VectorXd z =
        predict_state(kReel, units, p.timeline, z0, p.t0, p.t0 + units.time_to_si(tm));
    EXPECT_LE(max_abs(z - base), 1e-10) << "seconds_per_unit " << spu;
    const Eigen::VectorXd g = predict_state(kReel, units, p.timeline, z0, p.t0,
                                            p.t0 + units.time_to_si(gait::kPaperPeriod * 0.375));
    EXPECT_LE(max_abs(g - ref), 5e-7) << "seconds_per_unit " << spu;
  }
}

TEST(BodyPredictor, DuringAHoldTheBodyGlidesLikeTheZeroGait) {
  // Joints held: u = 0, the momentum decays under the drag. Independent integration: the
  // zero gait over a period of exactly the span.
  const model::Units units{1.0, 1.5, 1.0};
  Eigen::VectorXd r(4);
  r << 0.4, -0.2, 0.3, 0.1;
  const SetpointTimeline tl(r, 0.0, units);
  const Eigen::VectorXd z0 = moving_start(r);
  const double span_si = 3.0;
  gait::Gait still;
  still.basis = gait::FourierBasis(5, units.time_from_si(span_si));
  gait::SimulationOptions adaptive;
  adaptive.adaptive = true;
  const Eigen::VectorXd reference = gait::simulate_gait(kReel, still, z0, adaptive);
  const Eigen::VectorXd z = predict_state(kReel, units, tl, z0, 1.0, 1.0 + span_si);
  EXPECT_LE(max_abs(z - reference), 1e-8);  // measured 5e-10
  EXPECT_LT(max_abs(z.segment<3>(3)), 0.5 * max_abs(z0.segment<3>(3))) << "momentum decays";
  EXPECT_GT(std::abs(z[0] - z0[0]), 1e-3) << "the body glides";
}

TEST(BodyPredictor, ZeroSpanKeepsTheStateAndTheShapeComesFromTheTimeline) {
  const Played p = play_wave(model::Units{});
  Eigen::VectorXd z0 = moving_start(Eigen::VectorXd::Constant(4, 9.0));  // stale shape
  const double t = p.t0 + 1.234;
  const Eigen::VectorXd z = predict_state(kReel, model::Units{}, p.timeline, z0, t, t);
  EXPECT_LE(max_abs(z.head<6>() - z0.head<6>()), 0.0);
  EXPECT_LE(max_abs(z.tail(4) - p.timeline.sample(t).position), 0.0);
  EXPECT_THROW(predict_state(kReel, model::Units{}, p.timeline, z0, t, t - 0.1),
               std::invalid_argument);
}

}  // namespace
}  // namespace anguilla::control
