#include "runtime/teleop/teleop_screen.h"

#include <gtest/gtest.h>

namespace anguilla::teleop {
namespace {

std::string joined(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

TeleopView view() {
  TeleopView v;
  v.robot = "eel";
  v.mode = "sim";
  v.estimate = {1.25, -0.5, 0.1};
  v.truth = control::Pose2{1.2, -0.49, 0.11};
  v.gait_primitive = "drive";
  v.gait_source = "solved";
  v.drives = {{"enabled"}, {"enabled"}, {"FAULT"}, {"enabled"}};
  v.supervisor = "running";
  v.dds = true;
  v.dds_peers = 2;
  v.cmd_vel_rejected = 3;
  return v;
}

TEST(TeleopScreen, ExactlyTheTerminalsSizeAndNoWiderLine) {
  for (auto [cols, rows] : {std::pair{80, 24}, std::pair{72, 24}, std::pair{200, 60}}) {
    const auto lines = render_screen(view(), cols, rows);
    EXPECT_EQ(static_cast<int>(lines.size()), rows);
    for (const auto& l : lines) EXPECT_LE(static_cast<int>(l.size()), cols) << l;
  }
}

TEST(TeleopScreen, ShowsPoseGaitDrivesStateDdsAndKeys) {
  const std::string s = joined(render_screen(view(), 100, 30));
  for (const char* want :
       {"x   +1.250 m", "truth", "drive from solved", "3:FAULT", "safety   running", "2 peers",
        "3 rejected", "Space", "teleop has control"})
    EXPECT_NE(s.find(want), std::string::npos) << want << "\n" << s;
}

TEST(TeleopScreen, TooSmallSaysSoWithTheNeededSize) {
  const auto lines = render_screen(view(), 40, 10);
  EXPECT_EQ(lines.size(), 10u);
  EXPECT_EQ(lines[0], "terminal too small: 40x10");
  EXPECT_NE(lines[1].find("72x24"), std::string::npos);
  for (const auto& l : lines) EXPECT_LE(l.size(), 40u);
}

TEST(TeleopScreen, ClosedGateIsShown) {
  TeleopView v = view();
  v.teleop.gate_open = false;
  v.teleop.gate_reason = "mission square.lua running";
  EXPECT_NE(joined(render_screen(v, 100, 30)).find("MISSION RUNNING"), std::string::npos);
}

}  // namespace
}  // namespace anguilla::teleop
