#pragma once
/// \file
/// Plain C++ samples at the bus's API: the controller and estimator never see DDS types.
/// Time stamps are bus time (runtime/bus/bus_time.h: ns since the Unix epoch, system clock).
/// Frames: the world frame is the bus's `world_frame` ("world"); body quantities are in the
/// middle link's body frame (x along the link, y to its left). Units: m, rad, s.
/// Topic names below are for robot <name> (ParticipantOptions::robot_name, default "eel").

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace anguilla::bus {

/// The estimator's reduced state z = (g, p, r), shape rate and body velocity, published on
/// rt/<name>/pose, rt/<name>/joint_states, rt/<name>/state, rt/<name>/odom and rt/tf.
///
/// The body velocity xi = (vx, vy, omega) is the velocity of the middle link's frame
/// relative to the world, expressed in the middle link's own body frame (x along the link,
/// y to its left): vx, vy in m/s, omega = d(theta)/dt in rad/s. It is what rt/<name>/odom
/// carries as its twist (in base_link = the middle link).
///
///   bus::EelStateSample s;
///   s.stamp_ns = bus::now_ns();
///   s.x = 0.4; s.y = -0.1; s.theta = 0.3;          // m, m, rad (world frame)
///   s.vx = 0.05; s.omega = 0.02;                   // m/s, rad/s (body frame)
///   s.body_velocity_covariance = {1e-4, 0, 0,  0, 1e-4, 0,  0, 0, 1e-3};
///   publisher.publish_state(std::move(s));
struct EelStateSample {
  std::int64_t stamp_ns = 0;
  double x = 0, y = 0, theta = 0;      ///< pose g of the middle link in the world frame
  double px = 0, py = 0, ptheta = 0;   ///< body momentum p, middle link's body frame
  std::vector<double> shape;           ///< r = (phi1, phi2, phi4, phi5), rad
  std::vector<double> shape_velocity;  ///< rdot, rad/s, same order
  /// Row-major (6+n)^2 of (x, y, theta, px, py, ptheta, r) for n = shape.size(), or empty
  /// (not estimated). Its (x, y, theta) block is the odometry's pose covariance.
  std::vector<double> covariance;
  double vx = 0, vy = 0;  ///< body velocity of the middle link, its body frame, m/s
  double omega = 0;       ///< yaw rate of the middle link, rad/s
  /// Row-major 3x3 covariance of (vx, vy, omega), (m/s)^2, m/s rad/s, (rad/s)^2; all zero
  /// when not estimated (ROS's "unknown").
  std::array<double, 9> body_velocity_covariance{};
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

/// The safety supervisor's state for rt/<name>/safety (runtime/control/supervisor.h).
struct SafetyStatusSample {
  std::uint8_t state = 0;  ///< SafetyStatus_Constants: OK 0, DEGRADED 1, STOPPED 2
  std::vector<std::string> reasons;
  double since = 0;  ///< run time [s] the state was entered
  std::uint32_t stops = 0, recoveries = 0;
  bool recovering = false;
  bool operator==(const SafetyStatusSample&) const = default;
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

enum class MissionCommandKind : std::uint8_t { kPause = 1, kResume = 2, kAbort = 3, kRecover = 4 };

/// A validated mission command from rt/eel/mission/command.
struct MissionCommand {
  std::int64_t stamp_ns = 0;
  MissionCommandKind kind = MissionCommandKind::kPause;
  std::string reason;
};

}  // namespace anguilla::bus
