#include "runtime/bus/topics.h"

#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idl/anguilla_msgsPubSubTypes.h"
#include "idl/geometry_msgsPubSubTypes.h"
#include "idl/nav_msgsPubSubTypes.h"
#include "idl/sensor_msgsPubSubTypes.h"
#include "idl/tf2_msgsPubSubTypes.h"

namespace anguilla::bus {
namespace {
namespace dds = eprosima::fastdds::dds;

// The message of the std::invalid_argument that `f` throws ("" if it throws nothing).
template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(Topics, NamesFollowRos2ConventionsInTheRobotsNamespace) {
  std::set<std::string> names;
  for (const TopicSpec& spec : all_topics()) {
    const std::string name = topic_name(spec, "eel");
    if (spec.scope == Scope::kRobot) {
      EXPECT_EQ(name, "rt/eel/" + std::string(spec.suffix));
      EXPECT_EQ(topic_name(spec, "robot_2"), "rt/robot_2/" + std::string(spec.suffix));
    } else {
      EXPECT_EQ(name, "rt/" + std::string(spec.suffix));
      EXPECT_EQ(topic_name(spec, "robot_2"), name) << "a global topic has no namespace";
    }
    EXPECT_NE(spec.type_name.find("::msg::dds_::"), std::string_view::npos) << spec.type_name;
    EXPECT_TRUE(spec.type_name.ends_with("_")) << spec.type_name;
    EXPECT_TRUE(names.insert(name).second) << "duplicate " << name;
  }
  EXPECT_EQ(names, (std::set<std::string>{"rt/eel/pose", "rt/eel/joint_states", "rt/eel/state",
                                          "rt/eel/odom", "rt/tf", "rt/eel/mission/status",
                                          "rt/eel/cmd_vel", "rt/eel/pose_fix", "rt/eel/safety",
                                          "rt/eel/mission/command"}));
  EXPECT_EQ(find_topic(kTfTopic).scope, Scope::kGlobal);
  EXPECT_EQ(topic_name(find_topic(kMissionStatusTopic), "eel2"), "rt/eel2/mission/status");
}

TEST(Topics, GeneratedTypesCarryRos2DdsTypeNames) {
  EXPECT_EQ(geometry_msgs::msg::dds_::PoseStamped_PubSubType().getName(), kPoseStampedType);
  EXPECT_EQ(geometry_msgs::msg::dds_::Twist_PubSubType().getName(), kTwistType);
  EXPECT_EQ(sensor_msgs::msg::dds_::JointState_PubSubType().getName(), kJointStateType);
  EXPECT_EQ(nav_msgs::msg::dds_::Odometry_PubSubType().getName(), kOdometryType);
  EXPECT_EQ(tf2_msgs::msg::dds_::TFMessage_PubSubType().getName(), kTfMessageType);
  EXPECT_EQ(anguilla_msgs::msg::dds_::BodyState_PubSubType().getName(), kBodyStateType);
  EXPECT_EQ(anguilla_msgs::msg::dds_::MissionStatus_PubSubType().getName(), kMissionStatusType);
  EXPECT_EQ(anguilla_msgs::msg::dds_::MissionCommand_PubSubType().getName(), kMissionCommandType);
  EXPECT_EQ(find_topic(kOdomTopic).type_name, kOdometryType);
  EXPECT_EQ(find_topic(kTfTopic).type_name, kTfMessageType);
}

TEST(Topics, RobotNamesAreLowerCaseRosTokensOfAtMost32Characters) {
  for (const char* good : {"eel", "a", "eel2", "reel_ii", "a234567890123456789012345678901_"}) {
    EXPECT_NO_THROW(validate_robot_name(good)) << good;
  }
  for (const char* bad : {"", "Eel", "2eel", "_eel", "eel-2", "eel/x", "eel 2", "\xc3\xa9",
                          "a234567890123456789012345678901_x"}) {
    const std::string error = error_of([&] { validate_robot_name(bad); });
    EXPECT_NE(error.find("robot name '" + std::string(bad) + "' is not valid"), std::string::npos)
        << "'" << bad << "': " << error;
  }
  EXPECT_NE(error_of([] { topic_name(find_topic(kPoseTopic), "Eel"); }).find("'Eel'"),
            std::string::npos);
}

TEST(Topics, FindTakesSuffixesAndNamesTheUnknownOne) {
  EXPECT_EQ(find_topic("pose").suffix, kPoseTopic);
  EXPECT_EQ(find_topic("mission/status").suffix, kMissionStatusTopic);
  EXPECT_EQ(find_topic(kBodyStateTopic).type_name, kBodyStateType);
  const std::string error = error_of([] { find_topic("posse"); });
  EXPECT_NE(error.find("unknown topic 'posse'"), std::string::npos) << error;
  EXPECT_NE(error.find(" pose "), std::string::npos) << error;
  EXPECT_NE(error.find("rt/eel/pose"), std::string::npos) << error;  // the pattern, by example
}

TEST(Topics, ResolvesWhatUsersTypeRelativeToTheGivenRobot) {
  struct Case {
    const char* argument;
    const char* robot;  // the --name in effect
    const char* name;   // resolved DDS name
    const char* resolved_robot;
    bool named;
  };
  const Case cases[] = {
      {"pose", "eel", "rt/eel/pose", "eel", false},
      {"pose", "eel2", "rt/eel2/pose", "eel2", false},
      {"mission/status", "eel2", "rt/eel2/mission/status", "eel2", false},
      {"eel/pose", "eel2", "rt/eel/pose", "eel", true},
      {"robot2/mission/command", "eel", "rt/robot2/mission/command", "robot2", true},
      {"rt/eel/pose", "eel2", "rt/eel/pose", "eel", true},
      {"/robot2/pose", "eel", "rt/robot2/pose", "robot2", true},
      {"/eel/mission/status", "eel2", "rt/eel/mission/status", "eel", true},
      // A relative name is a suffix first, even when a robot could be called "mission".
      {"mission/command", "eel2", "rt/eel2/mission/command", "eel2", false},
      {"/mission/mission/command", "eel", "rt/mission/mission/command", "mission", true},
      {"tf", "eel2", "rt/tf", "", false},
      {"/tf", "eel", "rt/tf", "", false},
      {"rt/tf", "eel", "rt/tf", "", false},
  };
  for (const Case& c : cases) {
    const ResolvedTopic r = resolve_topic(c.argument, c.robot);
    EXPECT_EQ(r.name, c.name) << c.argument;
    EXPECT_EQ(r.robot, c.resolved_robot) << c.argument;
    EXPECT_EQ(r.robot_named, c.named) << c.argument;
    EXPECT_EQ(topic_name(*r.spec, r.robot.empty() ? "x" : r.robot), c.name) << c.argument;
  }
}

TEST(Topics, ResolveRefusesUnknownTopicsAndBadRobotsNamingThem) {
  for (const char* unknown :
       {"eel/posse", "/pose", "rt/eel", "", "eel2/tf", "/eel/status", "eel/eel/pose"}) {
    const std::string error = error_of([&] { resolve_topic(unknown, "eel"); });
    EXPECT_NE(error.find("unknown topic '" + std::string(unknown) + "'"), std::string::npos)
        << "'" << unknown << "': " << error;
  }
  const std::string error = error_of([] { resolve_topic("rt/Eel/pose", "eel"); });
  EXPECT_NE(error.find("topic 'rt/Eel/pose': robot name 'Eel' is not valid"), std::string::npos)
      << error;
  EXPECT_NE(error_of([] { resolve_topic("pose", "eel-2"); }).find("'eel-2'"), std::string::npos);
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
  // Odometry is sensor data like the state (robot_localization subscribes with
  // SensorDataQoS); tf is tf2_ros's DynamicBroadcasterQoS: reliable, volatile, keep last 100.
  EXPECT_EQ(find_topic(kOdomTopic).qos, QosKind::kSensorData);
  EXPECT_EQ(find_topic(kTfTopic).qos, QosKind::kTransform);
  const auto tf = writer_qos(QosKind::kTransform);
  const auto tf_reader = reader_qos(QosKind::kTransform);
  for (const auto& [reliability, durability, kind, depth] :
       {std::tuple{tf.reliability().kind, tf.durability().kind, tf.history().kind,
                   tf.history().depth},
        std::tuple{tf_reader.reliability().kind, tf_reader.durability().kind,
                   tf_reader.history().kind, tf_reader.history().depth}}) {
    EXPECT_EQ(reliability, dds::RELIABLE_RELIABILITY_QOS);
    EXPECT_EQ(durability, dds::VOLATILE_DURABILITY_QOS);
    EXPECT_EQ(kind, dds::KEEP_LAST_HISTORY_QOS);
    EXPECT_EQ(depth, 100);
  }
  // What the tools print (and docs/dds.md's topic table says) for each kind.
  EXPECT_EQ(to_string(QosKind::kSensorData), "best effort, volatile, keep last 5");
  EXPECT_EQ(to_string(QosKind::kCommand), "reliable, volatile, keep last 10");
  EXPECT_EQ(to_string(QosKind::kStatus), "reliable, transient local, keep last 1");
  EXPECT_EQ(to_string(QosKind::kTransform), "reliable, volatile, keep last 100");
}

// ROS 2 Humble's rmw_fastrtps speaks XCDR1 only; the default would leave it to Fast DDS.
TEST(Topics, EveryWriterAndReaderUsesXcdr1Only) {
  const std::vector<dds::DataRepresentationId_t> xcdr1{dds::XCDR_DATA_REPRESENTATION};
  for (const TopicSpec& spec : all_topics()) {
    EXPECT_EQ(writer_qos(spec.qos).representation().m_value, xcdr1) << spec.suffix;
    EXPECT_EQ(reader_qos(spec.qos).type_consistency().representation.m_value, xcdr1) << spec.suffix;
  }
}

}  // namespace
}  // namespace anguilla::bus
