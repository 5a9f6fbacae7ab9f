#include "runtime/control/setpoint_timeline.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "runtime/gait/travelling_wave.h"

namespace anguilla::control {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = std::numbers::pi;
const model::EelParameters kReel;

// A gait with every harmonic in use (seeded, so reproducible): u of order 1 rad/T, du/dt of
// order 5 rad/T^2.
gait::Gait random_gait(unsigned seed, double scale = 0.3) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> uniform(-scale, scale);
  gait::Gait g;
  for (int k = 0; k < g.alpha.size(); ++k) g.alpha[k] = uniform(rng);
  return g;
}

Eigen::VectorXd shape(double a, double b, double c, double d) {
  Eigen::VectorXd r(4);
  r << a, b, c, d;
  return r;
}

double max_abs(const Eigen::VectorXd& v) { return v.cwiseAbs().maxCoeff(); }

// Bound on |d2r/dt2| for the scenarios below [rad/s^2] (gaits ~5 at spu = 1, blends
// 4 du / tau_b ~ 4 * 3 / 0.5): a velocity jump at a change would be ~0.1 or more.
constexpr double kMaxAcceleration = 200.0;

// Position and velocity continuity at time t: across 2 eps the position may move by the
// velocity times 2 eps, the velocity by the acceleration bound times 2 eps.
void expect_continuous(const SetpointTimeline& tl, double t, const std::string& what,
                       double max_acceleration = kMaxAcceleration) {
  constexpr double eps = 1e-7;
  const JointSetpoint a = tl.sample(t - eps), b = tl.sample(t + eps);
  const double v = std::max(max_abs(a.velocity), max_abs(b.velocity));
  EXPECT_LE(max_abs(b.position - a.position), 1.01 * v * 2.0 * eps + 1e-12)
      << what << ": position jump at t = " << t;
  EXPECT_LE(max_abs(b.velocity - a.velocity), max_acceleration * 2.0 * eps + 1e-12)
      << what << ": velocity jump at t = " << t;
}

// The velocity is the time derivative of the position: central differences with h = 1e-5
// (truncation h^2 r''' / 6 < 1e-8, rounding 1e-16 / h) on a grid over [t_from, t_to],
// skipping points within 3 h of a kink of r'' (segment changes and blend ends), where
// the central difference itself is only O(h) accurate.
void expect_velocity_is_derivative(const SetpointTimeline& tl, double t_from, double t_to,
                                   const std::vector<double>& kinks, const std::string& what) {
  constexpr double h = 1e-5;
  int checked = 0;
  for (double t = t_from; t <= t_to; t += 0.0071) {
    bool near_kink = false;
    for (double k : kinks) near_kink = near_kink || std::abs(t - k) < 3.0 * h;
    if (near_kink) continue;
    const Eigen::VectorXd fd = (tl.sample(t + h).position - tl.sample(t - h).position) / (2.0 * h);
    const Eigen::VectorXd v = tl.sample(t).velocity;
    ASSERT_LE(max_abs(fd - v), 1e-6)
        << what << ": at t = " << t << " fd " << fd.transpose() << " velocity " << v.transpose();
    ++checked;
  }
  EXPECT_GT(checked, 10);
}

TEST(SetpointTimeline, GaitSegmentReproducesTheGaitsClosedFormInSiTime) {
  for (double spu : {1.0, 2.5, 0.4}) {
    const model::Units units{1.0, spu, 1.0};
    const gait::Gait g = random_gait(1);
    const Eigen::VectorXd r0 = shape(0.1, -0.2, 0.3, 0.05);
    // A first period from the hold (blended), then the same gait again: u(T) = u(0), so the
    // second period has no blend and must be the closed form exactly.
    SetpointTimeline tl(r0, 1.0, units);
    const double t1 = tl.append_gait(g, 1.0);
    EXPECT_NEAR(t1 - 1.0, 2.0 * kPi * spu, 1e-12) << "a period lasts T seconds_per_unit";
    const double t2 = tl.append_gait(g);
    EXPECT_NEAR(t2 - t1, 2.0 * kPi * spu, 1e-12);
    for (double tau = 0.0; tau < t2 - t1; tau += 0.37) {
      const double tm = tau / spu;
      const JointSetpoint s = tl.sample(t1 + tau);
      EXPECT_LE(max_abs(s.position - g.shape(r0, tm)), 1e-12) << "spu " << spu << " tau " << tau;
      EXPECT_LE(max_abs(s.velocity - g.velocity(tm) / spu), 1e-12)
          << "spu " << spu << " tau " << tau;
      EXPECT_TRUE(tl.gait_active(t1 + tau));
      EXPECT_DOUBLE_EQ(tl.segment_start(t1 + tau), t1);
    }
    // With no blend at all the first period is the closed form too.
    SetpointTimeline plain(r0, 0.0, units, 0.0);
    plain.append_gait(g, 0.0);
    for (double tau = 0.0; tau < 2.0 * kPi * spu; tau += 0.41) {
      const JointSetpoint s = plain.sample(tau);
      EXPECT_LE(max_abs(s.position - g.shape(r0, tau / spu)), 1e-12);
      EXPECT_LE(max_abs(s.velocity - g.velocity(tau / spu) / spu), 1e-12);
    }
  }
}

TEST(SetpointTimeline, GaitToGaitBlendFollowsTheHermiteLaw) {
  const model::Units units{1.0, 1.5, 1.0};
  const gait::Gait a = random_gait(2), b = random_gait(3);
  const Eigen::VectorXd r0 = shape(0.0, 0.1, -0.1, 0.2);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(a, 0.0);
  tl.append_gait(b);
  const double spu = units.seconds_per_unit;
  const Eigen::VectorXd r1 = a.shape(r0, a.basis.period());  // = r0 (periodic)
  const Eigen::VectorXd du = a.velocity(a.basis.period()) / spu - b.velocity(0.0) / spu;
  ASSERT_GT(max_abs(du), 0.1) << "the two gaits must start differently";
  const double tau_b = 0.5;  // min(blend_time, half the period)
  for (double x = 0.0; x <= 1.0 + 1e-12; x += 1.0 / 24.0) {
    const double tau = x * tau_b;
    const JointSetpoint s = tl.sample(t1 + tau);
    const Eigen::VectorXd own = b.shape(r1, tau / spu);
    const Eigen::VectorXd delta = du * (tau_b * x * (1 - x) * (1 - x));
    EXPECT_LE(max_abs(s.position - own - delta), 1e-12) << "x = " << x;
    const Eigen::VectorXd ddelta = du * ((1 - x) * (1 - 3 * x));
    EXPECT_LE(max_abs(s.velocity - b.velocity(tau / spu) / spu - ddelta), 1e-12) << "x = " << x;
  }
  // Peak deviation 4/27 du tau_b at tau_b / 3; nothing left at and after tau_b.
  const Eigen::VectorXd peak =
      tl.sample(t1 + tau_b / 3.0).position - b.shape(r1, tau_b / 3.0 / spu);
  EXPECT_LE(max_abs(peak - 4.0 / 27.0 * tau_b * du), 1e-12);
  for (double tau : {tau_b, tau_b + 0.01, 1.0, 3.0}) {
    const JointSetpoint s = tl.sample(t1 + tau);
    EXPECT_LE(max_abs(s.position - b.shape(r1, tau / spu)), 1e-12) << "tau " << tau;
    EXPECT_LE(max_abs(s.velocity - b.velocity(tau / spu) / spu), 1e-12) << "tau " << tau;
  }
  expect_continuous(tl, 0.0, "hold -> gait");
  expect_continuous(tl, t1, "gait -> gait");
  expect_velocity_is_derivative(tl, -0.5, t1 + 3.0, {0.0, 0.5, t1, t1 + tau_b}, "gait -> gait");
}

TEST(SetpointTimeline, ShortGaitBlendsOverHalfThePeriod) {
  // blend_time longer than half the period: tau_b = T / 2 (the segment ends blend-free).
  const model::Units units{1.0, 0.1, 1.0};  // T = 0.628 s
  const gait::Gait g = random_gait(4);
  const Eigen::VectorXd r0 = Eigen::VectorXd::Zero(4);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(g, 0.0);
  const double tau_b = 0.5 * t1;
  const Eigen::VectorXd du = -g.velocity(0.0) / units.seconds_per_unit;
  const Eigen::VectorXd peak = tl.sample(tau_b / 3.0).position - g.shape(r0, tau_b / 3.0 / 0.1);
  EXPECT_LE(max_abs(peak - 4.0 / 27.0 * tau_b * du), 1e-10);
  const JointSetpoint after = tl.sample(tau_b + 1e-3);
  EXPECT_LE(max_abs(after.position - g.shape(r0, (tau_b + 1e-3) / 0.1)), 1e-12);
  // u ~ 17 rad/s, du/dt ~ 500 rad/s^2 at this time scale.
  expect_continuous(tl, 0.0, "hold -> short gait", 2000.0);
  expect_continuous(tl, t1, "short gait -> end", 2000.0);
  expect_velocity_is_derivative(tl, -0.1, t1 + 0.8, {0.0, tau_b, t1, t1 + 0.5}, "short gait");
}

TEST(SetpointTimeline, GaitThenHoldBlendsTheVelocityToZero) {
  const model::Units units;
  const gait::Gait g = random_gait(5);
  const Eigen::VectorXd r0 = shape(0.2, 0.0, 0.0, -0.3);
  SetpointTimeline tl(r0, 0.0, units, 0.4);
  const double t1 = tl.append_gait(g, 0.0);
  const double t2 = tl.append_hold(2.0);
  EXPECT_DOUBLE_EQ(t2, t1 + 2.0);
  EXPECT_FALSE(tl.gait_active(t1 + 0.1));
  const Eigen::VectorXd u_end = g.velocity(g.basis.period());
  ASSERT_GT(max_abs(u_end), 0.1);
  const double tau_b = 0.4;
  const Eigen::VectorXd peak = tl.sample(t1 + tau_b / 3.0).position - r0;
  EXPECT_LE(max_abs(peak - 4.0 / 27.0 * tau_b * u_end), 1e-12);
  const JointSetpoint settled = tl.sample(t1 + tau_b);
  EXPECT_LE(max_abs(settled.position - r0), 1e-12);
  EXPECT_LE(max_abs(settled.velocity), 1e-12);
  expect_continuous(tl, t1, "gait -> hold");
  expect_continuous(tl, t2, "hold -> end");
  expect_velocity_is_derivative(tl, t1 - 1.0, t2 + 1.0, {t1, t1 + tau_b}, "gait -> hold");
}

TEST(SetpointTimeline, MoveReachesItsTargetWithZeroVelocityAndHoldsIt) {
  const model::Units units;
  const Eigen::VectorXd r0 = shape(0.5, -0.5, 0.2, 0.0);
  const Eigen::VectorXd target = shape(-0.3, 0.4, 0.2, 1.0);
  SetpointTimeline tl(r0, 0.0, units);
  const double d = 1.7;
  const double t1 = tl.append_move(target, d, 0.5);
  EXPECT_DOUBLE_EQ(t1, 2.2);
  EXPECT_DOUBLE_EQ(tl.end_time(), t1);
  EXPECT_LE(max_abs(tl.end_shape() - target), 1e-15);
  // Raised cosine from rest (no blend): half way at the middle, peak velocity pi dr / (2 d).
  const JointSetpoint mid = tl.sample(0.5 + d / 2);
  EXPECT_LE(max_abs(mid.position - 0.5 * (r0 + target)), 1e-12);
  EXPECT_LE(max_abs(mid.velocity - kPi * (target - r0) / (2 * d)), 1e-12);
  for (double t : {t1, t1 + 1e-9, t1 + 0.3, t1 + 100.0}) {
    const JointSetpoint s = tl.sample(t);
    EXPECT_LE(max_abs(s.position - target), 1e-12) << "t = " << t;
    EXPECT_LE(max_abs(s.velocity), 1e-12) << "t = " << t;
  }
  expect_continuous(tl, 0.5, "hold -> move");
  expect_continuous(tl, t1, "move -> end");
  expect_velocity_is_derivative(tl, 0.0, t1 + 1.0, {0.5, t1}, "move");
}

TEST(SetpointTimeline, MoveAfterAGaitIsContinuousAndStillReachesItsTarget) {
  const model::Units units{1.0, 0.8, 1.0};
  const gait::Gait g = random_gait(6);
  const Eigen::VectorXd r0 = shape(0.3, 0.3, -0.3, -0.3);
  const Eigen::VectorXd straight = Eigen::VectorXd::Zero(4);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(g, 0.0);
  const double t2 = tl.append_move(straight, 1.2);
  const JointSetpoint end = tl.sample(t2);
  EXPECT_LE(max_abs(end.position - straight), 1e-12);
  EXPECT_LE(max_abs(end.velocity), 1e-12);
  EXPECT_LE(max_abs(tl.sample(t2 + 5.0).position - straight), 1e-12);
  expect_continuous(tl, t1, "gait -> move");
  expect_continuous(tl, t2, "move -> end");
  expect_velocity_is_derivative(tl, t1 - 0.5, t2 + 0.5, {t1, t1 + 0.5, t2}, "gait -> move");
}

TEST(SetpointTimeline, PastTheEndTheFinalShapeIsHeld) {
  const model::Units units;
  const gait::Gait g = random_gait(7);
  const Eigen::VectorXd r0 = shape(0.0, 0.4, 0.4, 0.0);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(g, 0.0);
  const Eigen::VectorXd u_end = g.velocity(g.basis.period());
  EXPECT_LE(max_abs(tl.end_shape() - r0), 1e-12);
  // The end velocity blends to zero over blend_time like a hold appended at the end would.
  const Eigen::VectorXd peak = tl.sample(t1 + 0.5 / 3.0).position - r0;
  EXPECT_LE(max_abs(peak - 4.0 / 27.0 * 0.5 * u_end), 1e-12);
  for (double t : {t1 + 0.5, t1 + 3.0, t1 + 1e6}) {
    const JointSetpoint s = tl.sample(t);
    EXPECT_LE(max_abs(s.position - r0), 1e-12) << "t = " << t;
    EXPECT_LE(max_abs(s.velocity), 1e-12) << "t = " << t;
    EXPECT_FALSE(tl.gait_active(t));
  }
  expect_continuous(tl, t1, "gait -> past the end");
  expect_velocity_is_derivative(tl, t1 - 0.5, t1 + 1.0, {t1, t1 + 0.5}, "past the end");
}

TEST(SetpointTimeline, GapsAreFilledWithHoldsAndDoNotChangeThePast) {
  const model::Units units;
  const gait::Gait a = random_gait(8), b = random_gait(9);
  const Eigen::VectorXd r0 = shape(0.1, 0.1, 0.1, 0.1);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(a, 0.0);
  // Before anything follows, sample the stretch past the end (the final shape held).
  std::vector<JointSetpoint> before;
  for (double t = t1; t < t1 + 0.3; t += 0.01) before.push_back(tl.sample(t));
  const double gap = 0.3;
  const double t2 = tl.append_gait(b, t1 + gap);  // a gap shorter than the blend
  const double t3 = tl.append_move(shape(0, 0, 0, 0), 0.9, t2 + 1.0);  // a longer gap
  EXPECT_NEAR(t3, t2 + 1.9, 1e-12);
  EXPECT_FALSE(tl.gait_active(t1 + 0.1));
  EXPECT_DOUBLE_EQ(tl.segment_start(t1 + 0.1), t1) << "the gap is a segment of its own";
  int i = 0;
  for (double t = t1; t < t1 + 0.3 && t < t1 + gap; t += 0.01, ++i) {
    const JointSetpoint s = tl.sample(t);
    EXPECT_LE(max_abs(s.position - before[i].position), 1e-12) << "t = " << t;
    EXPECT_LE(max_abs(s.velocity - before[i].velocity), 1e-12) << "t = " << t;
  }
  for (double t : {0.0, t1, t1 + gap, t2, t2 + 1.0, t3})
    expect_continuous(tl, t, "gaps at " + std::to_string(t));
  expect_velocity_is_derivative(tl, t1 - 0.2, t3 + 0.5,
                                {t1, t1 + gap, t1 + gap + 0.5, t2, t2 + 0.5, t2 + 1.0, t3}, "gaps");
  EXPECT_LE(max_abs(tl.sample(t3 + 2.0).position), 1e-12);
}

TEST(SetpointTimeline, HoldAtMidGaitKeepsThePastAndSettlesWhereItWas) {
  const model::Units units{1.0, 1.3, 1.0};
  const gait::Gait a = random_gait(10), b = random_gait(11);
  const Eigen::VectorXd r0 = shape(-0.2, 0.2, -0.2, 0.2);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(a, 0.0);
  tl.append_gait(b);
  const double th = t1 + 2.345;  // inside b
  std::vector<JointSetpoint> before;
  for (double t = 0.0; t <= th; t += 0.05) before.push_back(tl.sample(t));
  const JointSetpoint at = tl.sample(th);
  tl.hold_at(th);
  EXPECT_EQ(tl.end_time(), kInf);
  EXPECT_FALSE(tl.gait_active(th + 1e-6));
  int i = 0;
  for (double t = 0.0; t <= th; t += 0.05, ++i)
    EXPECT_LE(max_abs(tl.sample(t).position - before[i].position), 1e-12) << "t = " << t;
  expect_continuous(tl, th, "hold_at mid-gait");
  const JointSetpoint settled = tl.sample(th + 0.5);
  EXPECT_LE(max_abs(settled.position - at.position), 1e-12);
  EXPECT_LE(max_abs(settled.velocity), 1e-12);
  EXPECT_LE(max_abs(tl.end_shape() - at.position), 1e-12);
  expect_velocity_is_derivative(tl, th - 0.5, th + 1.0, {th, th + 0.5}, "hold_at");
}

TEST(SetpointTimeline, HoldAtPastTheEndKeepsTheSetpoint) {
  // The last gait has ended and its end velocity is still blending out (sample()'s
  // past-the-end law) when a stop or fault calls hold_at: nothing may jump.
  const model::Units units;
  const gait::Gait g = random_gait(12);
  const Eigen::VectorXd r0 = shape(0.3, 0.0, -0.3, 0.1);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  const double t1 = tl.append_gait(g, 0.0);
  for (double th : {t1 + 0.1, t1 + 0.3}) {
    SetpointTimeline copy = tl;
    const JointSetpoint at = copy.sample(th), just_before = copy.sample(th - 0.05);
    copy.hold_at(th);
    EXPECT_LE(max_abs(copy.sample(th - 0.05).position - just_before.position), 1e-12);
    EXPECT_LE(max_abs(copy.sample(th).position - at.position), 1e-12) << "th " << th;
    EXPECT_LE(max_abs(copy.sample(th).velocity - at.velocity), 1e-12) << "th " << th;
    expect_continuous(copy, th, "hold_at past the end");
    EXPECT_LE(max_abs(copy.sample(th + 5.0).velocity), 1e-12);
  }
}

TEST(SetpointTimeline, AppendingAfterAnOpenEndedHoldNeedsAStartAndIsContinuous) {
  const model::Units units;
  const gait::Gait a = random_gait(13), b = random_gait(14);
  const Eigen::VectorXd r0 = shape(0.0, 0.0, 0.5, 0.5);
  SetpointTimeline tl(r0, 0.0, units, 0.5);
  EXPECT_THROW(tl.append_gait(a), std::logic_error) << "the initial hold is open-ended";
  const double t1 = tl.append_gait(a, 1.0);
  const double th = t1 - 1.0;
  tl.hold_at(th);  // a pause mid-gait: open-ended hold
  EXPECT_THROW(tl.append_hold(1.0), std::logic_error);
  EXPECT_THROW(tl.append_gait(b, th - 0.5), std::logic_error) << "starts before the hold";
  const double resume = th + 0.2;  // inside the hold's blend: velocity not yet zero
  ASSERT_GT(max_abs(tl.sample(resume).velocity), 1e-3);
  const double t2 = tl.append_gait(b, resume);
  const double t3 = tl.append_hold(kInf);
  EXPECT_EQ(t3, kInf);
  for (double t : {1.0, th, resume, t2}) expect_continuous(tl, t, "resume at " + std::to_string(t));
  expect_velocity_is_derivative(tl, th - 0.5, t2 + 1.0, {th, resume, resume + 0.5, t2, t2 + 0.5},
                                "resume");
}

TEST(SetpointTimeline, PruneKeepsTheLastSecondExact) {
  const model::Units units;
  const gait::Gait g = random_gait(15);
  SetpointTimeline tl(Eigen::VectorXd::Zero(4), 0.0, units, 0.5);
  double t = 0.0;
  for (int k = 0; k < 4; ++k) t = tl.append_gait(g, k == 0 ? std::optional(0.0) : std::nullopt);
  const double now = 3.5 * 2.0 * kPi;
  std::vector<Eigen::VectorXd> before;
  for (double s = now - 1.0; s < t + 1.0; s += 0.1) before.push_back(tl.sample(s).position);
  tl.prune(now);
  int i = 0;
  for (double s = now - 1.0; s < t + 1.0; s += 0.1, ++i)
    EXPECT_LE(max_abs(tl.sample(s).position - before[i]), 1e-12) << "s = " << s;
  EXPECT_DOUBLE_EQ(tl.end_time(), t);
}

TEST(SetpointTimeline, BadSegmentsAreRejectedNamingTheValue) {
  SetpointTimeline tl(Eigen::VectorXd::Zero(4), 0.0, model::Units{});
  for (double d : {0.0, -1.0, std::nan(""), kInf}) {
    try {
      tl.append_move(Eigen::VectorXd::Ones(4), d, 1.0);
      ADD_FAILURE() << "duration " << d << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("duration"), std::string::npos) << e.what();
    }
  }
  tl.append_move(Eigen::VectorXd::Ones(4), 1.0, 1.0);
  try {
    tl.append_hold(1.0, 1.5);  // overlaps the move [1, 2)
    ADD_FAILURE() << "overlap accepted";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("1.500000"), std::string::npos) << e.what();
  }
}

// Peak velocity and acceleration of a sampled move [rad/s, rad/s^2].
struct Peaks {
  double velocity = 0.0, acceleration = 0.0;
};
Peaks sampled_peaks(const Eigen::VectorXd& from, const Eigen::VectorXd& to, double duration) {
  SetpointTimeline tl(from, 0.0, model::Units{});
  tl.append_move(to, duration, 0.0);
  Peaks p;
  const double h = duration * 1e-4;
  for (double t = h; t < duration - h; t += duration / 2000.0) {
    p.velocity = std::max(p.velocity, max_abs(tl.sample(t).velocity));
    p.acceleration = std::max(
        p.acceleration, max_abs(tl.sample(t + h).velocity - tl.sample(t - h).velocity) / (2 * h));
  }
  return p;
}

TEST(SetpointTimeline, MoveDurationKeepsThePeaksWithinTheLimits) {
  const Eigen::VectorXd from = shape(0.0, 0.5, -0.5, 1.0);
  struct Case {
    Eigen::VectorXd to;
    double v_max, a_max, fraction;
    const char* binding;
  };
  const std::vector<Case> cases = {
      {shape(1.2, -0.9, 0.4, -1.0), 2.5, 20.0, 0.5, "velocity"},  // |dr| = 2
      {shape(1.2, -0.9, 0.4, -1.0), 2.5, 0.8, 0.5, "acceleration"},
      {shape(0.0, 0.5, -0.5, 1.02), 2.5, 20.0, 0.5, "minimum"},   // |dr| = 0.02
      {shape(3.0, 0.5, -0.5, 1.0), 1.0, 20.0, 0.25, "velocity"},  // |dr| = 3
  };
  for (const Case& c : cases) {
    const double d = SetpointTimeline::move_duration(from, c.to, c.v_max, c.a_max, c.fraction);
    const Peaks p = sampled_peaks(from, c.to, d);
    EXPECT_LE(p.velocity, c.fraction * c.v_max * (1 + 1e-9)) << c.binding;
    EXPECT_LE(p.acceleration, c.a_max * (1 + 1e-6)) << c.binding;
    const double dr = max_abs(c.to - from);
    if (std::string(c.binding) == "velocity") {
      EXPECT_NEAR(p.velocity, c.fraction * c.v_max, 1e-4) << "not needlessly slow";
    } else if (std::string(c.binding) == "minimum") {
      EXPECT_DOUBLE_EQ(d, 0.3);
    } else {
      // The acceleration sets the duration (at velocity_fraction of its limit too): not
      // needlessly slow, and the velocity is below its share.
      EXPECT_GE(p.acceleration, 0.99 * c.fraction * c.a_max) << "dr " << dr;
      EXPECT_LT(p.velocity, 0.99 * c.fraction * c.v_max);
    }
  }
}

}  // namespace
}  // namespace anguilla::control
