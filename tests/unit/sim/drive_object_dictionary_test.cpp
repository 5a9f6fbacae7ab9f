#include "drivers/sim/drive_object_dictionary.h"

#include <stdexcept>

#include "drivers/can/master_config.h"

#include <gtest/gtest.h>

namespace anguilla::sim {
namespace {

namespace abort = can::canopen::sdo_abort;

TEST(DriveObjectDictionary, AbortCodesForBadAccess) {
  DriveObjectDictionary od(3);
  std::uint32_t v = 0;
  int size = 0;
  EXPECT_EQ(od.read({0x2000, 0}, &v, &size), abort::kNoObject);
  EXPECT_EQ(od.read({0x607D, 3}, &v, &size), abort::kNoSubindex);
  EXPECT_EQ(od.write({0x6041, 0}, 0, 2), abort::kReadOnly);
  EXPECT_EQ(od.write({0x6060, 0}, 8, 2), abort::kLengthMismatch);
  EXPECT_EQ(od.write({0x6060, 0}, 1, 1), abort::kValueRange);  // only CSP
  EXPECT_EQ(od.write({0x60C2, 2}, static_cast<std::uint8_t>(-2), 1), abort::kValueRange);
  EXPECT_EQ(od.write({0x2000, 0}, 0, 4), abort::kNoObject);
}

TEST(DriveObjectDictionary, WritesAndReadsBack) {
  DriveObjectDictionary od(3);
  EXPECT_EQ(od.write({0x6060, 0}, 8, 1), 0u);
  EXPECT_EQ(od.write({0x607D, 1}, static_cast<std::uint32_t>(-5000), 4), 0u);
  EXPECT_EQ(od.write({0x1017, 0}, 50, 2), 0u);
  std::uint32_t v = 0;
  int size = 0;
  EXPECT_EQ(od.read({0x607D, 1}, &v, &size), 0u);
  EXPECT_EQ(static_cast<std::int32_t>(v), -5000);
  EXPECT_EQ(size, 4);
  EXPECT_EQ(od.read({0x1000, 0}, &v, &size), 0u);
  EXPECT_EQ(v, 0x00020192u);
  od.reset_communication();
  EXPECT_EQ(od.get(0x1017), 0u);
  EXPECT_THROW(od.get(0x1234), std::out_of_range);
}

TEST(DriveObjectDictionary, PdoLayoutChangesFollowCiA301) {
  DriveObjectDictionary od(3);
  EXPECT_TRUE(od.pdo_enabled(0x1800));
  EXPECT_EQ(od.get(0x1800, 1), 0x183u);
  // Mapping is locked while the PDO is enabled.
  EXPECT_EQ(od.pdo_write_abort_code({0x1A00, 0}, 0), abort::kCannotStoreDeviceState);
  ASSERT_EQ(od.pdo_write_abort_code({0x1800, 1}, 0x80000183), 0u);
  ASSERT_EQ(od.write({0x1800, 1}, 0x80000183, 4), 0u);
  EXPECT_FALSE(od.pdo_enabled(0x1800));
  // Entries only with count 0, and only the supported layout.
  EXPECT_EQ(od.pdo_write_abort_code({0x1A00, 1}, 0x60410010), abort::kCannotStoreDeviceState);
  ASSERT_EQ(od.write({0x1A00, 0}, 0, 1), 0u);
  EXPECT_EQ(od.pdo_write_abort_code({0x1A00, 1}, 0x60410010), 0u);
  EXPECT_EQ(od.pdo_write_abort_code({0x1A00, 1}, 0x60770010), abort::kCannotMap);  // torque
  // Enabling needs the full mapping; COB-IDs only base + node.
  EXPECT_EQ(od.pdo_write_abort_code({0x1800, 1}, 0x183), abort::kCannotStoreDeviceState);
  ASSERT_EQ(od.write({0x1A00, 0}, 2, 1), 0u);
  EXPECT_EQ(od.pdo_write_abort_code({0x1800, 1}, 0x183), 0u);
  EXPECT_EQ(od.pdo_write_abort_code({0x1800, 1}, 0x185), abort::kValueRange);
  EXPECT_EQ(od.write({0x1800, 2}, 0xFE, 1), abort::kValueRange);  // only synchronous TPDOs
  od.reset_communication();
  EXPECT_TRUE(od.pdo_enabled(0x1800));
}

// The master's start-up writes (master_config.cpp) are what the simulated drive's dictionary
// accepts, entry by entry and in order: both name their objects from object_dictionary.h, and
// this checks they still agree (addresses here as numbers, independently of the names).
TEST(DriveObjectDictionary, AcceptsEveryStartupWriteOfTheMaster) {
  const can::MasterConfig config = can::MasterConfig::with_nodes({3, 4, 5, 6});
  DriveObjectDictionary od(3);
  const auto writes = can::startup_writes(config, 0);
  ASSERT_FALSE(writes.empty());
  for (const can::StartupWrite& w : writes) {
    EXPECT_EQ(od.pdo_write_abort_code(w.address, w.value), 0u) << w.address.to_string();
    EXPECT_EQ(od.write(w.address, w.value, w.size), 0u) << w.address.to_string();
  }
  EXPECT_EQ(od.get(0x6060), 8u);  // cyclic synchronous position
  EXPECT_TRUE(od.pdo_enabled(0x1400) && od.pdo_enabled(0x1800) && od.pdo_enabled(0x1801));
  EXPECT_EQ(od.get(0x1400, 1), 0x203u);  // RPDO1 COB-ID 0x200 + node
}

}  // namespace
}  // namespace anguilla::sim
