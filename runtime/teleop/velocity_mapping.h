#pragma once
/// \file
/// From a velocity (keys or a DDS Twist) to the executor's per-period displacement.
///
/// A velocity command is held for one gait period of T seconds, so it asks the period for
///   forward  = linear.x T                 [m]   towards the head,
///   sideways = -linear.y T                [m]   towards +y of the middle link's frame (the eel's
///                                               right: linear.y follows ROS, positive to the
///                                               left),
///   turn     = angular.z T                [rad] counter-clockwise.
/// Clamped to what the eel can do: each component's reach is `reach_fraction` of what its
/// primitive's wave does in one period (control::wave_displacement_per_period), and a
/// combination is scaled down as a whole until |f|/F + |s|/S + |r|/R <= 1, so the direction of
/// the command is kept.
///
///   DriveLimits limits{reach, 0.8, 6.283};
///   MappedCommand m = to_drive_command({0.2, 0.0, 0.0}, limits);  // 1.26 m ahead per period

#include "runtime/control/executor.h"

namespace anguilla::teleop {

/// A planar velocity in the eel's head-forward frame (ROS REP 103, as a Twist carries it).
struct Velocity {
  double forward = 0.0;   ///< linear.x [m/s], towards the head
  double left = 0.0;      ///< linear.y [m/s], to the eel's left
  double yaw_rate = 0.0;  ///< angular.z [rad/s], counter-clockwise
  bool zero() const { return forward == 0.0 && left == 0.0 && yaw_rate == 0.0; }
  bool operator==(const Velocity&) const = default;
};

struct DriveLimits {
  control::DriveCommand reach;  ///< the waves' displacement per period (magnitudes, SI)
  double reach_fraction = 0.8;  ///< of `reach` a command may ask for
  double period_s = 6.283185307179586;
  /// The largest speed of each axis alone [m/s, m/s, rad/s].
  Velocity max_velocity() const;
};

struct MappedCommand {
  control::DriveCommand drive;  ///< per period, clamped
  Velocity velocity;            ///< what the clamped command amounts to, per second
  bool clamped = false;         ///< the request was beyond reach and was scaled down
};

/// Throws std::invalid_argument naming the component if one is not finite.
MappedCommand to_drive_command(const Velocity& v, const DriveLimits& limits);

}  // namespace anguilla::teleop
