#pragma once
/// \file
/// The teleop screen: what `anguilla teleop` shows, as plain lines for a terminal of a given
/// size. render_screen() is the one function that lays it out (add a field to TeleopView and
/// a line here); the terminal code (terminal.h) only paints lines.
///
///   TeleopView v = ...;                                  // filled by the app each refresh
///   for (const std::string& line : render_screen(v, cols, rows)) ...

#include <optional>
#include <string>
#include <vector>

#include "runtime/control/step.h"
#include "runtime/teleop/teleop_controller.h"

namespace anguilla::teleop {

struct DriveView {
  std::string state;  ///< CiA 402 power state ("operation enabled", "fault", ...)
  double position = 0.0, setpoint = 0.0;  ///< [rad]
  bool heartbeat_lost = false;
  int missed_syncs = 0;
};

struct TeleopView {
  std::string robot, mode;  ///< "eel", "sim" / "sim fast" / "can can0"
  double t = 0.0;           ///< run time [s]
  control::Pose2 estimate{};
  std::optional<control::Pose2> truth;
  double speed = 0.0, yaw_rate = 0.0;  ///< estimated body speed [m/s], yaw rate [rad/s]
  // Gait.
  std::string gait_primitive = "-", gait_source = "-", gait_note;  ///< of the last period
  double gait_solve_ms = 0.0;
  int periods = 0;
  std::string solver;  ///< "12 solved, 3 cache, 0 failed, 1 fallback"
  // Drives and the safety supervisor ("STOPPED  (executor faulted)") with its reasons.
  std::vector<DriveView> drives;
  std::string supervisor, supervisor_reason;
  std::string last_fault;
  // DDS.
  bool dds = false;
  int dds_peers = 0;
  std::uint64_t cmd_vel_accepted = 0, cmd_vel_rejected = 0;
  std::string cmd_vel_last_rejection;
  // Teleop.
  TeleopState teleop;
  double now = 0.0;  ///< the controller's clock, for the deadman countdown
  Velocity max_velocity;
  std::string message;  ///< one line at the bottom (the last event)
};

inline constexpr int kMinColumns = 72, kMinRows = 24;

/// Exactly `rows` lines, none wider than `cols`. A terminal smaller than kMinColumns x kMinRows
/// gets a notice saying so instead (what it is and what is needed).
std::vector<std::string> render_screen(const TeleopView& view, int cols, int rows);

}  // namespace anguilla::teleop
