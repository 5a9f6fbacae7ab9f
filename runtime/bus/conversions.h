#pragma once
/// \file
/// Plain samples (runtime/bus/samples.h) to the DDS messages of the outbound topics
/// (<name> is the robot's name, the topic namespace):
///   rt/<name>/pose:         PoseStamped_ of the middle link, position (x, y, 0), orientation
///                           the yaw theta about z: (0, 0, sin(theta/2), cos(theta/2));
///   rt/<name>/joint_states: JointState_, name = joint_names, position = shape,
///                           velocity = shape_velocity, effort empty (not measured);
///   rt/<name>/state:        BodyState_, every field copied as is;
///   rt/<name>/odom:         Odometry_ (below);
///   rt/tf:                  TFMessage_ with one TransformStamped_ odom_frame -> base_frame;
///   rt/<name>/mission/status: MissionStatus_.
/// header.frame_id is `world_frame` for the world-frame messages.
///
/// Odometry (REP 105: odom -> base_link, base_link = the middle link). The pose (x, y, theta)
/// is the pose of base_frame in odom_frame; the twist (vx, vy, omega) is base_frame's
/// velocity expressed in base_frame (nav_msgs/Odometry: "twist in child_frame_id").
/// Covariances are 6x6 row-major in ROS order (x, y, z, roll, pitch, yaw) for the pose and
/// (vx, vy, vz, wx, wy, wz) for the twist. The planar estimate fills rows/columns 0, 1, 5:
///   pose[6 i + j] = covariance[(6 + n) a + b] for (i, a), (j, b) in {(0,0), (1,1), (5,2)}
///   twist[6 i + j] = body_velocity_covariance[3 a + b] for the same pairs.
/// z, roll, pitch (and vz, wx, wy) are not estimated: the eel swims in the odom frame's x-y
/// plane, so they are 0 with variance `planar_variance` on the diagonal and no correlation,
/// as robot_localization's two_d_mode fuses them (1e-6). An empty sample covariance leaves
/// the (x, y, yaw) block zero (unknown).
///
///   auto odom = to_odometry_msg(sample, "odom", "base_link", 1e-6);
///   auto tf = to_tf_msg(sample, "eel2/odom", "eel2/base_link");

#include <cstdint>
#include <string>
#include <vector>

#include "idl/anguilla_msgs.h"
#include "idl/geometry_msgs.h"
#include "idl/nav_msgs.h"
#include "idl/sensor_msgs.h"
#include "idl/tf2_msgs.h"
#include "runtime/bus/samples.h"

namespace anguilla::bus {

/// The unit quaternion of a rotation by `yaw` rad about z: (0, 0, sin(yaw/2), cos(yaw/2)).
geometry_msgs::msg::dds_::Quaternion_ yaw_quaternion(double yaw);

geometry_msgs::msg::dds_::PoseStamped_ to_pose_msg(const EelStateSample& s,
                                                   const std::string& world_frame);
sensor_msgs::msg::dds_::JointState_ to_joint_state_msg(const EelStateSample& s,
                                                       const std::vector<std::string>& joint_names);
anguilla_msgs::msg::dds_::BodyState_ to_body_state_msg(const EelStateSample& s,
                                                       std::uint64_t sequence_number,
                                                       const std::string& world_frame);
/// Throws std::invalid_argument if s.covariance is neither empty nor (6 + n)^2 entries for
/// n = s.shape.size() (the message names the size).
nav_msgs::msg::dds_::Odometry_ to_odometry_msg(const EelStateSample& s,
                                               const std::string& odom_frame,
                                               const std::string& base_frame,
                                               double planar_variance);
tf2_msgs::msg::dds_::TFMessage_ to_tf_msg(const EelStateSample& s, const std::string& odom_frame,
                                          const std::string& base_frame);
anguilla_msgs::msg::dds_::SafetyStatus_ to_safety_status_msg(const SafetyStatusSample& s,
                                                             std::int64_t stamp_ns);
anguilla_msgs::msg::dds_::MissionStatus_ to_mission_status_msg(const MissionStatusSample& s,
                                                               std::int64_t stamp_ns);

}  // namespace anguilla::bus
