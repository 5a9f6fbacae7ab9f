#include "drivers/can/master_config.h"

#include <stdexcept>

#include <gtest/gtest.h>

namespace anguilla::can {
namespace {

std::string error_of(const MasterConfig& c) {
  try {
    c.validate();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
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
  ASSERT_EQ(all.size(), 20u + 6u);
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
}

TEST(JointScaling, RadiansCountsRoundTripAndSaturate) {
  JointScaling s{1000.0, 500};
  EXPECT_EQ(s.to_counts(0.0), 500);
  EXPECT_EQ(s.to_counts(-0.25), 250);
  EXPECT_DOUBLE_EQ(s.to_radians(1500), 1.0);
  EXPECT_EQ(s.to_counts_per_second(2.0), 2000);
  EXPECT_EQ(s.to_counts(1e12), std::numeric_limits<std::int32_t>::max());
}

}  // namespace
}  // namespace anguilla::can
