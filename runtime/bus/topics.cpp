#include "runtime/bus/topics.h"

#include <array>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;

namespace {

constexpr std::array kTopics{
    TopicSpec{kPoseTopic, kPoseStampedType, QosKind::kSensorData, Direction::kOut, Scope::kRobot,
              "pose of the middle link in the world frame"},
    TopicSpec{kJointStatesTopic, kJointStateType, QosKind::kSensorData, Direction::kOut,
              Scope::kRobot, "joint angles phi1, phi2, phi4, phi5 and their rates"},
    TopicSpec{kBodyStateTopic, kBodyStateType, QosKind::kSensorData, Direction::kOut, Scope::kRobot,
              "reduced state: pose, body momentum, shape, shape velocity, covariance"},
    TopicSpec{kOdomTopic, kOdometryType, QosKind::kSensorData, Direction::kOut, Scope::kRobot,
              "odometry (REP 105): pose of base_link in odom, twist in base_link, covariances"},
    TopicSpec{kTfTopic, kTfMessageType, QosKind::kTransform, Direction::kOut, Scope::kGlobal,
              "transform odom -> base_link, for tf2 (shared by every robot)"},
    TopicSpec{kMissionStatusTopic, kMissionStatusType, QosKind::kStatus, Direction::kOut,
              Scope::kRobot, "mission executor status, published on change (latched)"},
    TopicSpec{kSafetyTopic, kSafetyStatusType, QosKind::kStatus, Direction::kOut, Scope::kRobot,
              "safety supervisor: OK / DEGRADED / STOPPED and why, on change (latched)"},
    TopicSpec{kCmdVelTopic, kTwistType, QosKind::kCommand, Direction::kIn, Scope::kRobot,
              "teleop body velocity command"},
    TopicSpec{kPoseFixTopic, kPoseStampedType, QosKind::kSensorData, Direction::kIn, Scope::kRobot,
              "external pose fix (tracker, camera) of the middle link"},
    TopicSpec{kMissionCommandTopic, kMissionCommandType, QosKind::kCommand, Direction::kIn,
              Scope::kRobot, "mission command: pause, resume, abort, recover"},
};

std::string known_topics() {
  std::string out;
  for (const TopicSpec& spec : kTopics) {
    out += fmt::format(" {}", spec.suffix);
  }
  return out + fmt::format(" (robot topics are rt/<name>/<topic>, e.g. {}; tf is rt/tf)",
                           topic_name(find_topic(kPoseTopic), kDefaultRobotName));
}

const TopicSpec* find_suffix(std::string_view suffix, Scope scope) {
  for (const TopicSpec& spec : kTopics) {
    if (spec.suffix == suffix && spec.scope == scope) return &spec;
  }
  return nullptr;
}

// The QoS of each kind, and how to_string() names it: one row per kind, so the text cannot
// drift from the values. Depths are ROS 2's (rmw_qos_profile_sensor_data: 5,
// rmw_qos_profile_default: 10, tf2_ros: 100).
struct QosProfile {
  dds::ReliabilityQosPolicyKind reliability;
  dds::DurabilityQosPolicyKind durability;
  int depth;
  std::string_view text;
};

constexpr QosProfile profile(QosKind kind) {
  switch (kind) {
    case QosKind::kSensorData:
      return {dds::BEST_EFFORT_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 5,
              "best effort, volatile, keep last 5"};
    case QosKind::kCommand:
      return {dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 10,
              "reliable, volatile, keep last 10"};
    case QosKind::kStatus:
      return {dds::RELIABLE_RELIABILITY_QOS, dds::TRANSIENT_LOCAL_DURABILITY_QOS, 1,
              "reliable, transient local, keep last 1"};
    case QosKind::kTransform:
      // tf2_ros::DynamicBroadcasterQoS (and DynamicListenerQoS): rclcpp::QoS(100), i.e.
      // rmw_qos_profile_default with depth 100. A best-effort writer would not match the
      // reliable TransformListener of RViz and every tf2 user.
      return {dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 100,
              "reliable, volatile, keep last 100"};
  }
  return {dds::RELIABLE_RELIABILITY_QOS, dds::VOLATILE_DURABILITY_QOS, 1, "?"};
}

template <typename Qos>
void apply(Qos& qos, QosKind kind) {
  const QosProfile p = profile(kind);
  qos.history().kind = dds::KEEP_LAST_HISTORY_QOS;
  qos.history().depth = p.depth;
  qos.reliability().kind = p.reliability;
  qos.durability().kind = p.durability;
}

// XCDR1 (classic CDR) stated explicitly rather than left to Fast DDS's default: ROS 2
// Humble's rmw_fastrtps writes and reads XCDR1 and matches endpoints by type name alone.
// For that to keep working the types must stay final and type objects must not be generated
// (fastddsgen runs without -typeobject, idl/CMakeLists.txt): with type information Fast DDS
// would match by type assignability instead of by name.
void use_xcdr1(dds::DataRepresentationQosPolicy& representation) {
  representation.m_value.assign({dds::XCDR_DATA_REPRESENTATION});
}

}  // namespace

void validate_robot_name(std::string_view name) {
  const auto lower = [](char c) { return c >= 'a' && c <= 'z'; };
  const auto digit = [](char c) { return c >= '0' && c <= '9'; };
  bool ok = !name.empty() && name.size() <= 32 && lower(name.front());
  for (char c : name) ok = ok && (lower(c) || digit(c) || c == '_');
  if (!ok) {
    throw std::invalid_argument(fmt::format(
        "robot name '{}' is not valid: 1 to 32 characters, a lower-case letter first, then "
        "lower-case letters, digits or '_' (e.g. eel, eel2, reel_ii)",
        name));
  }
}

std::string topic_name(const TopicSpec& spec, std::string_view robot) {
  if (spec.scope == Scope::kGlobal) return fmt::format("rt/{}", spec.suffix);
  validate_robot_name(robot);
  return fmt::format("rt/{}/{}", robot, spec.suffix);
}

std::span<const TopicSpec> all_topics() { return kTopics; }

const TopicSpec& find_topic(std::string_view suffix) {
  for (const TopicSpec& spec : kTopics) {
    if (spec.suffix == suffix) return spec;
  }
  throw std::invalid_argument(
      fmt::format("unknown topic '{}'; known topics:{}", suffix, known_topics()));
}

ResolvedTopic resolve_topic(std::string_view argument, std::string_view robot) {
  std::string_view rest = argument;
  bool absolute = false;
  if (rest.starts_with("rt/")) {
    rest.remove_prefix(3);
    absolute = true;
  } else if (rest.starts_with("/")) {
    rest.remove_prefix(1);
    absolute = true;
  }
  const auto resolved = [](const TopicSpec* spec, std::string_view robot_name, bool named) {
    return ResolvedTopic{spec, std::string(robot_name), named, topic_name(*spec, robot_name)};
  };
  if (const TopicSpec* global = find_suffix(rest, Scope::kGlobal)) {
    return resolved(global, "", false);
  }
  if (!absolute) {
    if (const TopicSpec* spec = find_suffix(rest, Scope::kRobot)) {
      return resolved(spec, robot, false);
    }
  }
  // The first component names the robot, the rest is the suffix.
  const std::size_t slash = rest.find('/');
  const TopicSpec* spec = slash == std::string_view::npos
                              ? nullptr
                              : find_suffix(rest.substr(slash + 1), Scope::kRobot);
  if (spec == nullptr) {
    throw std::invalid_argument(
        fmt::format("unknown topic '{}'; known topics:{}", argument, known_topics()));
  }
  const std::string_view named_robot = rest.substr(0, slash);
  try {
    validate_robot_name(named_robot);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("topic '{}': {}", argument, e.what()));
  }
  return resolved(spec, named_robot, true);
}

dds::DataWriterQos writer_qos(QosKind kind) {
  dds::DataWriterQos qos = dds::DATAWRITER_QOS_DEFAULT;
  apply(qos, kind);
  // A reliable write may wait for history space; bound the wait (the publisher thread,
  // never the control loop, is the one that waits).
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 20'000'000);
  use_xcdr1(qos.representation());
  return qos;
}

dds::DataReaderQos reader_qos(QosKind kind) {
  dds::DataReaderQos qos = dds::DATAREADER_QOS_DEFAULT;
  apply(qos, kind);
  use_xcdr1(qos.type_consistency().representation);
  return qos;
}

std::string_view to_string(QosKind kind) { return profile(kind).text; }

}  // namespace anguilla::bus
