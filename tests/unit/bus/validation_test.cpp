#include "runtime/bus/validation.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "runtime/bus/bus_time.h"

namespace anguilla::bus {
namespace {

constexpr std::int64_t kNow = 1'765'500'000'000'000'000;  // ns
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

geometry_msgs::msg::dds_::Twist_ twist(double vx, double vy, double wz) {
  geometry_msgs::msg::dds_::Twist_ t;
  t.linear().x(vx);
  t.linear().y(vy);
  t.angular().z(wz);
  return t;
}

geometry_msgs::msg::dds_::PoseStamped_ pose_fix(double x, double y, double yaw,
                                                std::int64_t stamp) {
  geometry_msgs::msg::dds_::PoseStamped_ p;
  p.header().stamp(to_time_msg(stamp));
  p.header().frame_id("world");
  p.pose().position().x(x);
  p.pose().position().y(y);
  p.pose().orientation().z(std::sin(yaw / 2));
  p.pose().orientation().w(std::cos(yaw / 2));
  return p;
}

template <typename T>
RejectReason reason(const Validated<T>& v) {
  EXPECT_TRUE(std::holds_alternative<Rejection>(v));
  return std::get<Rejection>(v).reason;
}

TEST(ValidateCmdVel, AcceptsPlanarCommandWithinLimits) {
  auto v = validate_cmd_vel(twist(0.5, -0.25, 1.0), kNow - 1'000'000, kNow, {});
  ASSERT_TRUE(std::holds_alternative<VelocityCommand>(v));
  const auto& c = std::get<VelocityCommand>(v);
  EXPECT_EQ(c.forward, 0.5);
  EXPECT_EQ(c.lateral, -0.25);
  EXPECT_EQ(c.yaw_rate, 1.0);
  EXPECT_EQ(c.stamp_ns, kNow - 1'000'000);
}

TEST(ValidateCmdVel, RejectsNaNAndInfinityNamingTheField) {
  auto v = validate_cmd_vel(twist(kNaN, 0, 0), kNow, kNow, {});
  EXPECT_EQ(reason(v), RejectReason::kNotFinite);
  EXPECT_EQ(std::get<Rejection>(v).detail, "linear.x = nan");
  EXPECT_EQ(reason(validate_cmd_vel(twist(0, 0, -kInf), kNow, kNow, {})), RejectReason::kNotFinite);
  // NaN is reported as such even when another field is also out of range.
  EXPECT_EQ(reason(validate_cmd_vel(twist(100, 0, kNaN), kNow, kNow, {})),
            RejectReason::kNotFinite);
}

TEST(ValidateCmdVel, RejectsOutOfRangeAndOffPlane) {
  ValidationLimits limits;
  auto v = validate_cmd_vel(twist(limits.max_linear_speed * 1.01, 0, 0), kNow, kNow, limits);
  EXPECT_EQ(reason(v), RejectReason::kOutOfRange);
  EXPECT_NE(std::get<Rejection>(v).detail.find("linear.x"), std::string::npos);
  EXPECT_EQ(reason(validate_cmd_vel(twist(0, 0, -limits.max_yaw_rate - 0.1), kNow, kNow, limits)),
            RejectReason::kOutOfRange);
  auto off_plane = twist(0, 0, 0);
  off_plane.angular().x(0.1);
  EXPECT_EQ(reason(validate_cmd_vel(off_plane, kNow, kNow, limits)), RejectReason::kOutOfRange);
  // On the limit is accepted.
  EXPECT_TRUE(std::holds_alternative<VelocityCommand>(
      validate_cmd_vel(twist(limits.max_linear_speed, 0, 0), kNow, kNow, limits)));
}

TEST(ValidateCmdVel, RejectsStaleAndFutureSourceTimestamps) {
  ValidationLimits limits;
  const auto age = static_cast<std::int64_t>(limits.max_cmd_vel_age_s * 1e9);
  EXPECT_EQ(reason(validate_cmd_vel(twist(0, 0, 0), kNow - age - 1, kNow, limits)),
            RejectReason::kStale);
  EXPECT_TRUE(std::holds_alternative<VelocityCommand>(
      validate_cmd_vel(twist(0, 0, 0), kNow - age, kNow, limits)));
  EXPECT_EQ(reason(validate_cmd_vel(twist(0, 0, 0), kNow + 1'000'000'000, kNow, limits)),
            RejectReason::kFromFuture);
  EXPECT_EQ(reason(validate_cmd_vel(twist(0, 0, 0), 0, kNow, limits)), RejectReason::kStale);
}

TEST(ValidatePoseFix, AcceptsAndConvertsYaw) {
  auto v = validate_pose_fix(pose_fix(1.5, -2.0, 2.5, kNow), kNow, {});
  ASSERT_TRUE(std::holds_alternative<PoseFix>(v));
  const auto& f = std::get<PoseFix>(v);
  EXPECT_EQ(f.x, 1.5);
  EXPECT_EQ(f.y, -2.0);
  EXPECT_NEAR(f.theta, 2.5, 1e-15);
  EXPECT_EQ(f.stamp_ns, kNow);
}

TEST(ValidatePoseFix, RejectsBadValuesFrameAndTime) {
  ValidationLimits limits;
  EXPECT_EQ(reason(validate_pose_fix(pose_fix(kNaN, 0, 0, kNow), kNow, limits)),
            RejectReason::kNotFinite);
  EXPECT_EQ(reason(validate_pose_fix(pose_fix(2 * limits.max_position, 0, 0, kNow), kNow, limits)),
            RejectReason::kOutOfRange);
  auto unnormalised = pose_fix(0, 0, 0, kNow);
  unnormalised.pose().orientation().w(1.1);
  EXPECT_EQ(reason(validate_pose_fix(unnormalised, kNow, limits)), RejectReason::kOutOfRange);
  auto tilted = pose_fix(0, 0, 0, kNow);
  tilted.pose().orientation().x(std::sin(0.3));
  tilted.pose().orientation().w(std::cos(0.3));
  EXPECT_EQ(reason(validate_pose_fix(tilted, kNow, limits)), RejectReason::kOutOfRange);
  auto other_frame = pose_fix(0, 0, 0, kNow);
  other_frame.header().frame_id("camera");
  auto v = validate_pose_fix(other_frame, kNow, limits);
  EXPECT_EQ(reason(v), RejectReason::kWrongFrame);
  EXPECT_NE(std::get<Rejection>(v).detail.find("camera"), std::string::npos);
  EXPECT_EQ(reason(validate_pose_fix(pose_fix(0, 0, 0, kNow - 2'000'000'000), kNow, limits)),
            RejectReason::kStale);
}

TEST(ValidateMissionCommand, AcceptsKnownCommandsAndRejectsOthers) {
  anguilla_msgs::msg::dds_::MissionCommand_ m;
  m.header().stamp(to_time_msg(kNow));
  m.reason("test");
  for (std::uint8_t code : {1, 2, 3, 4}) {
    m.command(code);
    auto v = validate_mission_command(m, kNow, {});
    ASSERT_TRUE(std::holds_alternative<MissionCommand>(v));
    EXPECT_EQ(static_cast<int>(std::get<MissionCommand>(v).kind), code);
    EXPECT_EQ(std::get<MissionCommand>(v).reason, "test");
  }
  for (std::uint8_t code : {0, 5, 255}) {
    m.command(code);
    auto v = validate_mission_command(m, kNow, {});
    EXPECT_EQ(reason(v), RejectReason::kUnknownCommand);
    EXPECT_NE(std::get<Rejection>(v).detail.find(std::to_string(code)), std::string::npos);
  }
  m.command(1);
  m.header().stamp(to_time_msg(kNow - 60'000'000'000));
  EXPECT_EQ(reason(validate_mission_command(m, kNow, {})), RejectReason::kStale);
}

// nanosec >= 1e9 is not a valid Time_: to_ns would add up to 4.29 s to the stamp, so a
// stamp 3 s old with nanosec = 3e9 would look fresh.
TEST(ValidatePoseFix, RejectsNanosecOfOneSecondOrMore) {
  auto fix = pose_fix(0, 0, 0, kNow);
  fix.header().stamp(to_time_msg(kNow - 3'000'000'000));
  fix.header().stamp().nanosec(fix.header().stamp().nanosec() + 3'000'000'000u);
  ASSERT_EQ(to_ns(fix.header().stamp()), kNow);  // fresh, if nanosec were taken at its word
  auto v = validate_pose_fix(fix, kNow, {});
  EXPECT_EQ(reason(v), RejectReason::kOutOfRange);
  EXPECT_NE(std::get<Rejection>(v).detail.find("header.stamp.nanosec"), std::string::npos);
  fix.header().stamp().nanosec(999'999'999);
  fix.header().stamp().sec(fix.header().stamp().sec() + 2);
  EXPECT_FALSE(std::holds_alternative<Rejection>(validate_pose_fix(fix, kNow, {})));
}

TEST(ValidateMissionCommand, RejectsNanosecOfOneSecondOrMore) {
  anguilla_msgs::msg::dds_::MissionCommand_ m;
  m.command(1);
  m.header().stamp(to_time_msg(kNow - 4'000'000'000));
  m.header().stamp().nanosec(m.header().stamp().nanosec() + 1'000'000'000u);
  auto v = validate_mission_command(m, kNow, {});
  EXPECT_EQ(reason(v), RejectReason::kOutOfRange);
  EXPECT_NE(std::get<Rejection>(v).detail.find("header.stamp.nanosec"), std::string::npos);
}

TEST(ValidatePoseFix, RejectsFixOlderThanTheLastAccepted) {
  const std::int64_t last = kNow - 10'000'000;
  auto older = validate_pose_fix(pose_fix(0, 0, 0, last - 1), kNow, {}, last);
  EXPECT_EQ(reason(older), RejectReason::kOutOfOrder);
  EXPECT_EQ(to_string(RejectReason::kOutOfOrder), "out_of_order");
  EXPECT_TRUE(
      std::holds_alternative<PoseFix>(validate_pose_fix(pose_fix(0, 0, 0, last), kNow, {}, last)));
  EXPECT_TRUE(
      std::holds_alternative<PoseFix>(validate_pose_fix(pose_fix(0, 0, 0, kNow), kNow, {}, last)));
}

TEST(Validate, RejectsStringsLongerThanTheLimit) {
  ValidationLimits limits;
  limits.world_frame = std::string(limits.max_string_bytes, 'w');
  auto fix = pose_fix(0, 0, 0, kNow);
  fix.header().frame_id(limits.world_frame);
  EXPECT_TRUE(std::holds_alternative<PoseFix>(validate_pose_fix(fix, kNow, limits)));
  fix.header().frame_id(limits.world_frame + "w");
  auto v = validate_pose_fix(fix, kNow, limits);
  EXPECT_EQ(reason(v), RejectReason::kOutOfRange);
  EXPECT_NE(std::get<Rejection>(v).detail.find("header.frame_id is 257 bytes"), std::string::npos);

  anguilla_msgs::msg::dds_::MissionCommand_ m;
  m.command(3);
  m.header().stamp(to_time_msg(kNow));
  m.reason(std::string(256, 'r'));
  EXPECT_TRUE(std::holds_alternative<MissionCommand>(validate_mission_command(m, kNow, {})));
  m.reason(std::string(257, 'r'));
  auto too_long = validate_mission_command(m, kNow, {});
  EXPECT_EQ(reason(too_long), RejectReason::kOutOfRange);
  EXPECT_NE(std::get<Rejection>(too_long).detail.find("reason is 257 bytes"), std::string::npos);
  m.reason("");
  m.header().frame_id(std::string(1000, 'f'));
  EXPECT_EQ(reason(validate_mission_command(m, kNow, {})), RejectReason::kOutOfRange);
}

TEST(BusTime, RoundTripsNegativeAndPositiveTimes) {
  for (std::int64_t ns :
       {std::int64_t{0}, std::int64_t{1}, std::int64_t{-1}, kNow, std::int64_t{-1'500'000'000}}) {
    const TimeMsg t = to_time_msg(ns);
    EXPECT_LT(t.nanosec(), 1'000'000'000u);
    EXPECT_EQ(to_ns(t), ns);
  }
}

}  // namespace
}  // namespace anguilla::bus
