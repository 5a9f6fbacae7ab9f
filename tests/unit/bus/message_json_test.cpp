#include "runtime/bus/message_json.h"

#include <array>
#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::bus {
namespace {
using json = nlohmann::ordered_json;

TEST(MessageJson, BodyStateRoundTripsExactly) {
  anguilla_msgs::msg::dds_::BodyState_ m;
  m.header().stamp().sec(-5);
  m.header().stamp().nanosec(7);
  m.header().frame_id("world");
  m.sequence_number(std::numeric_limits<std::uint64_t>::max());
  m.x(0.1 + 0.2);
  m.y(-0.0);
  m.theta(std::numeric_limits<double>::denorm_min());
  m.px(std::numeric_limits<double>::quiet_NaN());
  m.py(-std::numeric_limits<double>::infinity());
  m.shape({1.0 / 3.0, -1e-300});
  const json j = to_json(m);
  EXPECT_EQ(j["px"], "nan");
  EXPECT_EQ(j["py"], "-inf");
  anguilla_msgs::msg::dds_::BodyState_ back;
  from_json(json::parse(j.dump()), back);
  EXPECT_EQ(back.sequence_number(), m.sequence_number());
  EXPECT_EQ(back.x(), m.x());
  EXPECT_TRUE(std::signbit(back.y()));
  EXPECT_EQ(back.theta(), m.theta());
  EXPECT_TRUE(std::isnan(back.px()));
  EXPECT_EQ(back.py(), m.py());
  EXPECT_EQ(back.shape(), m.shape());
  EXPECT_EQ(back.header().stamp().sec(), -5);
  EXPECT_EQ(to_json(back).dump(), j.dump());
}

TEST(MessageJson, SafetyStatusRoundTripsAndRefusesBadReasonsNamingThePath) {
  anguilla_msgs::msg::dds_::SafetyStatus_ m;
  m.header().stamp().sec(12);
  m.state(2);
  m.reasons({"emergency: node 3 (joint 2): EMCY 0x2310", "recovery failed: \u00e9"});
  m.since(4.125);
  m.stops(3);
  m.recoveries(2);
  m.recovering(true);
  const json j = to_json(m);
  EXPECT_EQ(j["reasons"].size(), 2u);
  EXPECT_EQ(j["recovering"], true);
  anguilla_msgs::msg::dds_::SafetyStatus_ back;
  from_json(json::parse(j.dump()), back);
  EXPECT_EQ(back.reasons(), m.reasons());
  EXPECT_EQ(back.state(), 2);
  EXPECT_EQ(back.since(), 4.125);
  EXPECT_EQ(back.stops(), 3u);
  EXPECT_EQ(back.recoveries(), 2u);
  EXPECT_TRUE(back.recovering());
  EXPECT_EQ(to_json(back).dump(), j.dump());
  for (const char* bad : {R"({"reasons": "one"})", R"({"reasons": [1]})", R"({"recovering": 1})",
                          R"({"state": 256})"}) {
    anguilla_msgs::msg::dds_::SafetyStatus_ b;
    try {
      from_json(json::parse(bad), b);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what.find("reasons") != std::string::npos ||
                  what.find("recovering") != std::string::npos ||
                  what.find("state") != std::string::npos)
          << what;
    }
  }
}

TEST(MessageJson, OdometryRoundTripsExactlyWithBothCovariances) {
  nav_msgs::msg::dds_::Odometry_ m;
  m.header().stamp().sec(3);
  m.header().frame_id("eel2/odom");
  m.child_frame_id("eel2/base_link");
  m.pose().pose().position().x(0.1 + 0.2);
  m.pose().pose().orientation().z(-0.0);
  m.pose().pose().orientation().w(std::numeric_limits<double>::denorm_min());
  m.twist().twist().linear().y(-1e-300);
  m.twist().twist().angular().z(std::numeric_limits<double>::infinity());
  for (int k = 0; k < 36; ++k) {
    m.pose().covariance()[k] = 1.0 / (k + 3);
    m.twist().covariance()[k] = -k * 1e300;
  }
  m.pose().covariance()[7] = std::numeric_limits<double>::quiet_NaN();
  const json j = to_json(m);
  ASSERT_EQ(j["pose"]["covariance"].size(), 36u);
  EXPECT_EQ(j["pose"]["covariance"][7], "nan");
  EXPECT_EQ(j["twist"]["twist"]["angular"]["z"], "inf");
  EXPECT_EQ(j["child_frame_id"], "eel2/base_link");
  nav_msgs::msg::dds_::Odometry_ back;
  from_json(json::parse(j.dump()), back);
  EXPECT_EQ(to_json(back).dump(), j.dump());
  EXPECT_EQ(back.pose().pose().position().x(), 0.1 + 0.2);
  EXPECT_TRUE(std::signbit(back.pose().pose().orientation().z()));
  EXPECT_EQ(back.pose().pose().orientation().w(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(back.twist().twist().linear().y(), -1e-300);
  EXPECT_TRUE(std::isnan(back.pose().covariance()[7]));
  for (int k = 0; k < 36; ++k) {
    if (k != 7) {
      EXPECT_EQ(back.pose().covariance()[k], 1.0 / (k + 3)) << k;
    }
    EXPECT_EQ(back.twist().covariance()[k], -k * 1e300) << k;
  }
  EXPECT_EQ(back.header().frame_id(), "eel2/odom");
}

TEST(MessageJson, OdometryCovarianceMustHave36EntriesNamingThePath) {
  nav_msgs::msg::dds_::Odometry_ m;
  try {
    from_json(json::parse(R"({"pose":{"covariance":[1,2,3]}})"), m);
    FAIL() << "3 covariance entries accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("pose.covariance: expected an array of 36 numbers, got 3 "
                                         "entries"),
              std::string::npos)
        << e.what();
  }
  json j = to_json(m);
  j["twist"]["covariance"][35] = "big";
  try {
    from_json(j, m);
    FAIL() << "a string accepted as a covariance entry";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("twist.covariance[35]"), std::string::npos) << e.what();
  }
  // Absent covariance: zeros, as any absent field.
  from_json(json::parse(R"({"twist":{"twist":{"linear":{"x":1}}}})"), m);
  EXPECT_EQ(m.twist().twist().linear().x(), 1.0);
  EXPECT_EQ(m.twist().covariance(), (std::array<double, 36>{}));
}

TEST(MessageJson, TfMessageRoundTripsAndNamesTheBadTransform) {
  tf2_msgs::msg::dds_::TFMessage_ m;
  m.transforms().resize(2);
  m.transforms()[0].header().frame_id("odom");
  m.transforms()[0].child_frame_id("base_link");
  m.transforms()[0].transform().translation().x(-2.5);
  m.transforms()[0].transform().rotation().w(1.0);
  m.transforms()[1].header().stamp().nanosec(999'999'999);
  m.transforms()[1].child_frame_id("eel2/base_link");
  m.transforms()[1].transform().rotation().z(1.0 / 3.0);
  const json j = to_json(m);
  EXPECT_TRUE(j.dump().starts_with(
      R"({"transforms":[{"header":{"stamp":{"sec":0,"nanosec":0},"frame_id":"odom"},)"
      R"("child_frame_id":"base_link","transform":{"translation":{"x":-2.5,"y":0.0,"z":0.0},)"
      R"("rotation":{"x":0.0,"y":0.0,"z":0.0,"w":1.0}}},{)"))
      << j.dump();
  tf2_msgs::msg::dds_::TFMessage_ back;
  from_json(json::parse(j.dump()), back);
  EXPECT_EQ(back, m);
  try {
    from_json(json::parse(R"({"transforms":[{},{"transform":{"rotation":{"q":1}}}]})"), back);
    FAIL() << "unknown field accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("transforms[1].transform.rotation: unknown field 'q'"),
              std::string::npos)
        << e.what();
  }
  EXPECT_THROW(from_json(json::parse(R"({"transforms":{}})"), back), std::invalid_argument);
  // The text form expands the array of transforms by index.
  const std::string text = to_text(j);
  EXPECT_NE(text.find("\ntransforms[1].child_frame_id: \"eel2/base_link\"\n"), std::string::npos)
      << text;
  EXPECT_NE(text.find("\ntransforms[0].transform.translation.x: -2.5\n"), std::string::npos)
      << text;
}

TEST(MessageJson, KeepsIdlMemberOrder) {
  geometry_msgs::msg::dds_::Twist_ t;
  EXPECT_EQ(to_json(t).dump(),
            R"({"linear":{"x":0.0,"y":0.0,"z":0.0},"angular":{"x":0.0,"y":0.0,"z":0.0}})");
}

TEST(MessageJson, AbsentFieldsKeepDefaults) {
  geometry_msgs::msg::dds_::Twist_ t;
  from_json(json::parse(R"({"angular":{"z":0.5}})"), t);
  EXPECT_EQ(t.angular().z(), 0.5);
  EXPECT_EQ(t.linear().x(), 0.0);
}

TEST(MessageJson, RejectsUnknownFieldsAndWrongTypesNamingThePath) {
  geometry_msgs::msg::dds_::Twist_ t;
  try {
    from_json(json::parse(R"({"linear":{"q":1}})"), t);
    FAIL() << "unknown field accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("linear: unknown field 'q'"), std::string::npos)
        << e.what();
  }
  try {
    from_json(json::parse(R"({"linear":{"x":"fast"}})"), t);
    FAIL() << "string accepted as a number";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("linear.x"), std::string::npos) << e.what();
  }
  anguilla_msgs::msg::dds_::MissionCommand_ c;
  EXPECT_THROW(from_json(json::parse(R"({"command":256})"), c), std::invalid_argument);
  EXPECT_THROW(from_json(json::parse(R"({"command":-1})"), c), std::invalid_argument);
  EXPECT_THROW(from_json(json::parse(R"([1,2])"), c), std::invalid_argument);
}

TEST(MessageJson, TextFormIsOneLinePerLeaf) {
  geometry_msgs::msg::dds_::Twist_ t;
  t.linear().x(1.5);
  EXPECT_EQ(to_text(to_json(t)),
            "linear.x: 1.5\nlinear.y: 0.0\nlinear.z: 0.0\nangular.x: 0.0\nangular.y: "
            "0.0\nangular.z: 0.0\n");
}

}  // namespace
}  // namespace anguilla::bus
