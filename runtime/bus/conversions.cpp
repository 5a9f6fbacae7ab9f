#include "runtime/bus/conversions.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include <fmt/format.h>

#include "runtime/bus/bus_time.h"

namespace anguilla::bus {

namespace {
std_msgs::msg::dds_::Header_ header(std::int64_t stamp_ns, const std::string& frame) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp(to_time_msg(stamp_ns));
  h.frame_id(frame);
  return h;
}

// ROS 6x6 index of the planar estimate's components x, y, yaw (or vx, vy, wz).
constexpr std::array<int, 3> kPlanarRows = {0, 1, 5};
// The components a planar estimate leaves out: z, roll, pitch (or vz, wx, wy).
constexpr std::array<int, 3> kOffPlaneRows = {2, 3, 4};

// Fills `out` (6x6 row-major) from the leading 3x3 block of the row-major `stride` x `stride`
// matrix at `planar` (null: zeros), and puts `off_plane_variance` on the off-plane diagonal.
void planar_covariance(const double* planar, int stride, double off_plane_variance,
                       std::array<double, 36>& out) {
  out.fill(0.0);
  if (planar != nullptr) {
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) out[6 * kPlanarRows[a] + kPlanarRows[b]] = planar[stride * a + b];
    }
  }
  for (int i : kOffPlaneRows) out[6 * i + i] = off_plane_variance;
}
}  // namespace

geometry_msgs::msg::dds_::Quaternion_ yaw_quaternion(double yaw) {
  geometry_msgs::msg::dds_::Quaternion_ q;
  q.x(0.0);
  q.y(0.0);
  q.z(std::sin(0.5 * yaw));
  q.w(std::cos(0.5 * yaw));
  return q;
}

geometry_msgs::msg::dds_::PoseStamped_ to_pose_msg(const EelStateSample& s,
                                                   const std::string& world_frame) {
  geometry_msgs::msg::dds_::PoseStamped_ msg;
  msg.header(header(s.stamp_ns, world_frame));
  msg.pose().position().x(s.x);
  msg.pose().position().y(s.y);
  msg.pose().position().z(0.0);
  msg.pose().orientation(yaw_quaternion(s.theta));
  return msg;
}

sensor_msgs::msg::dds_::JointState_ to_joint_state_msg(
    const EelStateSample& s, const std::vector<std::string>& joint_names) {
  sensor_msgs::msg::dds_::JointState_ msg;
  // Joint states are in the joints' own frames: frame_id empty, as robot drivers publish them.
  msg.header(header(s.stamp_ns, ""));
  msg.name(joint_names);
  msg.position(s.shape);
  msg.velocity(s.shape_velocity);
  return msg;
}

anguilla_msgs::msg::dds_::BodyState_ to_body_state_msg(const EelStateSample& s,
                                                       std::uint64_t sequence_number,
                                                       const std::string& world_frame) {
  anguilla_msgs::msg::dds_::BodyState_ msg;
  msg.header(header(s.stamp_ns, world_frame));
  msg.sequence_number(sequence_number);
  msg.x(s.x);
  msg.y(s.y);
  msg.theta(s.theta);
  msg.px(s.px);
  msg.py(s.py);
  msg.ptheta(s.ptheta);
  msg.shape(s.shape);
  msg.shape_velocity(s.shape_velocity);
  msg.covariance(s.covariance);
  return msg;
}

nav_msgs::msg::dds_::Odometry_ to_odometry_msg(const EelStateSample& s,
                                               const std::string& odom_frame,
                                               const std::string& base_frame,
                                               double planar_variance) {
  const std::size_t dim = 6 + s.shape.size();
  if (!s.covariance.empty() && s.covariance.size() != dim * dim) {
    throw std::invalid_argument(fmt::format(
        "EelStateSample.covariance has {} entries; expected 0 or (6 + {})^2 = {} for {} joints",
        s.covariance.size(), s.shape.size(), dim * dim, s.shape.size()));
  }
  nav_msgs::msg::dds_::Odometry_ msg;
  msg.header(header(s.stamp_ns, odom_frame));
  msg.child_frame_id(base_frame);
  auto& pose = msg.pose().pose();
  pose.position().x(s.x);
  pose.position().y(s.y);
  pose.position().z(0.0);
  pose.orientation(yaw_quaternion(s.theta));
  planar_covariance(s.covariance.empty() ? nullptr : s.covariance.data(), static_cast<int>(dim),
                    planar_variance, msg.pose().covariance());
  auto& twist = msg.twist().twist();
  twist.linear().x(s.vx);
  twist.linear().y(s.vy);
  twist.linear().z(0.0);
  twist.angular().x(0.0);
  twist.angular().y(0.0);
  twist.angular().z(s.omega);
  planar_covariance(s.body_velocity_covariance.data(), 3, planar_variance,
                    msg.twist().covariance());
  return msg;
}

tf2_msgs::msg::dds_::TFMessage_ to_tf_msg(const EelStateSample& s, const std::string& odom_frame,
                                          const std::string& base_frame) {
  geometry_msgs::msg::dds_::TransformStamped_ t;
  t.header(header(s.stamp_ns, odom_frame));
  t.child_frame_id(base_frame);
  t.transform().translation().x(s.x);
  t.transform().translation().y(s.y);
  t.transform().translation().z(0.0);
  t.transform().rotation(yaw_quaternion(s.theta));
  tf2_msgs::msg::dds_::TFMessage_ msg;
  msg.transforms().push_back(std::move(t));
  return msg;
}

anguilla_msgs::msg::dds_::MissionStatus_ to_mission_status_msg(const MissionStatusSample& s,
                                                               std::int64_t stamp_ns) {
  anguilla_msgs::msg::dds_::MissionStatus_ msg;
  msg.header(header(stamp_ns, ""));
  msg.mission(s.mission);
  msg.step(s.step);
  msg.primitive(s.primitive);
  msg.progress(s.progress);
  msg.state(static_cast<std::uint8_t>(s.state));
  msg.last_error(s.last_error);
  return msg;
}

anguilla_msgs::msg::dds_::SafetyStatus_ to_safety_status_msg(const SafetyStatusSample& s,
                                                             std::int64_t stamp_ns) {
  anguilla_msgs::msg::dds_::SafetyStatus_ msg;
  msg.header(header(stamp_ns, ""));
  msg.state(s.state);
  msg.reasons(s.reasons);
  msg.since(s.since);
  msg.stops(s.stops);
  msg.recoveries(s.recoveries);
  msg.recovering(s.recovering);
  return msg;
}

}  // namespace anguilla::bus
