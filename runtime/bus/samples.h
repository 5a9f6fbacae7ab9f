#pragma once
/// \file
/// Plain C++ samples at the bus's API: the controller and estimator never see DDS types.
/// Time stamps are bus time (runtime/bus/bus_time.h: ns since the Unix epoch, system clock).
/// Frames: the world frame is the bus's `world_frame` ("world"); body quantities are in the
/// middle link's body frame (x along the link, y to its left). Units: m, rad, s.

#include <cstdint>
#include <string>
#include <vector>

namespace anguilla::bus {

/// The estimator's reduced state z = (g, p, r) and shape rate, published on rt/eel/pose,
/// rt/eel/joint_states and rt/eel/state.
struct EelStateSample {
  std::int64_t stamp_ns = 0;
  double x = 0, y = 0, theta = 0;      ///< pose g of the middle link in the world frame
  double px = 0, py = 0, ptheta = 0;   ///< body momentum p, middle link's body frame
  std::vector<double> shape;           ///< r = (phi1, phi2, phi4, phi5), rad
  std::vector<double> shape_velocity;  ///< rdot, rad/s, same order
  std::vector<double> covariance;      ///< row-major (6+n)^2 of (x,y,theta,p,r), or empty
};

/// Mission states, the values of anguilla_msgs MissionStatus_Constants.
enum class MissionState : std::uint8_t {
  kIdle = 0,
  kRunning = 1,
  kPaused = 2,
  kSucceeded = 3,
  kFailed = 4,
  kAborted = 5
};

/// Mission executor status, published on rt/eel/mission/status when it changes.
struct MissionStatusSample {
  std::string mission;
  std::uint32_t step = 0;
  std::string primitive;
  double progress = 0;  ///< of the current step, [0, 1]
  MissionState state = MissionState::kIdle;
  std::string last_error;
  bool operator==(const MissionStatusSample&) const = default;
};

/// A validated teleop command from rt/eel/cmd_vel: planar body velocity of the middle link.
struct VelocityCommand {
  std::int64_t stamp_ns = 0;  ///< DDS source timestamp (Twist has no header)
  double forward = 0;         ///< linear.x, m/s
  double lateral = 0;         ///< linear.y, m/s (sideways/parallel gait)
  double yaw_rate = 0;        ///< angular.z, rad/s
};

/// A validated external pose fix from rt/eel/pose_fix (world frame).
struct PoseFix {
  std::int64_t stamp_ns = 0;
  double x = 0, y = 0, theta = 0;
};

enum class MissionCommandKind : std::uint8_t { kPause = 1, kResume = 2, kAbort = 3 };

/// A validated mission command from rt/eel/mission/command.
struct MissionCommand {
  std::int64_t stamp_ns = 0;
  MissionCommandKind kind = MissionCommandKind::kPause;
  std::string reason;
};

}  // namespace anguilla::bus
