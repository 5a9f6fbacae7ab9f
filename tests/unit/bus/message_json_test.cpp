#include "runtime/bus/message_json.h"

#include <cmath>
#include <limits>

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
