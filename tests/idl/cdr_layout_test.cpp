// The generated types serialise to the bytes a ROS 2 node (rmw_fastrtps, XCDR1) expects:
// each case is written out by hand from the CDR rules and compared with what the generated
// PubSubType writes. CDR (XCDR1) little endian: a 4-byte encapsulation header 00 01 00 00
// (CDR_LE, options 0), then the payload, each primitive aligned to its own size counted from
// the start of the payload; a string is a uint32 length including the terminating NUL, the
// characters and the NUL; a sequence is a uint32 element count and the elements.
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "idl/builtin_interfacesPubSubTypes.h"
#include "idl/nav_msgsPubSubTypes.h"
#include "idl/sensor_msgsPubSubTypes.h"
#include "idl/std_msgsPubSubTypes.h"
#include "idl/tf2_msgsPubSubTypes.h"

namespace {

using Bytes = std::vector<std::uint8_t>;

template <typename PubSubType, typename Msg>
Bytes serialize(Msg msg) {
  PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&msg)());
  EXPECT_TRUE(type.serialize(&msg, &payload));
  Bytes bytes(payload.data, payload.data + payload.length);
  Msg back;
  EXPECT_TRUE(type.deserialize(&payload, &back));
  EXPECT_EQ(back, msg) << "does not round-trip";
  return bytes;
}

Bytes concat(std::initializer_list<Bytes> parts) {
  Bytes out;
  for (const Bytes& p : parts) out.insert(out.end(), p.begin(), p.end());
  return out;
}

const Bytes kCdrLe = {0x00, 0x01, 0x00, 0x00};

// The 8 little-endian bytes of an IEEE 754 double given by its bit pattern, written by hand
// below (1.0 = 0x3ff0000000000000), so that no serializer computes the expected bytes.
Bytes f64(std::uint64_t bits) {
  Bytes out;
  for (int i = 0; i < 8; ++i) out.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
  return out;
}
Bytes zeros(std::size_t n) { return Bytes(n, 0x00); }

TEST(CdrLayout, Time) {
  builtin_interfaces::msg::dds_::Time_ t;
  t.sec(1);
  t.nanosec(2);
  EXPECT_EQ(serialize<builtin_interfaces::msg::dds_::Time_PubSubType>(t),
            concat({kCdrLe, {0x01, 0, 0, 0}, {0x02, 0, 0, 0}}));
  t.sec(-1);
  t.nanosec(999'999'999);  // 0x3b9ac9ff
  EXPECT_EQ(serialize<builtin_interfaces::msg::dds_::Time_PubSubType>(t),
            concat({kCdrLe, {0xff, 0xff, 0xff, 0xff}, {0xff, 0xc9, 0x9a, 0x3b}}));
}

// The string's length comes right after the two 4-byte fields of the stamp (offset 8, already
// 4-aligned: no padding), then "world" and its NUL: 18 payload bytes.
TEST(CdrLayout, Header) {
  std_msgs::msg::dds_::Header_ h;
  h.stamp().sec(0x01020304);
  h.stamp().nanosec(5);
  h.frame_id("world");
  EXPECT_EQ(serialize<std_msgs::msg::dds_::Header_PubSubType>(h),
            concat({kCdrLe,
                    {0x04, 0x03, 0x02, 0x01},            // stamp.sec
                    {0x05, 0, 0, 0},                     // stamp.nanosec
                    {0x06, 0, 0, 0},                     // frame_id length, NUL included
                    {'w', 'o', 'r', 'l', 'd', 0x00}}));  // payload offsets 12..17
}

// Sequences: each count is a uint32 aligned to 4, each double aligned to 8 from the start of
// the payload; an empty sequence is its count alone.
TEST(CdrLayout, JointStateSequences) {
  sensor_msgs::msg::dds_::JointState_ j;
  j.header().stamp().sec(1);
  j.header().stamp().nanosec(2);
  j.header().frame_id("");
  j.name({"a", "bc"});
  j.position({1.0});
  j.velocity({});
  j.effort({-2.0, 0.5});
  EXPECT_EQ(serialize<sensor_msgs::msg::dds_::JointState_PubSubType>(j),
            concat({kCdrLe,
                    {0x01, 0, 0, 0},                    // 0: header.stamp.sec
                    {0x02, 0, 0, 0},                    // 4: header.stamp.nanosec
                    {0x01, 0, 0, 0, 0x00},              // 8: frame_id "" (length 1, NUL)
                    {0, 0, 0},                          // 13: pad to 16
                    {0x02, 0, 0, 0},                    // 16: name count
                    {0x02, 0, 0, 0, 'a', 0},            // 20: "a"
                    {0, 0},                             // 26: pad to 28
                    {0x03, 0, 0, 0, 'b', 'c', 0},       // 28: "bc"
                    {0},                                // 35: pad to 36
                    {0x01, 0, 0, 0},                    // 36: position count
                    {0, 0, 0, 0, 0, 0, 0xf0, 0x3f},     // 40: 1.0
                    {0x00, 0, 0, 0},                    // 48: velocity count (empty)
                    {0x02, 0, 0, 0},                    // 52: effort count
                    {0, 0, 0, 0, 0, 0, 0, 0xc0},        // 56: -2.0
                    {0, 0, 0, 0, 0, 0, 0xe0, 0x3f}}));  // 64: 0.5, ends at 72
}

// nav_msgs/Odometry: header, child_frame_id, then PoseWithCovariance (Pose, float64[36]) and
// TwistWithCovariance (Twist, float64[36]). A fixed array has no count on the wire (a
// sequence would put a uint32 before it), so each covariance is exactly 288 bytes, and the
// first double after the two strings is aligned to 8.
TEST(CdrLayout, OdometryFixedCovarianceArrays) {
  nav_msgs::msg::dds_::Odometry_ m;
  m.header().stamp().sec(1);
  m.header().stamp().nanosec(2);
  m.header().frame_id("odom");
  m.child_frame_id("base_link");
  m.pose().pose().position().x(1.0);
  m.pose().pose().orientation().w(1.0);
  m.pose().covariance()[0] = 0.5;
  m.pose().covariance()[35] = -2.0;
  m.twist().twist().linear().x(0.25);
  m.twist().twist().angular().z(-1.0);
  m.twist().covariance()[7] = 2.0;
  const std::uint64_t one = 0x3ff0000000000000, half = 0x3fe0000000000000,
                      minus_two = 0xc000000000000000, quarter = 0x3fd0000000000000,
                      minus_one = 0xbff0000000000000, two = 0x4000000000000000;
  const Bytes want = concat({kCdrLe,
                             {0x01, 0, 0, 0},                                   // 0: stamp.sec
                             {0x02, 0, 0, 0},                                   // 4: nanosec
                             {0x05, 0, 0, 0, 'o', 'd', 'o', 'm', 0},            // 8: frame_id
                             zeros(3),                                          // 17: pad to 20
                             {0x0a, 0, 0, 0},                                   // 20: child length
                             {'b', 'a', 's', 'e', '_', 'l', 'i', 'n', 'k', 0},  // 24..33
                             zeros(6),                                          // 34: pad to 40
                             concat({f64(one), zeros(16)}),                     // 40: position
                             concat({zeros(24), f64(one)}),                     // 64: orientation
                             concat({f64(half), zeros(8 * 34), f64(minus_two)}),  // 96: covariance
                             concat({f64(quarter), zeros(16)}),    // 384: twist.twist.linear
                             concat({zeros(16), f64(minus_one)}),  // 408: twist.twist.angular
                             concat({zeros(8 * 7), f64(two), zeros(8 * 28)})});  // 432..720
  ASSERT_EQ(want.size(), 4u + 720u);
  EXPECT_EQ(serialize<nav_msgs::msg::dds_::Odometry_PubSubType>(m), want);
}

// tf2_msgs/TFMessage: a sequence of TransformStamped (header, child_frame_id, Transform of
// Vector3 translation and Quaternion rotation).
TEST(CdrLayout, TfMessageSequenceOfTransforms) {
  tf2_msgs::msg::dds_::TFMessage_ m;
  geometry_msgs::msg::dds_::TransformStamped_ t;
  t.header().stamp().sec(3);
  t.header().frame_id("odom");
  t.child_frame_id("base_link");
  t.transform().translation().y(-2.0);
  t.transform().rotation().z(0.5);
  t.transform().rotation().w(1.0);
  m.transforms({t});
  const Bytes want = concat({kCdrLe,
                             {0x01, 0, 0, 0},                                   // 0: count 1
                             {0x03, 0, 0, 0},                                   // 4: stamp.sec
                             {0x00, 0, 0, 0},                                   // 8: nanosec
                             {0x05, 0, 0, 0, 'o', 'd', 'o', 'm', 0},            // 12: frame_id
                             zeros(3),                                          // 21: pad to 24
                             {0x0a, 0, 0, 0},                                   // 24: child length
                             {'b', 'a', 's', 'e', '_', 'l', 'i', 'n', 'k', 0},  // 28..37
                             zeros(2),                                          // 38: pad to 40
                             concat({zeros(8), f64(0xc000000000000000), zeros(8)}),  // 40: xyz
                             concat({zeros(16), f64(0x3fe0000000000000)}),  // 64: rotation x, y, z
                             f64(0x3ff0000000000000)});                     // 88: w, ends at 96
  ASSERT_EQ(want.size(), 4u + 96u);
  EXPECT_EQ(serialize<tf2_msgs::msg::dds_::TFMessage_PubSubType>(m), want);
}

}  // namespace
