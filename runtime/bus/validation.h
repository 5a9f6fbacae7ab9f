#pragma once
/// \file
/// Validation of incoming samples, before anything reaches the controller.
///
/// Each validate_* turns a DDS sample into a plain sample (runtime/bus/samples.h) or a
/// Rejection naming the reason and the offending value, e.g.
///   {kNotFinite, "linear.x = nan"}, {kStale, "stamp 1.250 s old (max 0.500 s)"}.
/// Checks, in order: every number finite; values in range (limits below), strings no longer
/// than max_string_bytes, header.stamp.nanosec < 1e9; frame; time stamp neither older than
/// the topic's max age nor ahead of `now` by more than max_future_s; pose fixes also not
/// older than the last accepted fix.
/// Twist has no header: its age is taken from the DDS source timestamp of the sample.
/// Time stamps are bus time (ns since the Unix epoch, runtime/bus/bus_time.h).

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "idl/anguilla_msgs.h"
#include "idl/geometry_msgs.h"
#include "runtime/bus/samples.h"

namespace anguilla::bus {

enum class RejectReason {
  kNotFinite,       ///< NaN or infinity in a number
  kOutOfRange,      ///< finite but outside the limits (speed, position, quaternion norm...)
  kStale,           ///< time stamp older than the topic's max age (or zero)
  kFromFuture,      ///< time stamp ahead of now by more than max_future_s
  kWrongFrame,      ///< header.frame_id is not the expected frame
  kUnknownCommand,  ///< a command code that is not one of the constants
  kMalformed,       ///< payload that does not deserialize (counted by the type support)
  kOutOfOrder,      ///< time stamp older than the last accepted sample's (pose fixes)
};
inline constexpr int kRejectReasonCount = 8;

std::string_view to_string(RejectReason reason);

struct Rejection {
  RejectReason reason;
  std::string detail;  ///< names the field and its value
};

template <typename T>
using Validated = std::variant<T, Rejection>;

/// Limits on incoming values. Defaults suit REEL II in a tank (about 1 m long).
struct ValidationLimits {
  double max_linear_speed = 2.0;            ///< m/s, |linear.x| and |linear.y| of cmd_vel
  double max_yaw_rate = 4.0;                ///< rad/s, |angular.z| of cmd_vel
  double max_off_plane = 1e-6;              ///< |linear.z|, |angular.x|, |angular.y| of cmd_vel: a
                                            ///< planar eel cannot follow them, so they must be zero
  double max_position = 1000.0;             ///< m, |x|, |y|, |z| of a pose fix
  double max_height = 10.0;                 ///< m, |z| of a pose fix (the eel swims in a plane)
  double quaternion_norm_tolerance = 1e-3;  ///< | |q| - 1 | of a pose fix
  double max_tilt = 0.1;                    ///< |q.x|, |q.y| of a pose fix (rotation about z only)
  double max_cmd_vel_age_s = 0.5;           ///< older teleop commands are stale
  double max_pose_fix_age_s = 0.5;
  double max_mission_command_age_s = 5.0;
  double max_future_s = 0.1;           ///< tolerated clock skew between hosts
  std::size_t max_string_bytes = 256;  ///< header.frame_id, mission command reason (UTF-8 bytes)
  std::string world_frame = "world";   ///< the frame pose fixes must be expressed in
};

Validated<VelocityCommand> validate_cmd_vel(const geometry_msgs::msg::dds_::Twist_& msg,
                                            std::int64_t source_stamp_ns, std::int64_t now_ns,
                                            const ValidationLimits& limits);

/// theta = yaw of the orientation, atan2(2 (w z + x y), 1 - 2 (y^2 + z^2)).
/// `last_accepted_stamp_ns` is the stamp of the last fix accepted on this topic (0: none yet);
/// an older fix is rejected as kOutOfOrder (a fix with the same stamp passes: a tracker may
/// resend).
Validated<PoseFix> validate_pose_fix(const geometry_msgs::msg::dds_::PoseStamped_& msg,
                                     std::int64_t now_ns, const ValidationLimits& limits,
                                     std::int64_t last_accepted_stamp_ns = 0);

Validated<MissionCommand> validate_mission_command(
    const anguilla_msgs::msg::dds_::MissionCommand_& msg, std::int64_t now_ns,
    const ValidationLimits& limits);

}  // namespace anguilla::bus
