// Odometry and tf from a state sample: frames, where each covariance entry goes in ROS's 6x6
// order (expected matrices written out by hand), the yaw quaternion (against the rotation it
// must perform), bad covariance sizes.
#include "runtime/bus/conversions.h"

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::bus {
namespace {

// A state with one joint (so its covariance is 7x7) and distinct covariance entries
// covariance[k] = k + 1, body_velocity_covariance[k] = 101 + k.
EelStateSample one_joint_state() {
  EelStateSample s;
  s.stamp_ns = 12'000'000'345;  // 12 s + 345 ns
  s.x = 1.25;
  s.y = -0.5;
  s.theta = 0.75;
  s.shape = {0.1};
  s.shape_velocity = {0.2};
  for (int k = 0; k < 49; ++k) s.covariance.push_back(k + 1);
  for (int k = 0; k < 9; ++k) s.body_velocity_covariance[k] = 101 + k;
  s.vx = 0.3;
  s.vy = -0.04;
  s.omega = 0.02;
  return s;
}

TEST(Conversions, OdometryPoseCovarianceIsTheXYThetaBlockInRosOrder) {
  const auto odom = to_odometry_msg(one_joint_state(), "odom", "base_link", 0.25);
  // Rows/columns x, y, z, roll, pitch, yaw. The 7x7 block rows x, y, theta (0, 1, 2) hold
  // entries 1 2 3 / 8 9 10 / 15 16 17; z, roll, pitch carry the planar variance 0.25.
  const std::array<double, 36> want = {
      1,  2,  0,    0,    0,    3,   //
      8,  9,  0,    0,    0,    10,  //
      0,  0,  0.25, 0,    0,    0,   //
      0,  0,  0,    0.25, 0,    0,   //
      0,  0,  0,    0,    0.25, 0,   //
      15, 16, 0,    0,    0,    17,  //
  };
  EXPECT_EQ(odom.pose().covariance(), want);
}

TEST(Conversions, OdometryTwistIsInTheBaseFrameWithItsCovarianceInRosOrder) {
  const auto odom = to_odometry_msg(one_joint_state(), "odom", "base_link", 0.25);
  const auto& twist = odom.twist().twist();
  EXPECT_EQ(twist.linear().x(), 0.3);
  EXPECT_EQ(twist.linear().y(), -0.04);
  EXPECT_EQ(twist.linear().z(), 0.0);
  EXPECT_EQ(twist.angular().x(), 0.0);
  EXPECT_EQ(twist.angular().y(), 0.0);
  EXPECT_EQ(twist.angular().z(), 0.02);
  // Rows vx, vy, vz, wx, wy, wz from the 3x3 of (vx, vy, omega) = 101..109.
  const std::array<double, 36> want = {
      101, 102, 0,    0,    0,    103,  //
      104, 105, 0,    0,    0,    106,  //
      0,   0,   0.25, 0,    0,    0,    //
      0,   0,   0,    0.25, 0,    0,    //
      0,   0,   0,    0,    0.25, 0,    //
      107, 108, 0,    0,    0,    109,  //
  };
  EXPECT_EQ(odom.twist().covariance(), want);
}

TEST(Conversions, OdometryAndTfCarryTheFramesPoseAndStamp) {
  const EelStateSample s = one_joint_state();
  const auto odom = to_odometry_msg(s, "eel2/odom", "eel2/base_link", 1e-6);
  EXPECT_EQ(odom.header().frame_id(), "eel2/odom");
  EXPECT_EQ(odom.child_frame_id(), "eel2/base_link");
  EXPECT_EQ(odom.header().stamp().sec(), 12);
  EXPECT_EQ(odom.header().stamp().nanosec(), 345u);
  EXPECT_EQ(odom.pose().pose().position().x(), 1.25);
  EXPECT_EQ(odom.pose().pose().position().y(), -0.5);
  EXPECT_EQ(odom.pose().pose().position().z(), 0.0);
  EXPECT_EQ(odom.pose().pose().orientation(), yaw_quaternion(0.75));

  const auto tf = to_tf_msg(s, "eel2/odom", "eel2/base_link");
  ASSERT_EQ(tf.transforms().size(), 1u);
  const auto& t = tf.transforms()[0];
  EXPECT_EQ(t.header(), odom.header());
  EXPECT_EQ(t.child_frame_id(), "eel2/base_link");
  EXPECT_EQ(t.transform().translation().x(), 1.25);
  EXPECT_EQ(t.transform().translation().y(), -0.5);
  EXPECT_EQ(t.transform().translation().z(), 0.0);
  EXPECT_EQ(t.transform().rotation(), odom.pose().pose().orientation());
}

// q v q* for v = (1, 0, 0) must be (cos yaw, sin yaw, 0), and |q| = 1.
TEST(Conversions, YawQuaternionRotatesTheXAxisByYawAboutZ) {
  for (double yaw :
       {0.0, 0.3, std::numbers::pi / 2, -2.0, std::numbers::pi, 3.0 * std::numbers::pi}) {
    const auto q = yaw_quaternion(yaw);
    EXPECT_EQ(q.x(), 0.0);
    EXPECT_EQ(q.y(), 0.0);
    EXPECT_NEAR(q.z() * q.z() + q.w() * q.w(), 1.0, 1e-15);
    // Rotation matrix column 0 of a unit quaternion (x = y = 0): (1 - 2 z^2, 2 z w, 0).
    EXPECT_NEAR(1.0 - 2.0 * q.z() * q.z(), std::cos(yaw), 1e-15) << yaw;
    EXPECT_NEAR(2.0 * q.z() * q.w(), std::sin(yaw), 1e-15) << yaw;
  }
  EXPECT_NEAR(yaw_quaternion(std::numbers::pi / 2).z(), std::sqrt(0.5), 3e-16);  // 2 ulp
  EXPECT_NEAR(yaw_quaternion(std::numbers::pi / 2).w(), std::sqrt(0.5), 3e-16);  // 2 ulp
}

TEST(Conversions, EmptyCovariancesLeaveThePlanarBlocksZero) {
  EelStateSample s = one_joint_state();
  s.covariance.clear();
  s.body_velocity_covariance = {};
  const auto odom = to_odometry_msg(s, "odom", "base_link", 1e-6);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      const double off_plane = (i == j && i >= 2 && i <= 4) ? 1e-6 : 0.0;
      EXPECT_EQ(odom.pose().covariance()[6 * i + j], off_plane) << i << "," << j;
      EXPECT_EQ(odom.twist().covariance()[6 * i + j], off_plane) << i << "," << j;
    }
  }
}

TEST(Conversions, OdometryRefusesACovarianceOfTheWrongSizeNamingIt) {
  EelStateSample s = one_joint_state();
  for (std::size_t size : {9u, 36u, 48u, 50u, 100u}) {
    s.covariance.assign(size, 0.0);
    try {
      to_odometry_msg(s, "odom", "base_link", 1e-6);
      FAIL() << size << " entries accepted";
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("has " + std::to_string(size) + " entries"), std::string::npos) << what;
      EXPECT_NE(what.find("(6 + 1)^2 = 49"), std::string::npos) << what;
    }
  }
}

}  // namespace
}  // namespace anguilla::bus
