#pragma once
/// \file
/// The robot's configuration: one YAML file (yaml-cpp) describing a robot, checked on load.
/// REEL II's file (runtime/config/robots/reel2.yaml) ships with the project, is embedded in
/// the binary and is the default; `--config FILE` loads another.
///
/// Every value is checked on load: an unknown key, a wrong type, a missing required key or a
/// value out of range throws ConfigError, whose message reads
///   "<file>:<line>: <key.path>: <why> (got <value>)"
/// e.g. "robot.yaml:14: control.rate_hz: must be in [10, 2000] Hz (got 0)".
/// The value is echoed as written, cut to 60 characters. An unknown key names the nearest
/// known one ("did you mean control.rate_hz?"). Values that must agree are checked together
/// (one node id per joint, joint angle limits within the drives' 32-bit positions, heartbeat
/// timing, ...): the message names the key of the pair that the file gives. Two messages have
/// no key: a YAML syntax error, "<file>:<line>: (yaml): <why> (got <that line>)", and a file
/// that cannot be read, "<file>:0: (file): cannot read: <reason> (got <path>)"; key() is ""
/// for both (and for a file that is not a map of sections, shown as "(top level)").
/// The ranges are listed beside each key in robots/reel2.yaml.
/// Keys left out take REEL II's defaults (the struct defaults below, which equal the embedded
/// file's values: tests/unit/config checks it), so a user's file lists only what differs.
///
/// Units: the YAML file states lengths, times and rates in SI (m, s, rad, Hz) except the
/// `model` section, which is in the nondimensional model's own units, and `units`, which
/// says what one model unit is in SI (runtime/model/units.h).
///
/// Example:
///   RobotConfig config = load_robot_config("robots/mine.yaml");   // or default_robot_config()
///   can::MasterConfig master = master_config(config);
///   sim::SimulatedJointDriverConfig sim = sim_driver_config(config);

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "drivers/can/master_config.h"
#include "drivers/sim/simulated_joint_driver.h"
#include "runtime/model/eel_parameters.h"
#include "runtime/model/joint_limits.h"
#include "runtime/model/units.h"

namespace anguilla::config {

/// A bad configuration value; what() is "<file>:<line>: <key>: <why> (got <value>)".
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, int line, std::string key, const std::string& what)
      : std::runtime_error(what), file_(std::move(file)), line_(line), key_(std::move(key)) {}
  const std::string& file() const { return file_; }
  int line() const { return line_; }  ///< 1-based; 0 if unknown
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

/// `can`: the CiA 402 drives and the master's supervision timing (drivers/can/master_config.h
/// documents each; times here in SI seconds).
struct CanSection {
  std::string interface = "can0";         ///< `can.interface`
  std::vector<int> node_ids{1, 2, 3, 4};  ///< joint k is driven by node_ids[k], 1..127, unique
  double counts_per_radian = 65536.0 / (2.0 * 3.141592653589793);  ///< every drive
  int master_node_id = 0x7F;
  double heartbeat_producer_time_s = 0.05;  ///< each drive's heartbeat period, whole ms
  double heartbeat_timeout_s = 0.15;
  double master_heartbeat_time_s = 0.05;  ///< the master's own heartbeat period
  double drive_heartbeat_consumer_time_s = 0.2;
  double following_error_limit_rad = 0.3;
  double sdo_timeout_s = 0.1;   ///< per expedited SDO transfer
  double boot_timeout_s = 3.0;  ///< from start() to every drive's boot-up
};

/// `gait`: the truncated Fourier series of the joint velocities.
struct GaitSection {
  double period_s = 6.283185307179586;  ///< gait period T in SI seconds (REEL II: 2 pi s)
  int harmonics = 5;                    ///< F, 1..12
};

/// `solver`: the basis solver's stopping rules.
struct SolverSection {
  double tolerance = 1e-6;    ///< terminal error to reach (model units), (0, 1]
  double time_limit_s = 2.0;  ///< wall-clock cap per solve, (0, 600]; real-time runs only
  /// Work cap per solve in end-state Jacobians (gait::SolveOptions::max_jacobians), 0..1e6,
  /// 0 = none. Stepped runs (--fast, check, test) cap solves by it alone, so that they give
  /// the same gaits on any host; real-time runs by it and time_limit_s.
  int max_jacobians = 2000;
};

/// Noise densities of the estimator (state_estimator.h), in model units.
struct EstimatorSection {
  double pose_process_noise = 1e-4;      ///< position/heading random walk per unit time
  double momentum_process_noise = 1e-2;  ///< momentum random walk per unit time
  double fix_position_std_m = 0.02;      ///< expected pose-fix noise (SI)
  double fix_heading_std_rad = 0.02;
  double joint_angle_std_rad = 1e-3;  ///< measured joint angle noise [rad]
  double outlier_gate = 16.27;        ///< chi-square (3 dof) Mahalanobis gate, p = 0.001
  double history_s = 2.0;             ///< how late a fix may be and still be applied (SI)
};

/// The simulated tracker of `--sim` (a video camera looking at the tank).
struct TrackerSection {
  double rate_hz = 5.0;          ///< 0 = no fixes
  double position_std_m = 0.02;  ///< noise on x, y
  double heading_std_rad = 0.02;
  double latency_s = 0.1;  ///< a fix stamped t arrives at t + latency
};

/// The safety supervisor's thresholds (runtime/control/supervisor.h).
struct SupervisorSection {
  int fallback_streak = 3;        ///< solver fallbacks in a row -> DEGRADED; 0 = never
  double fix_timeout_s = 2.0;     ///< no pose fix for longer -> DEGRADED; 0 = never
  int deadline_miss_streak = 10;  ///< late control cycles in a row -> STOPPED; 0 = never
};

/// The simulated joint driver of `--sim` and `anguilla sim`.
struct SimSection {
  model::DragLaw drag = model::DragLaw::kQuadratic;  ///< the plant's drag law
  double mu_perp = 18.0;
  double mu_par = 1.8;
  sim::ServoParameters servo;
  sim::EncoderModel encoder;
  double servo_period_s = 0.001;
  /// The body's integration step: a whole multiple of servo_period_s.
  double physics_period_s = 0.005;
  std::uint64_t seed = 1;
};

/// `dds`: the DDS bus.
struct DdsSection {
  int domain_id = 0;     ///< 0..232; the command line and ROS_DOMAIN_ID may override
  bool network = false;  ///< true = reach other hosts (profile anguilla_network)
  double state_rate_hz = 100.0;
};

/// `teleop`: `anguilla teleop` (runtime/teleop).
struct TeleopSection {
  /// DDS cmd_vel: no accepted command for this long [s] while moving means stop (as on space).
  double deadman_s = 0.5;
  /// Keys: the same for key presses; longer than a terminal's key-repeat delay (250-660 ms).
  double key_deadman_s = 1.0;
  /// Commands are clamped to this fraction of what each primitive's wave does in one period.
  double reach_fraction = 0.8;
};

/// A whole robot file. `source` is not a key: it names where the values came from.
struct RobotConfig {
  std::string name = "eel";  ///< topic namespace (rt/<name>/state); [a-z][a-z0-9_]*
  std::string source = "reel2.yaml (built in)";  ///< where it was loaded from, for messages
  model::EelParameters model;                    ///< `model`: links, body_link, half_length,
                                                 ///< mass, inertia, mu_perp, mu_par, drag
  model::Units units;                            ///< `units`
  model::JointLimits limits = model::JointLimits::uniform(4, 1.4, 2.5, 20.0);  ///< `joints`
  CanSection can;
  double control_rate_hz = 200.0;  ///< `control.rate_hz`, [10, 2000]; also the CiA 402 SYNC
  /// `control.feedback_timeout_s`, [0.001, 10]: a drive whose feedback (TPDO1) has answered no
  /// SYNC for this long (never fewer than two SYNCs) is silent: the run quick-stops every drive.
  double feedback_timeout_s = 0.05;
  GaitSection gait;
  SolverSection solver;
  EstimatorSection estimator;
  TrackerSection tracker;
  SupervisorSection supervisor;
  SimSection sim;
  DdsSection dds;
  TeleopSection teleop;
  std::string cache_dir = "~/.cache/anguilla/gaits";  ///< `cache.dir`; cache_location()
  bool cache_enabled = true;                          ///< `cache.enabled`

  /// The DDS topic namespace "rt/<name>/", e.g. topic_prefix() + "state" == "rt/eel/state".
  std::string topic_prefix() const { return "rt/" + name + "/"; }
  /// Gait period in model time units (gait.period_s / units.seconds_per_unit).
  double model_period() const { return units.time_from_si(gait.period_s); }
};

/// REEL II's embedded file, parsed once (it must state every key; a missing one is a
/// ConfigError at its path, so the file stays the single source of the defaults).
RobotConfig default_robot_config();
/// Loads and checks a file; keys it leaves out keep default_robot_config()'s values.
/// Throws ConfigError (file, line, key, why); an unreadable file names its path.
RobotConfig load_robot_config(const std::string& path);
/// What a `--config FILE` option means: default_robot_config() if `path` is empty, else
/// load_robot_config(path). Example: `RobotConfig c = load_robot_config_or_default(opt);`
RobotConfig load_robot_config_or_default(const std::string& path);
/// Parses YAML text (`source` names it in messages) over default_robot_config();
/// throws ConfigError.
RobotConfig parse_robot_config(const std::string& yaml_text, const std::string& source);
/// The embedded REEL II YAML text (for `anguilla config --print` and tests).
const std::string& reel2_yaml();
/// Every key a robot file may hold, as dotted paths in file order ("name", "model.links",
/// ..., "cache.enabled"); sections themselves are not listed.
std::vector<std::string> robot_config_keys();

/// `path` with a leading "~" (alone or followed by "/") replaced by $HOME, e.g.
/// expand_home("~/.cache/anguilla/gaits") == "/home/op/.cache/anguilla/gaits"; other paths are
/// returned unchanged. Throws std::runtime_error naming the path if HOME is unset or empty,
/// std::invalid_argument for "~user/..." (not supported).
std::string expand_home(const std::string& path);

/// Where the gait cache lives, and why not where the file says when it cannot: the robot
/// file's `cache.dir` with "~" expanded; for the default (`~/.cache/anguilla/gaits`), systemd's
/// $CACHE_DIRECTORY (CacheDirectory=anguilla: /var/cache/anguilla) comes first, then
/// $XDG_CACHE_HOME, then $HOME. With none of them set, `directory` is empty (the cache is kept
/// in memory only) and `warning` says why; the cache itself warns the same way when the folder
/// cannot be created or written.
struct CacheLocation {
  std::string directory;
  std::string warning;  ///< "" when the cache is where it was asked for
};
CacheLocation cache_location(const std::string& cache_dir);
inline constexpr const char* kDefaultCacheDir = "~/.cache/anguilla/gaits";

/// The CiA 402 master's configuration from the robot's: drive k = node_ids[k] with
/// counts_per_radian and position limits [joints.min_angle[k], joints.max_angle[k]],
/// control_period = 1 / control.rate_hz, max_joint_velocity = joints.max_velocity, the heartbeat
/// timing, timeouts and following-error limit of `can`. Validated (throws
/// std::invalid_argument; never for a config that passed loading).
can::MasterConfig master_config(const RobotConfig& config);
/// The simulated joint driver's options from the robot's (node ids and scaling matching the
/// master, servo, encoder, servo period, seed, the plant: `model` with the `sim` drag law and
/// coefficients). Validated like master_config().
sim::SimulatedJointDriverConfig sim_driver_config(const RobotConfig& config);

}  // namespace anguilla::config
