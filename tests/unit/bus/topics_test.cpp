#include "runtime/bus/topics.h"

#include <set>
#include <string>

#include <gtest/gtest.h>

#include "idl/anguilla_msgsPubSubTypes.h"
#include "idl/geometry_msgsPubSubTypes.h"
#include "idl/sensor_msgsPubSubTypes.h"
#include "runtime/bus/participant.h"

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
}

TEST(Profiles, EmbeddedLocalhostProfileKeepsDdsOnLoopback) {
  const std::string_view xml = embedded_profiles_xml();
  EXPECT_NE(xml.find("profile_name=\"anguilla_localhost\""), std::string_view::npos);
  EXPECT_NE(xml.find("profile_name=\"anguilla_network\""), std::string_view::npos);
  EXPECT_NE(xml.find("<useBuiltinTransports>false</useBuiltinTransports>"), std::string_view::npos);
  EXPECT_NE(xml.find("<address>127.0.0.1</address>"), std::string_view::npos);
  EXPECT_EQ(xml.find("Multicast"), std::string_view::npos) << "no multicast locator by default";
}

}  // namespace
}  // namespace anguilla::bus
