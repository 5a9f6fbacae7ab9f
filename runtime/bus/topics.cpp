#include "runtime/bus/topics.h"

#include <array>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

namespace anguilla::bus {
namespace dds = eprosima::fastdds::dds;

namespace {

constexpr std::array kTopics{
    TopicSpec{kPoseTopic, kPoseStampedType, QosKind::kSensorData, Direction::kOut,
              "pose of the middle link in the world frame"},
    TopicSpec{kJointStatesTopic, kJointStateType, QosKind::kSensorData, Direction::kOut,
              "joint angles phi1, phi2, phi4, phi5 and their rates"},
    TopicSpec{kBodyStateTopic, kBodyStateType, QosKind::kSensorData, Direction::kOut,
              "reduced state: pose, body momentum, shape, shape velocity, covariance"},
    TopicSpec{kMissionStatusTopic, kMissionStatusType, QosKind::kStatus, Direction::kOut,
              "mission executor status, published on change (latched)"},
    TopicSpec{kCmdVelTopic, kTwistType, QosKind::kCommand, Direction::kIn,
              "teleop body velocity command"},
    TopicSpec{kPoseFixTopic, kPoseStampedType, QosKind::kSensorData, Direction::kIn,
              "external pose fix (tracker, camera) of the middle link"},
    TopicSpec{kMissionCommandTopic, kMissionCommandType, QosKind::kCommand, Direction::kIn,
              "mission command: pause, resume, abort"},
};

// The QoS of each kind, and how to_string() names it: one row per kind, so the text cannot
// drift from the values. Depths are ROS 2's (rmw_qos_profile_sensor_data: 5,
// rmw_qos_profile_default: 10).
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

std::span<const TopicSpec> all_topics() { return kTopics; }

const TopicSpec& find_topic(std::string_view name) {
  // "rt/eel/pose", "/eel/pose" and "eel/pose" all name rt/eel/pose.
  std::string_view bare = name;
  if (bare.starts_with("rt/")) bare.remove_prefix(3);
  if (bare.starts_with("/")) bare.remove_prefix(1);
  for (const TopicSpec& spec : kTopics) {
    if (spec.name.substr(3) == bare) return spec;
  }
  std::string message = fmt::format("unknown topic '{}'; known topics:", name);
  for (const TopicSpec& spec : kTopics) message += fmt::format(" {}", spec.name);
  throw std::invalid_argument(message);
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
