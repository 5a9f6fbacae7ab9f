#pragma once
/// \file
/// The Anguilla DDS topics: names, DDS type names and QoS, in one table.
///
/// Names follow ROS 2's mapping (a ROS topic /eel/pose is the DDS topic "rt/eel/pose"), and
/// QoS follows ROS 2's profiles so that ROS 2 nodes match them without configuration:
///   - kSensorData (rmw_qos_profile_sensor_data): best effort, volatile, keep last 5;
///   - kCommand    (rmw_qos_profile_default):     reliable, volatile, keep last 10;
///   - kStatus     (a latched status):            reliable, transient local, keep last 1,
///                                                so a late subscriber gets the latest sample.
/// A reader with kStatus QoS must also ask for transient local to receive the history.

#include <span>
#include <string_view>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace anguilla::bus {

enum class QosKind { kSensorData, kCommand, kStatus };

/// Which way a topic flows, seen from the eel (the process running the controller).
enum class Direction { kOut, kIn };

struct TopicSpec {
  std::string_view name;       ///< DDS topic name, e.g. "rt/eel/pose"
  std::string_view type_name;  ///< DDS type name, e.g. "geometry_msgs::msg::dds_::PoseStamped_"
  QosKind qos;
  Direction direction;
  std::string_view description;
};

inline constexpr std::string_view kPoseTopic = "rt/eel/pose";
inline constexpr std::string_view kJointStatesTopic = "rt/eel/joint_states";
inline constexpr std::string_view kBodyStateTopic = "rt/eel/state";
inline constexpr std::string_view kMissionStatusTopic = "rt/eel/mission/status";
inline constexpr std::string_view kCmdVelTopic = "rt/eel/cmd_vel";
inline constexpr std::string_view kPoseFixTopic = "rt/eel/pose_fix";
inline constexpr std::string_view kMissionCommandTopic = "rt/eel/mission/command";

inline constexpr std::string_view kPoseStampedType = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr std::string_view kJointStateType = "sensor_msgs::msg::dds_::JointState_";
inline constexpr std::string_view kTwistType = "geometry_msgs::msg::dds_::Twist_";
inline constexpr std::string_view kBodyStateType = "anguilla_msgs::msg::dds_::BodyState_";
inline constexpr std::string_view kMissionStatusType = "anguilla_msgs::msg::dds_::MissionStatus_";
inline constexpr std::string_view kMissionCommandType = "anguilla_msgs::msg::dds_::MissionCommand_";

/// Every Anguilla topic, outbound first.
std::span<const TopicSpec> all_topics();

/// The spec of `name` ("rt/eel/pose"; the "rt/" prefix may be omitted: "eel/pose",
/// "/eel/pose"). Throws std::invalid_argument naming the topic and the known ones.
const TopicSpec& find_topic(std::string_view name);

eprosima::fastdds::dds::DataWriterQos writer_qos(QosKind kind);
eprosima::fastdds::dds::DataReaderQos reader_qos(QosKind kind);

std::string_view to_string(QosKind kind);

}  // namespace anguilla::bus
