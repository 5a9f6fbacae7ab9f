#include "runtime/bus/conversions.h"

#include <cmath>

#include "runtime/bus/bus_time.h"

namespace anguilla::bus {

namespace {
std_msgs::msg::dds_::Header_ header(std::int64_t stamp_ns, const std::string& frame) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp(to_time_msg(stamp_ns));
  h.frame_id(frame);
  return h;
}
}  // namespace

geometry_msgs::msg::dds_::PoseStamped_ to_pose_msg(const EelStateSample& s,
                                                   const std::string& world_frame) {
  geometry_msgs::msg::dds_::PoseStamped_ msg;
  msg.header(header(s.stamp_ns, world_frame));
  msg.pose().position().x(s.x);
  msg.pose().position().y(s.y);
  msg.pose().position().z(0.0);
  msg.pose().orientation().x(0.0);
  msg.pose().orientation().y(0.0);
  msg.pose().orientation().z(std::sin(0.5 * s.theta));
  msg.pose().orientation().w(std::cos(0.5 * s.theta));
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

}  // namespace anguilla::bus
