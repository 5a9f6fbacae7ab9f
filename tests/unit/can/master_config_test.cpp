#include "drivers/can/master_config.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace anguilla::can {
namespace {

/// The message of the std::invalid_argument `f` throws ("" if it does not).
template <typename F>
std::string invalid_argument_message(F f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

std::string error_of(const MasterConfig& c) {
  return invalid_argument_message([&] { c.validate(); });
}

TEST(MasterConfig, DefaultsForReelTwoAreValid) {
  const MasterConfig c = MasterConfig::with_nodes({1, 2, 3, 4});
  EXPECT_EQ(error_of(c), "");
  EXPECT_EQ(c.drives.size(), 4u);
}

TEST(MasterConfig, ErrorsNameTheOffendingValue) {
  EXPECT_NE(error_of(MasterConfig::with_nodes({1, 1})).find("node id 1 used twice"),
            std::string::npos);
  EXPECT_NE(error_of(MasterConfig::with_nodes({0})).find("node id 0"), std::string::npos);
  EXPECT_NE(error_of(MasterConfig::with_nodes({})).find("no drives"), std::string::npos);
  MasterConfig c = MasterConfig::with_nodes({1});
  c.heartbeat_timeout = 40ms;
  EXPECT_NE(error_of(c).find("40 ms"), std::string::npos);
  c = MasterConfig::with_nodes({1});
  c.drives[0].scaling.counts_per_radian = 0.0;
  EXPECT_NE(error_of(c).find("counts_per_radian = 0"), std::string::npos);
  c = MasterConfig::with_nodes({1});
  c.drives[0].min_position_rad = 1.0;
  c.drives[0].max_position_rad = -1.0;
  EXPECT_NE(error_of(c).find("[1, -1]"), std::string::npos);
  c = MasterConfig::with_nodes({1});
  c.control_period = 333333ns;
  EXPECT_NE(error_of(c).find("333333"), std::string::npos);
}

TEST(MasterConfig, InterpolationPeriodMantissaExponent) {
  EXPECT_EQ(interpolation_period(5ms), (std::pair<std::uint8_t, std::int8_t>{5, -3}));
  EXPECT_EQ(interpolation_period(2500us), (std::pair<std::uint8_t, std::int8_t>{25, -4}));
  EXPECT_EQ(interpolation_period(250us), (std::pair<std::uint8_t, std::int8_t>{25, -5}));
  EXPECT_EQ(interpolation_period(255us), (std::pair<std::uint8_t, std::int8_t>{255, -6}));
  EXPECT_THROW(interpolation_period(1001us), std::invalid_argument);
}

TEST(MasterConfig, StartupWritesCoverModeInterpolationLimitsAndHeartbeat) {
  MasterConfig c = MasterConfig::with_nodes({1, 2});
  c.drives[1].scaling.counts_per_radian = -1000.0;  // reversed drive: limits swap
  auto all = startup_writes(c, 1);
  // PDO layout first: 3 PDOs, each disable + type + clear + entries + count + enable.
  ASSERT_EQ(all.size(), 20u + 8u);
  EXPECT_EQ(all[0].address.index, 0x1400);
  EXPECT_EQ(all[0].value, 0x80000202u);  // RPDO1 of node 2, disabled
  EXPECT_EQ(all[3].value, 0x60400010u);  // controlword, 16 bit
  EXPECT_EQ(all[6].value, 0x202u);       // enabled again
  EXPECT_EQ(all[19].address.index, 0x1801);
  EXPECT_EQ(all[19].value, 0x282u);
  const std::vector<StartupWrite> w(all.begin() + 20, all.end());
  EXPECT_EQ(w[0].address.index, 0x6060);
  EXPECT_EQ(w[0].value, 8u);
  EXPECT_EQ(w[1].value, 5u);
  EXPECT_EQ(static_cast<std::int8_t>(w[2].value), -3);
  EXPECT_EQ(static_cast<std::int32_t>(w[3].value), -1400);
  EXPECT_EQ(static_cast<std::int32_t>(w[4].value), 1400);
  EXPECT_EQ(w[5].address.index, 0x1017);
  EXPECT_EQ(w[5].value, 50u);
  EXPECT_EQ(w[5].size, 2);
  EXPECT_EQ(w[6].address.index, 0x6007);  // abort connection option: quick stop
  EXPECT_EQ(w[6].value, 3u);
  EXPECT_EQ(w[6].size, 2);
  EXPECT_EQ(w[7].address.index, 0x1016);  // heartbeat consumer: master 0x7F, 200 ms
  EXPECT_EQ(w[7].address.subindex, 1);
  EXPECT_EQ(w[7].value, 0x007F00C8u);
  EXPECT_EQ(w[7].size, 4);
}

TEST(MasterConfig, MasterHeartbeatSettingsAreChecked) {
  MasterConfig c = MasterConfig::with_nodes({1, 2});
  c.master_node_id = 2;
  EXPECT_NE(error_of(c).find("master node id 2"), std::string::npos);
  c = MasterConfig::with_nodes({1, 2});
  c.drive_heartbeat_consumer_time = 50ms;  // not above the 50 ms master heartbeat
  EXPECT_NE(error_of(c).find("consumer time 50 ms"), std::string::npos);
  c.drive_heartbeat_consumer_time = 100500us;
  EXPECT_THROW(c.validate(), std::invalid_argument);
}

TEST(JointScaling, RadiansCountsRoundTrip) {
  JointScaling s{1000.0, 500};
  EXPECT_EQ(s.to_counts(0.0), 500);
  EXPECT_EQ(s.to_counts(-0.25), 250);
  EXPECT_DOUBLE_EQ(s.to_radians(1500), 1.0);
  EXPECT_EQ(s.to_counts_per_second(2.0), 2000);
}

TEST(JointScaling, NonFiniteAndOutOfRangeValuesAreRefusedNamingTheValue) {
  const JointScaling s{1000.0, 500};
  // NaN used to become INT32_MIN, a full-range target.
  EXPECT_NE(invalid_argument_message([&] { s.to_counts(std::nan("")); }).find("angle nan rad"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] { s.to_counts(INFINITY); }).find("inf"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] { s.to_counts(1e12); }).find("outside the int32 range"),
            std::string::npos);
  EXPECT_NE(invalid_argument_message([&] {
              s.to_counts_per_second(std::nan(""));
            }).find("velocity nan rad/s"),
            std::string::npos);
  EXPECT_EQ(s.to_counts(2147483.147), std::numeric_limits<std::int32_t>::max());  // edge ok
}

TEST(MasterConfig, PositionLimitOutsideTheCountRangeNamesTheJoint) {
  MasterConfig c = MasterConfig::with_nodes({1, 2});
  c.drives[1].max_position_rad = 1e9;
  const std::string what = error_of(c);
  EXPECT_NE(what.find("joint 1 (node 2)"), std::string::npos) << what;
  EXPECT_NE(what.find("outside the int32 range"), std::string::npos) << what;
}

}  // namespace
}  // namespace anguilla::can
