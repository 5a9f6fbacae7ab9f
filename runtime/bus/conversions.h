#pragma once
/// \file
/// Plain samples (runtime/bus/samples.h) to the DDS messages of the outbound topics.
///   rt/eel/pose:         PoseStamped_ of the middle link, position (x, y, 0), orientation the
///                        yaw theta about z: (0, 0, sin(theta/2), cos(theta/2));
///   rt/eel/joint_states: JointState_, name = joint_names, position = shape,
///                        velocity = shape_velocity, effort empty (not measured);
///   rt/eel/state:        BodyState_, every field copied as is;
///   rt/eel/mission/status: MissionStatus_.
/// header.frame_id is `world_frame` for the world-frame messages.

#include <cstdint>
#include <string>
#include <vector>

#include "idl/anguilla_msgs.h"
#include "idl/geometry_msgs.h"
#include "idl/sensor_msgs.h"
#include "runtime/bus/samples.h"

namespace anguilla::bus {

geometry_msgs::msg::dds_::PoseStamped_ to_pose_msg(const EelStateSample& s,
                                                   const std::string& world_frame);
sensor_msgs::msg::dds_::JointState_ to_joint_state_msg(const EelStateSample& s,
                                                       const std::vector<std::string>& joint_names);
anguilla_msgs::msg::dds_::BodyState_ to_body_state_msg(const EelStateSample& s,
                                                       std::uint64_t sequence_number,
                                                       const std::string& world_frame);
anguilla_msgs::msg::dds_::MissionStatus_ to_mission_status_msg(const MissionStatusSample& s,
                                                               std::int64_t stamp_ns);

}  // namespace anguilla::bus
