// A third endpoint floods the bus with malformed CANopen frames while the joints hold still:
// master and simulated drives reject and count them, nothing crashes, no joint moves.
#include <random>

#include <gtest/gtest.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/sdo_frames.h"
#include "drivers/sim/in_process_joints.h"

namespace anguilla {
namespace {

namespace co = can::canopen;

/// True if `f` is a well-formed frame someone on this bus would act on (those are not
/// malformed and are excluded from the flood).
bool well_formed(const can::CanFrame& f) {
  if (co::decode_nmt(f) || co::is_sync(f)) return true;
  for (int node = 1; node <= 4; ++node) {
    if (co::decode_control_pdo(f, node) || co::decode_sdo_request(f, node) ||
        co::decode_sdo_response(f, node) || co::decode_status_pdo(f, node) ||
        co::decode_velocity_pdo(f, node))
      return true;
  }
  return co::decode_heartbeat(f).has_value() || co::decode_emcy(f).has_value();
}

TEST(MalformedFrames, AreRejectedWithoutCrashOrMotion) {
  sim::InProcessJoints joints;
  ASSERT_TRUE(joints.bring_up());
  const std::vector<double> hold{0.2, -0.1, 0.1, -0.2};
  joints.master.set_target_positions(hold);
  for (int c = 0; c < 200; ++c) joints.cycle();
  joints.master.take_events();
  const auto still = joints.sim.joint_positions();
  auto intruder = joints.bus.open("intruder");
  std::mt19937 rng(3);
  // CANopen COB-IDs of the four nodes and the broadcast objects, plus random ones.
  const std::uint32_t bases[] = {0x000, 0x080, 0x180, 0x200, 0x280, 0x580, 0x600, 0x700};
  std::uint64_t sent = 0;
  const auto master_rejected = joints.master.counters().frames_rejected;
  for (int c = 0; c < 400; ++c) {
    for (int k = 0; k < 20; ++k) {
      can::CanFrame f;
      const std::uint32_t base = bases[rng() % 8];
      f.id = rng() % 5 == 0 ? rng() % 0x800
                            : (base == 0 || base == 0x080 ? base : base + 1 + rng() % 4);
      f.dlc = static_cast<std::uint8_t>(rng() % 9);
      for (auto& b : f.data) b = static_cast<std::uint8_t>(rng());
      if (well_formed(f)) continue;
      ASSERT_TRUE(intruder->send(f));
      ++sent;
    }
    joints.cycle();
    for (const can::MasterEvent& e : joints.master.take_events())
      ASSERT_FALSE(e.requires_safe_stop()) << e.message;
  }
  EXPECT_GT(sent, 5000u);
  EXPECT_GT(joints.master.counters().frames_rejected, master_rejected);
  std::uint64_t drive_rejected = 0;
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_NEAR(joints.sim.drive(k).position(), still[k], 1e-9) << "joint " << k;
    EXPECT_NEAR(joints.master.joint(k).position, hold[k], 1e-3);
    drive_rejected += joints.sim.drive(k).counters().frames_rejected;
  }
  EXPECT_GT(drive_rejected, 0u);
  EXPECT_TRUE(joints.master.all_operation_enabled());
}

}  // namespace
}  // namespace anguilla
