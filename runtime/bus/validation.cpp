#include "runtime/bus/validation.h"

#include <cmath>
#include <optional>

#include <fmt/format.h>

#include "runtime/bus/bus_time.h"

namespace anguilla::bus {

namespace {

std::optional<Rejection> check_finite(std::string_view field, double value) {
  if (std::isfinite(value)) return std::nullopt;
  return Rejection{RejectReason::kNotFinite, fmt::format("{} = {}", field, value)};
}

std::optional<Rejection> check_bound(std::string_view field, double value, double bound,
                                     std::string_view unit) {
  if (std::abs(value) <= bound) return std::nullopt;
  return Rejection{RejectReason::kOutOfRange, fmt::format("{} = {} {} (|{}| must be <= {})", field,
                                                          value, unit, field, bound)};
}

std::optional<Rejection> check_stamp(std::int64_t stamp_ns, std::int64_t now_ns, double max_age_s,
                                     double max_future_s) {
  if (stamp_ns == 0) return Rejection{RejectReason::kStale, "stamp is zero (unset)"};
  const double age_s = static_cast<double>(now_ns - stamp_ns) * 1e-9;
  if (age_s > max_age_s) {
    return Rejection{RejectReason::kStale,
                     fmt::format("stamp {:.3f} s old (max {:.3f} s)", age_s, max_age_s)};
  }
  if (-age_s > max_future_s) {
    return Rejection{
        RejectReason::kFromFuture,
        fmt::format("stamp {:.3f} s ahead of now (max {:.3f} s)", -age_s, max_future_s)};
  }
  return std::nullopt;
}

// builtin_interfaces Time_ requires 0 <= nanosec < 1e9; to_ns would otherwise add up to
// 4.29 s, and a stale stamp could pass as fresh.
std::optional<Rejection> check_stamp_fields(std::string_view field, const TimeMsg& stamp) {
  if (stamp.nanosec() < 1'000'000'000u) return std::nullopt;
  return Rejection{RejectReason::kOutOfRange,
                   fmt::format("{}.nanosec = {} (must be < 1000000000)", field, stamp.nanosec())};
}

// Strings are bounded so that a huge one neither reaches the controller nor the log.
std::optional<Rejection> check_length(std::string_view field, const std::string& value,
                                      std::size_t max_bytes) {
  if (value.size() <= max_bytes) return std::nullopt;
  return Rejection{RejectReason::kOutOfRange,
                   fmt::format("{} is {} bytes long (max {})", field, value.size(), max_bytes)};
}

// The first failing check, if any.
template <typename... Checks>
std::optional<Rejection> first(Checks&&... checks) {
  std::optional<Rejection> out;
  ((out = out ? out : std::forward<Checks>(checks)), ...);
  return out;
}

}  // namespace

std::string_view to_string(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNotFinite:
      return "not_finite";
    case RejectReason::kOutOfRange:
      return "out_of_range";
    case RejectReason::kStale:
      return "stale";
    case RejectReason::kFromFuture:
      return "from_future";
    case RejectReason::kWrongFrame:
      return "wrong_frame";
    case RejectReason::kUnknownCommand:
      return "unknown_command";
    case RejectReason::kMalformed:
      return "malformed";
    case RejectReason::kOutOfOrder:
      return "out_of_order";
  }
  return "?";
}

Validated<VelocityCommand> validate_cmd_vel(const geometry_msgs::msg::dds_::Twist_& msg,
                                            std::int64_t source_stamp_ns, std::int64_t now_ns,
                                            const ValidationLimits& limits) {
  const auto& v = msg.linear();
  const auto& w = msg.angular();
  // Every number finite first, so a NaN is reported as such and not as out of range.
  if (auto r = first(check_finite("linear.x", v.x()), check_finite("linear.y", v.y()),
                     check_finite("linear.z", v.z()), check_finite("angular.x", w.x()),
                     check_finite("angular.y", w.y()), check_finite("angular.z", w.z()))) {
    return *r;
  }
  if (auto r = first(check_bound("linear.x", v.x(), limits.max_linear_speed, "m/s"),
                     check_bound("linear.y", v.y(), limits.max_linear_speed, "m/s"),
                     check_bound("angular.z", w.z(), limits.max_yaw_rate, "rad/s"),
                     check_bound("linear.z", v.z(), limits.max_off_plane, "m/s"),
                     check_bound("angular.x", w.x(), limits.max_off_plane, "rad/s"),
                     check_bound("angular.y", w.y(), limits.max_off_plane, "rad/s"))) {
    return *r;
  }
  if (auto r =
          check_stamp(source_stamp_ns, now_ns, limits.max_cmd_vel_age_s, limits.max_future_s)) {
    return *r;
  }
  return VelocityCommand{source_stamp_ns, v.x(), v.y(), w.z()};
}

Validated<PoseFix> validate_pose_fix(const geometry_msgs::msg::dds_::PoseStamped_& msg,
                                     std::int64_t now_ns, const ValidationLimits& limits,
                                     std::int64_t last_accepted_stamp_ns) {
  const auto& p = msg.pose().position();
  const auto& q = msg.pose().orientation();
  if (auto r = first(
          check_finite("pose.position.x", p.x()), check_finite("pose.position.y", p.y()),
          check_finite("pose.position.z", p.z()), check_finite("pose.orientation.x", q.x()),
          check_finite("pose.orientation.y", q.y()), check_finite("pose.orientation.z", q.z()),
          check_finite("pose.orientation.w", q.w()))) {
    return *r;
  }
  const double norm = std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w());
  if (auto r = first(
          check_bound("pose.position.x", p.x(), limits.max_position, "m"),
          check_bound("pose.position.y", p.y(), limits.max_position, "m"),
          check_bound("pose.position.z", p.z(), limits.max_height, "m"),
          check_bound("|pose.orientation| - 1", norm - 1.0, limits.quaternion_norm_tolerance, ""),
          check_bound("pose.orientation.x", q.x(), limits.max_tilt, ""),
          check_bound("pose.orientation.y", q.y(), limits.max_tilt, ""),
          check_length("header.frame_id", msg.header().frame_id(), limits.max_string_bytes),
          check_stamp_fields("header.stamp", msg.header().stamp()))) {
    return *r;
  }
  if (msg.header().frame_id() != limits.world_frame) {
    return Rejection{RejectReason::kWrongFrame,
                     fmt::format("header.frame_id = '{}' (expected '{}')", msg.header().frame_id(),
                                 limits.world_frame)};
  }
  const std::int64_t stamp = to_ns(msg.header().stamp());
  if (auto r = check_stamp(stamp, now_ns, limits.max_pose_fix_age_s, limits.max_future_s)) {
    return *r;
  }
  if (stamp < last_accepted_stamp_ns) {
    return Rejection{RejectReason::kOutOfOrder,
                     fmt::format("stamp {:.3f} s older than the last accepted fix's",
                                 static_cast<double>(last_accepted_stamp_ns - stamp) * 1e-9)};
  }
  const double theta = std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()),
                                  1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
  return PoseFix{stamp, p.x(), p.y(), theta};
}

Validated<MissionCommand> validate_mission_command(
    const anguilla_msgs::msg::dds_::MissionCommand_& msg, std::int64_t now_ns,
    const ValidationLimits& limits) {
  namespace constants = anguilla_msgs::msg::MissionCommand_Constants;
  const std::uint8_t code = msg.command();
  if (code != constants::PAUSE && code != constants::RESUME && code != constants::ABORT &&
      code != constants::RECOVER) {
    return Rejection{
        RejectReason::kUnknownCommand,
        fmt::format("command = {} (expected PAUSE={}, RESUME={}, ABORT={}, RECOVER={})", code,
                    constants::PAUSE, constants::RESUME, constants::ABORT, constants::RECOVER)};
  }
  if (auto r =
          first(check_length("header.frame_id", msg.header().frame_id(), limits.max_string_bytes),
                check_length("reason", msg.reason(), limits.max_string_bytes),
                check_stamp_fields("header.stamp", msg.header().stamp()))) {
    return *r;
  }
  const std::int64_t stamp = to_ns(msg.header().stamp());
  if (auto r = check_stamp(stamp, now_ns, limits.max_mission_command_age_s, limits.max_future_s)) {
    return *r;
  }
  return MissionCommand{stamp, static_cast<MissionCommandKind>(code), msg.reason()};
}

}  // namespace anguilla::bus
