#include "runtime/gait/primitive.h"

#include "runtime/gait/gait.h"

#include <cmath>

#include <gtest/gtest.h>

namespace anguilla::gait {
namespace {

const model::EelParameters kReel;

// Targets are taken in the body frame at the start: rotate the start and the target rotates.
TEST(Primitive, TargetsFollowTheStartHeading) {
  Eigen::VectorXd z0 = Eigen::VectorXd::Zero(10);
  z0 << 1.0, 2.0, 0.5, 0, 0, 0, 0, 0.5236, 0, 0.5236;
  PrimitiveRequest forward;
  forward.distance = 2.0;
  forward.z0 = z0;
  const auto f = make_primitive_problem(kReel, forward);
  EXPECT_NEAR(f.z_target[0], 1.0 - 2.0 * std::cos(0.5), 1e-14);  // towards the head (-x body)
  EXPECT_NEAR(f.z_target[1], 2.0 - 2.0 * std::sin(0.5), 1e-14);
  EXPECT_NEAR(f.z_target[2], 0.5, 1e-14);
  EXPECT_EQ(f.weights.segment<3>(3).norm(), 0.0);  // end momentum free
  PrimitiveRequest side = forward;
  side.primitive = Primitive::kParallel;
  const auto s = make_primitive_problem(kReel, side);
  EXPECT_NEAR(s.z_target[0], 1.0 - 2.0 * std::sin(0.5), 1e-14);
  EXPECT_NEAR(s.z_target[1], 2.0 + 2.0 * std::cos(0.5), 1e-14);
  PrimitiveRequest turn;
  turn.primitive = Primitive::kTurn;
  turn.angle = -0.3;
  turn.z0 = z0;
  EXPECT_NEAR(make_primitive_problem(kReel, turn).z_target[2], 0.2, 1e-14);
}

TEST(Primitive, PapersSettingTargetsTheWavesOwnEndState) {
  PrimitiveRequest request;
  request.target_from_wave = true;
  const auto p = make_primitive_problem(kReel, request);
  // The wave played by the generic simulation (not the solver's flow) ends there.
  const Eigen::VectorXd played = simulate_gait(kReel, p.wave.gait, p.z0);
  EXPECT_LT((p.z_target - played).norm(), 1e-12);
  EXPECT_EQ(p.weights, Eigen::VectorXd::Ones(10));
  EXPECT_LT(p.z_target[0], -1.0);
}

TEST(Primitive, RejectsMissingOrWrongTargets) {
  PrimitiveRequest r;
  EXPECT_THROW(make_primitive_problem(kReel, r), std::invalid_argument);  // no distance
  r.primitive = Primitive::kTurn;
  r.distance = 1.0;
  EXPECT_THROW(make_primitive_problem(kReel, r), std::invalid_argument);  // turn takes an angle
  r.primitive = Primitive::kForward;
  r.distance = std::nan("");
  EXPECT_THROW(make_primitive_problem(kReel, r), std::invalid_argument);
  r.distance = 1.0;
  r.periods = 0;
  EXPECT_THROW(make_primitive_problem(kReel, r), std::invalid_argument);
}

// Headings are compared modulo 2 pi, so a turn beyond pi would silently become a shorter one.
TEST(Primitive, RejectsTurnsBeyondPi) {
  PrimitiveRequest r;
  r.primitive = Primitive::kTurn;
  r.angle = 7.0;
  try {
    make_primitive_problem(kReel, r);
    FAIL() << "a 7 rad turn was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("angle = 7"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("split"), std::string::npos) << e.what();
  }
  r.angle = -3.1;
  EXPECT_NO_THROW(make_primitive_problem(kReel, r));
}

}  // namespace
}  // namespace anguilla::gait
