#pragma once
/// \file
/// The Anguilla DDS topics: name suffixes, DDS type names and QoS, in one table.
///
/// Names: the robot's name (default "eel", kDefaultRobotName) is the topic namespace, so
/// several robots share one DDS domain. A robot topic with suffix "pose" is the DDS topic
/// "rt/<robot>/pose" (ROS 2's mapping of the ROS topic /<robot>/pose); a global topic (tf,
/// shared by every robot as ROS does) is "rt/tf". The table stores suffixes only; names are
/// composed by topic_name().
///
/// QoS follows ROS 2's profiles so that ROS 2 nodes match them without configuration:
///   - kSensorData (rmw_qos_profile_sensor_data): best effort, volatile, keep last 5;
///   - kCommand    (rmw_qos_profile_default):     reliable, volatile, keep last 10;
///   - kStatus     (a latched status):            reliable, transient local, keep last 1,
///                                                so a late subscriber gets the latest sample;
///   - kTransform  (tf2_ros::DynamicBroadcasterQoS, what TransformBroadcaster and
///                 TransformListener use on /tf): reliable, volatile, keep last 100.
/// A reader with kStatus QoS must also ask for transient local to receive the history.
///
///   const TopicSpec& spec = find_topic(kPoseTopic);
///   topic_name(spec, "eel2");                  // "rt/eel2/pose"
///   resolve_topic("/eel2/pose", "eel").robot;  // "eel2"

#include <span>
#include <string>
#include <string_view>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace anguilla::bus {

enum class QosKind { kSensorData, kCommand, kStatus, kTransform };

/// Which way a topic flows, seen from the eel (the process running the controller).
enum class Direction { kOut, kIn };

/// kRobot: in the robot's namespace, rt/<robot>/<suffix>; kGlobal: rt/<suffix> (rt/tf).
enum class Scope { kRobot, kGlobal };

struct TopicSpec {
  std::string_view suffix;     ///< e.g. "pose", "mission/status", "tf"
  std::string_view type_name;  ///< DDS type name, e.g. "geometry_msgs::msg::dds_::PoseStamped_"
  QosKind qos;
  Direction direction;
  Scope scope;
  std::string_view description;
};

/// The robot name when none is given: the only place it is written.
inline constexpr std::string_view kDefaultRobotName = "eel";

// Suffixes (find_topic keys).
inline constexpr std::string_view kPoseTopic = "pose";
inline constexpr std::string_view kJointStatesTopic = "joint_states";
inline constexpr std::string_view kBodyStateTopic = "state";
inline constexpr std::string_view kOdomTopic = "odom";
inline constexpr std::string_view kTfTopic = "tf";
inline constexpr std::string_view kMissionStatusTopic = "mission/status";
inline constexpr std::string_view kCmdVelTopic = "cmd_vel";
inline constexpr std::string_view kPoseFixTopic = "pose_fix";
inline constexpr std::string_view kMissionCommandTopic = "mission/command";
inline constexpr std::string_view kSafetyTopic = "safety";

inline constexpr std::string_view kPoseStampedType = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr std::string_view kJointStateType = "sensor_msgs::msg::dds_::JointState_";
inline constexpr std::string_view kTwistType = "geometry_msgs::msg::dds_::Twist_";
inline constexpr std::string_view kOdometryType = "nav_msgs::msg::dds_::Odometry_";
inline constexpr std::string_view kTfMessageType = "tf2_msgs::msg::dds_::TFMessage_";
inline constexpr std::string_view kBodyStateType = "anguilla_msgs::msg::dds_::BodyState_";
inline constexpr std::string_view kMissionStatusType = "anguilla_msgs::msg::dds_::MissionStatus_";
inline constexpr std::string_view kMissionCommandType = "anguilla_msgs::msg::dds_::MissionCommand_";
inline constexpr std::string_view kSafetyStatusType = "anguilla_msgs::msg::dds_::SafetyStatus_";

/// Throws std::invalid_argument naming `name` unless it matches [a-z][a-z0-9_]{0,31}
/// (a ROS 2 namespace token, lower case, so that topic and frame names stay portable).
void validate_robot_name(std::string_view name);

/// The DDS topic name of `spec` for robot `robot`: "rt/<robot>/<suffix>", or
/// "rt/<suffix>" for a global topic. Throws like validate_robot_name for a robot topic.
std::string topic_name(const TopicSpec& spec, std::string_view robot);

/// Every Anguilla topic, outbound first.
std::span<const TopicSpec> all_topics();

/// The spec with suffix `suffix` ("pose", "mission/status", "tf"). Throws
/// std::invalid_argument naming it and the known suffixes.
const TopicSpec& find_topic(std::string_view suffix);

/// A topic argument of the tools, resolved.
struct ResolvedTopic {
  const TopicSpec* spec = nullptr;
  std::string robot;         ///< the robot whose namespace it is in; "" for a global topic
  bool robot_named = false;  ///< the argument itself named the robot ("eel2/pose")
  std::string name;          ///< the DDS topic name, e.g. "rt/eel2/pose"
};

/// Resolves what a user types as a topic, for robot `robot` when it names none:
///   "pose", "mission/status"           a suffix: robot `robot` (relative, as in ROS)
///   "eel2/pose", "eel2/mission/status" robot eel2 (a relative name that is no suffix)
///   "/eel2/pose", "rt/eel2/pose"       absolute: the first component is the robot
///   "tf", "/tf", "rt/tf"               the global tf topic
/// A relative name is a suffix first: "mission/status" is robot `robot`'s status even if a
/// robot is called "mission" (write "/mission/mission/status" for that one). Throws
/// std::invalid_argument naming the argument (and the known topics, or the bad robot name).
ResolvedTopic resolve_topic(std::string_view argument, std::string_view robot);

eprosima::fastdds::dds::DataWriterQos writer_qos(QosKind kind);
eprosima::fastdds::dds::DataReaderQos reader_qos(QosKind kind);

std::string_view to_string(QosKind kind);

}  // namespace anguilla::bus
