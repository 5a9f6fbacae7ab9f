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
#include "idl/sensor_msgsPubSubTypes.h"
#include "idl/std_msgsPubSubTypes.h"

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

}  // namespace
