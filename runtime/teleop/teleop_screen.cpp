#include "runtime/teleop/teleop_screen.h"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

namespace anguilla::teleop {

std::vector<std::string> render_screen(const TeleopView& v, int cols, int rows) {
  std::vector<std::string> out;
  if (cols < kMinColumns || rows < kMinRows) {
    out.push_back(fmt::format("terminal too small: {}x{}", cols, rows));
    out.push_back(fmt::format("anguilla teleop needs {}x{}", kMinColumns, kMinRows));
    out.push_back("enlarge it; Space stops, Esc quits");
  } else {
    const TeleopState& s = v.teleop;
    out.push_back(fmt::format("anguilla teleop  robot {}  {}  t {:.1f} s", v.robot, v.mode, v.t));
    out.push_back(fmt::format("pose     x {:+8.3f} m  y {:+8.3f} m  theta {:+7.3f} rad",
                              v.estimate[0], v.estimate[1], v.estimate[2]));
    if (v.truth)
      out.push_back(fmt::format("truth    x {:+8.3f} m  y {:+8.3f} m  theta {:+7.3f} rad",
                                (*v.truth)[0], (*v.truth)[1], (*v.truth)[2]));
    else
      out.push_back("truth    (robot: none)");
    out.push_back(fmt::format("speed    {:.3f} m/s  yaw rate {:+.3f} rad/s", v.speed, v.yaw_rate));
    out.push_back(fmt::format(
        "gait     {} from {}{}  ({} periods){}", v.gait_primitive, v.gait_source,
        v.gait_source == "solved" ? fmt::format(" in {:.0f} ms", v.gait_solve_ms) : std::string(),
        v.periods, v.gait_note.empty() ? std::string() : "  " + v.gait_note));
    out.push_back("solver   " + v.solver);
    std::string drives = "drives  ";
    for (std::size_t j = 0; j < v.drives.size(); ++j) {
      const DriveView& d = v.drives[j];
      drives +=
          fmt::format(" {}:{}{}", j + 1, d.state, d.heartbeat_lost ? " (heartbeat lost)" : "");
    }
    out.push_back(drives);
    out.push_back("faults   " + (v.last_fault.empty() ? std::string("none") : v.last_fault));
    out.push_back("safety   " + v.supervisor +
                  (v.supervisor_reason.empty() ? std::string() : ": " + v.supervisor_reason));
    out.push_back(v.dds ? fmt::format("dds      {} peers  cmd_vel {} accepted, {} rejected{}",
                                      v.dds_peers, v.cmd_vel_accepted, v.cmd_vel_rejected,
                                      v.cmd_vel_last_rejection.empty()
                                          ? std::string()
                                          : " (last: " + v.cmd_vel_last_rejection + ")")
                        : std::string("dds      off"));
    out.push_back("");
    out.push_back(
        fmt::format("command  {}  forward {:+.3f} m/s  left {:+.3f} m/s  turn {:+.3f} rad/s",
                    to_string(s.source), s.velocity.forward, s.velocity.left, s.velocity.yaw_rate));
    out.push_back(fmt::format("per period  forward {:+.2f} m  sideways {:+.2f} m  turn {:+.2f} rad",
                              s.drive.forward, s.drive.sideways, s.drive.turn));
    const double left =
        s.velocity.zero() ? 0.0 : std::max(0.0, s.deadman_s - (v.now - s.last_command_t));
    out.push_back(
        fmt::format("speed level {}/10 (max {:.2f} m/s, {:.2f} rad/s)  deadman {}", s.level,
                    v.max_velocity.forward, v.max_velocity.yaw_rate,
                    s.velocity.zero() ? std::string("idle") : fmt::format("{:.1f} s", left)));
    out.push_back(s.gate_open ? "control  teleop has control"
                              : "control  MISSION RUNNING: teleop refused (" + s.gate_reason + ")");
    out.push_back(fmt::format("stops    {} ({} deadman){}", s.stops, s.deadman_stops,
                              s.last_stop.empty() ? std::string() : "  last: " + s.last_stop));
    if (!s.last_error.empty()) out.push_back("refused  " + s.last_error);
    out.push_back("");
    for (const std::string& line : key_map_lines()) out.push_back("  " + line);
    out.push_back(v.message);
  }
  const std::size_t n = static_cast<std::size_t>(std::max(rows, 0));
  out.resize(std::min(out.size(), n));
  while (out.size() < n) out.emplace_back();
  for (std::string& line : out)
    if (static_cast<int>(line.size()) > cols)
      line.resize(static_cast<std::size_t>(std::max(cols, 0)));
  return out;
}

}  // namespace anguilla::teleop
