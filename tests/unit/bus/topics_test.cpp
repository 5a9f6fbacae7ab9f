#include "runtime/bus/topics.h"

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idl/anguilla_msgsPubSubTypes.h"
#include "idl/geometry_msgsPubSubTypes.h"
#include "idl/sensor_msgsPubSubTypes.h"

namespace anguilla::bus {
namespace {
namespace dds = eprosima::fastdds::dds;

TEST(Topics, NamesFollowRos2Conventions) {
  std::set<std::string_view> names;
  for (const TopicSpec& spec : all_topics()) {
    EXPECT_TRUE(spec.name.starts_with("rt/eel/")) << spec.name;
    EXPECT_NE(spec.type_name.find("::msg::dds_::"), std::string_view::npos) << spec.type_name;
    EXPECT_TRUE(spec.type_name.ends_with("_")) << spec.type_name;
    EXPECT_TRUE(names.insert(spec.name).second) << "duplicate " << spec.name;
  }
  EXPECT_EQ(names.size(), 7u);
}

TEST(Topics, GeneratedTypesCarryRos2DdsTypeNames) {
  EXPECT_EQ(geometry_msgs::msg::dds_::PoseStamped_PubSubType().getName(), kPoseStampedType);
  EXPECT_EQ(geometry_msgs::msg::dds_::Twist_PubSubType().getName(), kTwistType);
  EXPECT_EQ(sensor_msgs::msg::dds_::JointState_PubSubType().getName(), kJointStateType);
  EXPECT_EQ(anguilla_msgs::msg::dds_::BodyState_PubSubType().getName(), kBodyStateType);
  EXPECT_EQ(anguilla_msgs::msg::dds_::MissionStatus_PubSubType().getName(), kMissionStatusType);
  EXPECT_EQ(anguilla_msgs::msg::dds_::MissionCommand_PubSubType().getName(), kMissionCommandType);
}

TEST(Topics, FindAcceptsRos2StyleNamesAndNamesTheUnknownOne) {
  EXPECT_EQ(find_topic("rt/eel/pose").name, kPoseTopic);
  EXPECT_EQ(find_topic("/eel/pose").name, kPoseTopic);
  EXPECT_EQ(find_topic("eel/mission/status").name, kMissionStatusTopic);
  try {
    find_topic("eel/posse");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("eel/posse"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("rt/eel/pose"), std::string::npos);
  }
}

TEST(Topics, QosMatchesRos2Profiles) {
  const auto sensor = writer_qos(find_topic(kBodyStateTopic).qos);
  EXPECT_EQ(sensor.reliability().kind, dds::BEST_EFFORT_RELIABILITY_QOS);
  EXPECT_EQ(sensor.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(sensor.history().kind, dds::KEEP_LAST_HISTORY_QOS);
  const auto status = writer_qos(find_topic(kMissionStatusTopic).qos);
  EXPECT_EQ(status.reliability().kind, dds::RELIABLE_RELIABILITY_QOS);
  EXPECT_EQ(status.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(status.history().depth, 1);
  const auto status_reader = reader_qos(find_topic(kMissionStatusTopic).qos);
  EXPECT_EQ(status_reader.durability().kind, dds::TRANSIENT_LOCAL_DURABILITY_QOS);
  EXPECT_EQ(reader_qos(find_topic(kCmdVelTopic).qos).reliability().kind,
            dds::RELIABLE_RELIABILITY_QOS);
  // Depths of rmw_qos_profile_sensor_data (5) and rmw_qos_profile_default (10).
  EXPECT_EQ(sensor.history().depth, 5);
  const auto command = writer_qos(find_topic(kCmdVelTopic).qos);
  EXPECT_EQ(command.durability().kind, dds::VOLATILE_DURABILITY_QOS);
  EXPECT_EQ(command.history().depth, 10);
  EXPECT_EQ(reader_qos(find_topic(kMissionCommandTopic).qos).history().depth, 10);
  // What the tools print (and the README's topic table says) for each kind.
  EXPECT_EQ(to_string(QosKind::kSensorData), "best effort, volatile, keep last 5");
  EXPECT_EQ(to_string(QosKind::kCommand), "reliable, volatile, keep last 10");
  EXPECT_EQ(to_string(QosKind::kStatus), "reliable, transient local, keep last 1");
}

// ROS 2 Humble's rmw_fastrtps speaks XCDR1 only; the default would leave it to Fast DDS.
TEST(Topics, EveryWriterAndReaderUsesXcdr1Only) {
  const std::vector<dds::DataRepresentationId_t> xcdr1{dds::XCDR_DATA_REPRESENTATION};
  for (const TopicSpec& spec : all_topics()) {
    EXPECT_EQ(writer_qos(spec.qos).representation().m_value, xcdr1) << spec.name;
    EXPECT_EQ(reader_qos(spec.qos).type_consistency().representation.m_value, xcdr1) << spec.name;
  }
}

}  // namespace
}  // namespace anguilla::bus
