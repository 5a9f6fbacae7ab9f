#include "runtime/config/robot_config.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <string_view>

#include <fmt/format.h>

#include "runtime/config/robot_config_schema.h"
#include "runtime/config/yaml_reader.h"

namespace anguilla::config {

namespace {

constexpr double kPi = 3.141592653589793;

/// Samples of the control loop per cycle of the gait's highest harmonic, at least.
constexpr double kMinSamplesPerHarmonic = 8.0;

/// Cross-checks report at the first of `paths` the file gives (the key the user wrote); if
/// it gives none, the defaults themselves disagree.
class Checker {
 public:
  Checker(const RobotConfig& c, const ParseState& s) : c_(c), s_(s) {}

  [[noreturn]] void fail(std::initializer_list<std::string_view> paths,
                         const std::string& why) const {
    for (std::string_view p : paths) {
      const auto it = s_.seen.find(std::string(p));
      if (it != s_.seen.end())
        throw config_error(c_.source, it->second.line, std::string(p), why, it->second.echo);
    }
    throw config_error(c_.source, 0, std::string(*paths.begin()), why + " (in the defaults)",
                       "the default");
  }

 private:
  const RobotConfig& c_;
  const ParseState& s_;
};

std::vector<double> resolve_angles(const AngleLimitInput& in, const char* path, int joints,
                                   const RobotConfig& c, const Checker& check) {
  if (in.scalar) return std::vector<double>(static_cast<std::size_t>(joints), in.value);
  if (static_cast<int>(in.list.size()) != joints)
    check.fail({path, "model.links"},
               fmt::format("{} lists {} angles but model.links = {} gives {} joints: list one "
                           "per joint, or one number for all",
                           path, in.list.size(), c.model.n_links, joints));
  return in.list;
}

/// The checks that involve more than one key, run once the whole file is read.
void check_consistency(RobotConfig& c, const ParseState& s) {
  const Checker check(c, s);
  const int links = c.model.n_links;
  const int joints = c.model.shape_dim();
  if (c.model.body_link >= links)
    check.fail({"model.body_link", "model.links"},
               fmt::format("body link {} is not a link of a {}-link chain (0..{}, or -1 for the "
                           "middle one)",
                           c.model.body_link, links, links - 1));

  if (static_cast<int>(c.can.node_ids.size()) != joints)
    check.fail({"can.node_ids", "model.links"},
               fmt::format("can.node_ids lists {} drives but model.links = {} gives {} joints: "
                           "one node id per joint (n_links - 1)",
                           c.can.node_ids.size(), links, joints));
  for (int id : c.can.node_ids)
    if (id == c.can.master_node_id)
      check.fail({"can.master_node_id", "can.node_ids"},
                 fmt::format("master node id {} is also a drive's node id", id));

  c.limits.min_angle = resolve_angles(s.min_angle, "joints.min_angle", joints, c, check);
  c.limits.max_angle = resolve_angles(s.max_angle, "joints.max_angle", joints, c, check);
  const double cpr = c.can.counts_per_radian;
  constexpr double kMaxCounts = std::numeric_limits<std::int32_t>::max();
  for (int j = 0; j < joints; ++j) {
    const double lo = c.limits.min_angle[static_cast<std::size_t>(j)];
    const double hi = c.limits.max_angle[static_cast<std::size_t>(j)];
    if (!(lo < hi))
      check.fail({"joints.min_angle", "joints.max_angle"},
                 fmt::format("joint {}: min_angle {:g} rad must be below max_angle {:g} rad", j + 1,
                             lo, hi));
    for (double a : {lo, hi})
      if (std::abs(std::round(cpr * a)) > kMaxCounts)
        check.fail({"can.counts_per_radian", "joints.max_angle", "joints.min_angle"},
                   fmt::format("joint {} limit {:g} rad is {:.0f} counts at {:g} counts/rad, "
                               "beyond the drives' 32-bit positions (|counts| <= 2147483647)",
                               j + 1, a, std::round(cpr * a), cpr));
  }

  if (!(c.can.heartbeat_timeout_s > c.can.heartbeat_producer_time_s))
    check.fail({"can.heartbeat_timeout_s", "can.heartbeat_producer_time_s"},
               fmt::format("heartbeat timeout {:g} s must exceed the drives' heartbeat period "
                           "can.heartbeat_producer_time_s = {:g} s",
                           c.can.heartbeat_timeout_s, c.can.heartbeat_producer_time_s));
  const double control_period_s = 1.0 / c.control_rate_hz;
  if (!(c.can.drive_heartbeat_consumer_time_s > c.can.master_heartbeat_time_s + control_period_s))
    check.fail(
        {"can.drive_heartbeat_consumer_time_s", "can.master_heartbeat_time_s", "control.rate_hz"},
        fmt::format("the drives' watch on the master, {:g} s, must exceed the master's "
                    "heartbeat period {:g} s plus one control period {:g} s",
                    c.can.drive_heartbeat_consumer_time_s, c.can.master_heartbeat_time_s,
                    control_period_s));

  if (!(c.limits.max_velocity < c.sim.servo.max_velocity))
    check.fail({"joints.max_velocity", "sim.servo.max_velocity"},
               fmt::format("joints.max_velocity {:g} rad/s must stay below the simulated "
                           "drives' own limit sim.servo.max_velocity = {:g} rad/s",
                           c.limits.max_velocity, c.sim.servo.max_velocity));
  const double w_dt = 2.0 * kPi * c.sim.servo.bandwidth_hz * c.sim.servo_period_s;
  if (!(w_dt < 1.0))
    check.fail({"sim.servo.bandwidth_hz", "sim.servo_period_s"},
               fmt::format("2 pi bandwidth x servo period = {:.3g} must be below 1 for a stable "
                           "servo (lower the bandwidth or the servo period)",
                           w_dt));
  const int body_steps = sim::SimulatedJointDriverConfig::servo_steps_for(c.sim.physics_period_s,
                                                                          c.sim.servo_period_s);
  const double ratio = c.sim.physics_period_s / c.sim.servo_period_s;
  if (!(std::abs(ratio - body_steps) <= 1e-9 * ratio))
    check.fail({"sim.physics_period_s", "sim.servo_period_s"},
               fmt::format("physics period {:g} s must be a whole multiple (1 to {} times) of "
                           "the servo period {:g} s",
                           c.sim.physics_period_s,
                           sim::SimulatedJointDriverConfig::kMaxServoStepsPerBodyStep,
                           c.sim.servo_period_s));
  if (!(c.dds.state_rate_hz <= c.control_rate_hz))
    check.fail({"dds.state_rate_hz", "control.rate_hz"},
               fmt::format("state rate {:g} Hz must not exceed control.rate_hz = {:g} Hz",
                           c.dds.state_rate_hz, c.control_rate_hz));
  const double samples = c.control_rate_hz * c.gait.period_s / c.gait.harmonics;
  if (!(samples >= kMinSamplesPerHarmonic))
    check.fail({"gait.harmonics", "gait.period_s", "control.rate_hz"},
               fmt::format("the highest harmonic ({} per {:g} s period) gets {:.3g} control "
                           "samples per cycle at {:g} Hz, fewer than {:g}",
                           c.gait.harmonics, c.gait.period_s, samples, c.control_rate_hz,
                           kMinSamplesPerHarmonic));

  // The checks above cover every rule of the types below; this turns any rule added there
  // later into a ConfigError too, instead of a failure when the runtime starts.
  try {
    c.model.validate();
    c.units.validate();
    c.limits.validate();
  } catch (const std::invalid_argument& e) {
    check.fail({"model", "units", "joints"}, e.what());
  }
  try {
    master_config(c);
  } catch (const std::invalid_argument& e) {
    check.fail({"can", "joints", "control"}, e.what());
  }
  try {
    sim_driver_config(c);
  } catch (const std::invalid_argument& e) {
    check.fail({"sim", "can", "model"}, e.what());
  }
}

/// Reads `text` over `base`; with `every_key`, a key the file leaves out is an error.
RobotConfig parse(const std::string& text, const std::string& source, const RobotConfig& base,
                  bool every_key) {
  RobotConfig c = base;
  c.source = source;
  ParseState state = ParseState::from(base);
  const std::vector<KeySpec> table = robot_key_table(c, state);
  const YAML::Node document = parse_yaml(text, source);
  const int first_line = document.Mark().line >= 0 ? document.Mark().line + 1 : 1;
  read_section(YamlValue(document, "", first_line, source), table, key_paths(table),
               [&](const YamlValue& v) {
                 state.seen[v.path()] = {v.line(), v.echo()};
               });
  if (every_key)
    for (const std::string& path : key_paths(table, true))
      if (!state.seen.count(path))
        throw config_error(source, 0, path, "missing: this file must state every key", "nothing");
  check_consistency(c, state);
  return c;
}

[[noreturn]] void file_error(const std::string& path, const std::string& why) {
  std::error_code ec;
  const std::filesystem::path absolute = std::filesystem::absolute(path, ec);
  throw ConfigError(path, 0, "",
                    fmt::format("{}:0: (file): cannot read: {} (got {})", path, why,
                                ec ? path : absolute.string()));
}

can::Nanoseconds ns(double seconds) { return can::Nanoseconds{to_ns(seconds)}; }

}  // namespace

RobotConfig default_robot_config() {
  static const RobotConfig defaults =
      parse(reel2_yaml(), RobotConfig{}.source, RobotConfig{}, /*every_key=*/true);
  return defaults;
}

RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source) {
  return parse(yaml_text, source, default_robot_config(), /*every_key=*/false);
}

RobotConfig load_robot_config(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (fs::is_directory(status)) file_error(path, "it is a folder, not a file");
  // A pipe or socket would be waited on for ever (issue 10: no hangs); a character device
  // (/dev/stdin, /dev/zero) is read up to the cap below.
  if (fs::exists(status) && !fs::is_regular_file(status) && !fs::is_character_file(status))
    file_error(path, "it is not a regular file (a pipe or socket would be waited on)");
  errno = 0;
  std::ifstream in(path, std::ios::binary);
  if (!in) file_error(path, errno != 0 ? std::strerror(errno) : "cannot open it");
  // At most 1 MiB (REEL II's file has a few KiB): /dev/zero, /dev/urandom or a runaway file
  // would otherwise be read for ever. Read in pieces, so a small file costs a small buffer.
  constexpr std::size_t kMaxConfigBytes = 1 << 20;
  std::string text;
  char piece[1 << 16];
  while (text.size() <= kMaxConfigBytes && in.read(piece, sizeof piece).gcount() > 0)
    text.append(piece, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) file_error(path, "read error");
  if (text.size() > kMaxConfigBytes)
    file_error(path, "it is larger than 1 MiB, not a robot config file");
  return parse_robot_config(text, path);
}

RobotConfig load_robot_config_or_default(const std::string& path) {
  return path.empty() ? default_robot_config() : load_robot_config(path);
}

std::vector<std::string> robot_config_keys() {
  RobotConfig c;
  ParseState s;
  return key_paths(robot_key_table(c, s), /*leaves_only=*/true);
}

std::string expand_home(const std::string& path) {
  if (path.empty() || path[0] != '~') return path;
  if (path.size() > 1 && path[1] != '/')
    throw std::invalid_argument(
        fmt::format("path '{}': only a leading ~ or ~/ is expanded, not ~user", path));
  const char* home = std::getenv("HOME");
  if (home == nullptr || *home == '\0')
    throw std::runtime_error(
        fmt::format("path '{}' starts with ~ but HOME is not set: set HOME or give a path "
                    "without ~",
                    path));
  return std::string(home) + path.substr(1);
}

CacheLocation cache_location(const std::string& cache_dir) {
  auto set = [](const char* variable) -> std::string {
    const char* v = std::getenv(variable);
    return v != nullptr && *v != '\0' ? std::string(v) : std::string();
  };
  if (cache_dir == kDefaultCacheDir) {
    // systemd's CacheDirectory= may list several, separated by ':': the first is ours.
    if (std::string d = set("CACHE_DIRECTORY"); !d.empty())
      return {d.substr(0, d.find(':')) + "/gaits", ""};
    // The XDG spec: a relative XDG_CACHE_HOME is to be ignored.
    if (std::string d = set("XDG_CACHE_HOME"); !d.empty() && d[0] == '/')
      return {d + "/anguilla/gaits", ""};
  }
  if (cache_dir.empty() || cache_dir[0] != '~' || !set("HOME").empty())
    return {expand_home(cache_dir), ""};
  return {"", fmt::format("gait cache: cache.dir '{}' starts with ~ but HOME is not set (nor "
                          "CACHE_DIRECTORY or XDG_CACHE_HOME): gaits are kept in memory only "
                          "for this run",
                          cache_dir)};
}

can::MasterConfig master_config(const RobotConfig& config) {
  can::MasterConfig m = can::MasterConfig::with_nodes(config.can.node_ids);
  for (std::size_t k = 0; k < m.drives.size(); ++k) {
    can::DriveConfig& d = m.drives[k];
    d.scaling.counts_per_radian = config.can.counts_per_radian;
    d.min_position_rad = config.limits.min_angle.at(k);
    d.max_position_rad = config.limits.max_angle.at(k);
  }
  m.control_period = can::Nanoseconds{control_period_ns(config.control_rate_hz)};
  m.heartbeat_producer_time = ns(config.can.heartbeat_producer_time_s);
  m.heartbeat_timeout = ns(config.can.heartbeat_timeout_s);
  m.master_node_id = config.can.master_node_id;
  m.master_heartbeat_time = ns(config.can.master_heartbeat_time_s);
  m.drive_heartbeat_consumer_time = ns(config.can.drive_heartbeat_consumer_time_s);
  m.sdo_timeout = ns(config.can.sdo_timeout_s);
  m.boot_timeout = ns(config.can.boot_timeout_s);
  m.max_joint_velocity = config.limits.max_velocity;
  m.following_error_limit = config.can.following_error_limit_rad;
  m.validate();
  return m;
}

sim::SimulatedJointDriverConfig sim_driver_config(const RobotConfig& config) {
  sim::SimulatedJointDriverConfig s;
  s.node_ids = config.can.node_ids;
  s.scaling.counts_per_radian = config.can.counts_per_radian;
  s.servo = config.sim.servo;
  s.encoder = config.sim.encoder;
  s.body = config.model;
  s.body.drag = config.sim.drag;
  s.body.mu_perp = config.sim.mu_perp;
  s.body.mu_par = config.sim.mu_par;
  s.servo_period = ns(config.sim.servo_period_s);
  s.servo_steps_per_body_step = sim::SimulatedJointDriverConfig::servo_steps_for(
      config.sim.physics_period_s, config.sim.servo_period_s);
  s.seed = config.sim.seed;
  s.seconds_per_unit = config.units.seconds_per_unit;
  s.validate();
  return s;
}

}  // namespace anguilla::config
