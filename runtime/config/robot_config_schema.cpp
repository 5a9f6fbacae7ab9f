#include "runtime/config/robot_config_schema.h"

#include <algorithm>
#include <cctype>
#include <cmath>

#include <fmt/format.h>

#include "drivers/can/canopen_frames.h"
#include "drivers/can/master_config.h"

namespace anguilla::config {

namespace {

constexpr double kPi = 3.141592653589793;

KeySpec number(std::string key, double* out, Range range) {
  return KeySpec::leaf(std::move(key), [=](const YamlValue& v) { *out = v.number(range); });
}

KeySpec integer(std::string key, int* out, int lo, int hi) {
  return KeySpec::leaf(std::move(key),
                       [=](const YamlValue& v) { *out = static_cast<int>(v.integer(lo, hi)); });
}

KeySpec flag(std::string key, bool* out) {
  return KeySpec::leaf(std::move(key), [=](const YamlValue& v) { *out = v.boolean(); });
}

KeySpec drag_law(std::string key, model::DragLaw* out) {
  return KeySpec::leaf(std::move(key), [=](const YamlValue& v) {
    const std::string law = v.text();
    if (law != "linear" && law != "quadratic") v.fail("must be linear or quadratic");
    *out = model::drag_law_from_string(law);
  });
}

/// A time the drives take in whole milliseconds (CiA 301 0x1016, 0x1017): [1, 65535] ms.
KeySpec whole_ms(std::string key, double* out) {
  return KeySpec::leaf(std::move(key), [=](const YamlValue& v) {
    const double s = v.number(closed(0.001, 65.535, "s"));
    const double ms = s * 1e3;
    if (std::abs(ms - std::round(ms)) > 1e-6) v.fail("must be whole milliseconds");
    *out = s;
  });
}

/// [a-z][a-z0-9_]{0,31}: a DDS topic namespace that is also a valid ROS 2 name component.
bool valid_robot_name(const std::string& s) {
  if (s.empty() || s.size() > 32 || !(s[0] >= 'a' && s[0] <= 'z')) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  });
}

/// A Linux network interface name: 1..15 characters (IFNAMSIZ - 1) of [A-Za-z0-9_.-].
bool valid_interface(const std::string& s) {
  if (s.empty() || s.size() > 15) return false;
  return std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
}

/// joints.min_angle / max_angle: one angle for every joint, or a list of them.
KeySpec angle_limit(std::string key, AngleLimitInput* out) {
  return KeySpec::leaf(std::move(key), [=](const YamlValue& v) {
    const Range range = closed(-kPi, kPi, "rad");
    AngleLimitInput in;
    if (v.is_list()) {
      in.scalar = false;
      for (const YamlValue& e : v.list()) in.list.push_back(e.number(range));
      if (in.list.empty()) v.fail("expected one angle, or a list with one per joint");
    } else {
      in.value = v.number(range);
    }
    *out = in;
  });
}

KeySpec node_ids(std::vector<int>* out) {
  return KeySpec::leaf("node_ids", [=](const YamlValue& v) {
    std::vector<int> ids;
    const std::vector<YamlValue> elements = v.list();
    if (elements.empty()) v.fail("expected one node id per joint");
    for (std::size_t k = 0; k < elements.size(); ++k) {
      const int id =
          static_cast<int>(elements[k].integer(can::canopen::kMinNodeId, can::canopen::kMaxNodeId));
      const auto same = std::find(ids.begin(), ids.end(), id);
      if (same != ids.end())
        elements[k].fail(fmt::format("node id {} is given twice (also {}[{}])", id, v.path(),
                                     same - ids.begin()));
      ids.push_back(id);
    }
    *out = ids;
  });
}

}  // namespace

ParseState ParseState::from(const RobotConfig& base) {
  auto input = [](const std::vector<double>& angles) {
    AngleLimitInput in;
    const bool uniform =
        !angles.empty() &&
        std::all_of(angles.begin(), angles.end(), [&](double a) { return a == angles.front(); });
    in.scalar = uniform;
    if (uniform)
      in.value = angles.front();
    else
      in.list = angles;
    return in;
  };
  ParseState s;
  s.min_angle = input(base.limits.min_angle);
  s.max_angle = input(base.limits.max_angle);
  return s;
}

std::int64_t to_ns(double seconds) { return std::llround(seconds * 1e9); }

std::int64_t control_period_ns(double rate_hz) {
  const double exact_ns = 1e9 / rate_hz;
  const std::int64_t ns = std::llround(exact_ns);
  if (std::abs(exact_ns - static_cast<double>(ns)) > 1e-3) return 0;
  try {
    can::interpolation_period(can::Nanoseconds{ns});
  } catch (const std::invalid_argument&) {
    return 0;
  }
  return ns;
}

std::vector<KeySpec> robot_key_table(RobotConfig& c, ParseState& state) {
  using model::kMaxLinks;
  const double big = 1e6;
  return {
      KeySpec::leaf("name",
                    [&c](const YamlValue& v) {
                      const std::string name = v.text();
                      if (!valid_robot_name(name))
                        v.fail(
                            "must match [a-z][a-z0-9_]{0,31} (a lower-case letter, then up to 31 "
                            "lower-case letters, digits or _)");
                      c.name = name;
                    }),
      KeySpec::section("model",
                       {
                           integer("links", &c.model.n_links, 3, kMaxLinks),
                           integer("body_link", &c.model.body_link, -1, kMaxLinks - 1),
                           number("half_length", &c.model.half_length, open_closed(0, 1000)),
                           number("mass", &c.model.mass, open_closed(0, big)),
                           number("inertia", &c.model.inertia, open_closed(0, big)),
                           number("mu_perp", &c.model.mu_perp, closed(0, big)),
                           number("mu_par", &c.model.mu_par, closed(0, big)),
                           drag_law("drag", &c.model.drag),
                       }),
      KeySpec::section(
          "units",
          {
              number("metres_per_unit", &c.units.metres_per_unit, closed(1e-6, big, "m")),
              number("seconds_per_unit", &c.units.seconds_per_unit, closed(1e-6, big, "s")),
              number("kilograms_per_unit", &c.units.kilograms_per_unit, closed(1e-6, big, "kg")),
          }),
      KeySpec::section(
          "joints",
          {
              angle_limit("min_angle", &state.min_angle),
              angle_limit("max_angle", &state.max_angle),
              number("max_velocity", &c.limits.max_velocity, open_closed(0, 100, "rad/s")),
              number("max_acceleration", &c.limits.max_acceleration,
                     open_closed(0, 10000, "rad/s^2")),
          }),
      KeySpec::section(
          "can",
          {
              KeySpec::leaf("interface",
                            [&c](const YamlValue& v) {
                              const std::string name = v.text();
                              if (!valid_interface(name))
                                v.fail(
                                    "must be a network interface name: 1 to 15 of "
                                    "[A-Za-z0-9_.-]");
                              c.can.interface = name;
                            }),
              node_ids(&c.can.node_ids),
              KeySpec::leaf("counts_per_radian",
                            [&c](const YamlValue& v) {
                              const double cpr = v.number();
                              if (!(std::abs(cpr) >= 1.0 && std::abs(cpr) <= 1e9))
                                v.fail(
                                    "|counts_per_radian| must be in [1, 1e9] counts/rad "
                                    "(negative flips a drive's direction)");
                              c.can.counts_per_radian = cpr;
                            }),
              integer("master_node_id", &c.can.master_node_id, can::canopen::kMinNodeId,
                      can::canopen::kMaxNodeId),
              whole_ms("heartbeat_producer_time_s", &c.can.heartbeat_producer_time_s),
              number("heartbeat_timeout_s", &c.can.heartbeat_timeout_s, open_closed(0, 60, "s")),
              number("master_heartbeat_time_s", &c.can.master_heartbeat_time_s,
                     closed(0.001, 10, "s")),
              whole_ms("drive_heartbeat_consumer_time_s", &c.can.drive_heartbeat_consumer_time_s),
              number("following_error_limit_rad", &c.can.following_error_limit_rad,
                     closed(0, kPi, "rad")),
              number("sdo_timeout_s", &c.can.sdo_timeout_s, open_closed(0, 10, "s")),
              number("boot_timeout_s", &c.can.boot_timeout_s, open_closed(0, 60, "s")),
          }),
      KeySpec::section(
          "control",
          {
              KeySpec::leaf("rate_hz",
                            [&c](const YamlValue& v) {
                              const double rate = v.number(closed(10, 2000, "Hz"));
                              if (control_period_ns(rate) == 0)
                                v.fail(fmt::format(
                                    "the period 1 / rate = {:.6g} ms must be m x 10^e s with m "
                                    "in 1..255 and e in -3..-6 (e.g. 100, 125, 200, 250, 400, "
                                    "500, 1000 Hz)",
                                    1e3 / rate));
                              c.control_rate_hz = rate;
                            }),
              number("feedback_timeout_s", &c.feedback_timeout_s, closed(0.001, 10, "s")),
          }),
      KeySpec::section("gait",
                       {
                           number("period_s", &c.gait.period_s, {0.1, 600, true, false, "s"}),
                           integer("harmonics", &c.gait.harmonics, 1, 12),
                       }),
      KeySpec::section("solver",
                       {
                           number("tolerance", &c.solver.tolerance, open_closed(0, 1)),
                           number("time_limit_s", &c.solver.time_limit_s, open_closed(0, 600, "s")),
                           integer("max_jacobians", &c.solver.max_jacobians, 0, 1'000'000),
                       }),
      KeySpec::section(
          "estimator",
          {
              number("pose_process_noise", &c.estimator.pose_process_noise, closed(0, big)),
              number("momentum_process_noise", &c.estimator.momentum_process_noise, closed(0, big)),
              number("joint_angle_std_rad", &c.estimator.joint_angle_std_rad,
                     open_closed(0, 1, "rad")),
              number("fix_position_std_m", &c.estimator.fix_position_std_m,
                     open_closed(0, 100, "m")),
              number("fix_heading_std_rad", &c.estimator.fix_heading_std_rad,
                     open_closed(0, kPi, "rad")),
              number("outlier_gate", &c.estimator.outlier_gate, open_closed(0, big)),
              number("history_s", &c.estimator.history_s, closed(0, 60, "s")),
          }),
      KeySpec::section(
          "tracker",
          {
              number("rate_hz", &c.tracker.rate_hz, closed(0, 1000, "Hz")),
              number("position_std_m", &c.tracker.position_std_m, closed(0, 100, "m")),
              number("heading_std_rad", &c.tracker.heading_std_rad, closed(0, kPi, "rad")),
              number("latency_s", &c.tracker.latency_s, closed(0, 10, "s")),
          }),
      KeySpec::section(
          "supervisor",
          {
              integer("fallback_streak", &c.supervisor.fallback_streak, 0, 1000),
              number("fix_timeout_s", &c.supervisor.fix_timeout_s, closed(0, 3600, "s")),
              integer("deadline_miss_streak", &c.supervisor.deadline_miss_streak, 0, 100000),
          }),
      KeySpec::section(
          "sim",
          {
              drag_law("drag", &c.sim.drag),
              number("mu_perp", &c.sim.mu_perp, closed(0, big)),
              number("mu_par", &c.sim.mu_par, closed(0, big)),
              KeySpec::section(
                  "servo",
                  {
                      number("inertia", &c.sim.servo.inertia, open_closed(0, 1000, "kg m^2")),
                      number("bandwidth_hz", &c.sim.servo.bandwidth_hz, open_closed(0, 1000, "Hz")),
                      number("damping_ratio", &c.sim.servo.damping_ratio, open_closed(0, 10)),
                      number("max_velocity", &c.sim.servo.max_velocity,
                             open_closed(0, 1000, "rad/s")),
                      number("max_torque", &c.sim.servo.max_torque, open_closed(0, big, "N m")),
                  }),
              KeySpec::section(
                  "encoder",
                  {
                      number("noise_std", &c.sim.encoder.noise_std, closed(0, 1, "rad")),
                      number("resolution", &c.sim.encoder.resolution, closed(0, 1, "rad")),
                  }),
              number("servo_period_s", &c.sim.servo_period_s, closed(1e-5, 0.1, "s")),
              number("physics_period_s", &c.sim.physics_period_s, closed(1e-5, 0.1, "s")),
              KeySpec::leaf("seed",
                            [&c](const YamlValue& v) { c.sim.seed = v.unsigned_integer(); }),
          }),
      KeySpec::section(
          "dds",
          {
              integer("domain_id", &c.dds.domain_id, 0, 232),
              flag("network", &c.dds.network),
              number("state_rate_hz", &c.dds.state_rate_hz, open_closed(0, 2000, "Hz")),
          }),
      KeySpec::section(
          "teleop",
          {
              number("deadman_s", &c.teleop.deadman_s, closed(0.05, 60, "s")),
              number("key_deadman_s", &c.teleop.key_deadman_s, closed(0.05, 60, "s")),
              number("reach_fraction", &c.teleop.reach_fraction, open_closed(0, 1, "")),
          }),
      KeySpec::section("cache",
                       {
                           KeySpec::leaf("dir",
                                         [&c](const YamlValue& v) {
                                           const std::string dir = v.text();
                                           if (dir.empty()) v.fail("must be a folder path");
                                           c.cache_dir = dir;
                                         }),
                           flag("enabled", &c.cache_enabled),
                       }),
  };
}

}  // namespace anguilla::config
