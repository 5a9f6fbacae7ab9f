// The robot configuration: REEL II's embedded file equals the struct defaults, a user file
// overrides only its keys, every class of bad value is refused with file, line and key, and
// the CAN master's and the simulated driver's configurations follow from it.
#include "runtime/config/robot_config.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <set>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include "drivers/sim/in_process_joints.h"

namespace anguilla::config {
namespace {

using namespace std::chrono_literals;

constexpr double kCountsPerRadian = 65536.0 / (2.0 * M_PI);

/// Every field of two configurations, each named on failure.
void expect_same(const RobotConfig& a, const RobotConfig& e) {
  EXPECT_EQ(a.name, e.name);
  EXPECT_EQ(a.model.n_links, e.model.n_links);
  EXPECT_EQ(a.model.body_link, e.model.body_link);
  EXPECT_EQ(a.model.half_length, e.model.half_length);
  EXPECT_EQ(a.model.mass, e.model.mass);
  EXPECT_EQ(a.model.inertia, e.model.inertia);
  EXPECT_EQ(a.model.mu_perp, e.model.mu_perp);
  EXPECT_EQ(a.model.mu_par, e.model.mu_par);
  EXPECT_EQ(a.model.drag, e.model.drag);
  EXPECT_EQ(a.units.metres_per_unit, e.units.metres_per_unit);
  EXPECT_EQ(a.units.seconds_per_unit, e.units.seconds_per_unit);
  EXPECT_EQ(a.units.kilograms_per_unit, e.units.kilograms_per_unit);
  EXPECT_EQ(a.limits.min_angle, e.limits.min_angle);
  EXPECT_EQ(a.limits.max_angle, e.limits.max_angle);
  EXPECT_EQ(a.limits.max_velocity, e.limits.max_velocity);
  EXPECT_EQ(a.limits.max_acceleration, e.limits.max_acceleration);
  EXPECT_EQ(a.can.interface, e.can.interface);
  EXPECT_EQ(a.can.node_ids, e.can.node_ids);
  EXPECT_EQ(a.can.counts_per_radian, e.can.counts_per_radian);
  EXPECT_EQ(a.can.master_node_id, e.can.master_node_id);
  EXPECT_EQ(a.can.heartbeat_producer_time_s, e.can.heartbeat_producer_time_s);
  EXPECT_EQ(a.can.heartbeat_timeout_s, e.can.heartbeat_timeout_s);
  EXPECT_EQ(a.can.master_heartbeat_time_s, e.can.master_heartbeat_time_s);
  EXPECT_EQ(a.can.drive_heartbeat_consumer_time_s, e.can.drive_heartbeat_consumer_time_s);
  EXPECT_EQ(a.can.following_error_limit_rad, e.can.following_error_limit_rad);
  EXPECT_EQ(a.can.sdo_timeout_s, e.can.sdo_timeout_s);
  EXPECT_EQ(a.can.boot_timeout_s, e.can.boot_timeout_s);
  EXPECT_EQ(a.control_rate_hz, e.control_rate_hz);
  EXPECT_EQ(a.feedback_timeout_s, e.feedback_timeout_s);
  EXPECT_EQ(a.gait.period_s, e.gait.period_s);
  EXPECT_EQ(a.gait.harmonics, e.gait.harmonics);
  EXPECT_EQ(a.solver.tolerance, e.solver.tolerance);
  EXPECT_EQ(a.solver.time_limit_s, e.solver.time_limit_s);
  EXPECT_EQ(a.solver.max_jacobians, e.solver.max_jacobians);
  EXPECT_EQ(a.estimator.pose_process_noise, e.estimator.pose_process_noise);
  EXPECT_EQ(a.estimator.momentum_process_noise, e.estimator.momentum_process_noise);
  EXPECT_EQ(a.estimator.joint_angle_std_rad, e.estimator.joint_angle_std_rad);
  EXPECT_EQ(a.estimator.fix_position_std_m, e.estimator.fix_position_std_m);
  EXPECT_EQ(a.estimator.fix_heading_std_rad, e.estimator.fix_heading_std_rad);
  EXPECT_EQ(a.estimator.outlier_gate, e.estimator.outlier_gate);
  EXPECT_EQ(a.estimator.history_s, e.estimator.history_s);
  EXPECT_EQ(a.tracker.rate_hz, e.tracker.rate_hz);
  EXPECT_EQ(a.supervisor.fallback_streak, e.supervisor.fallback_streak);
  EXPECT_EQ(a.supervisor.fix_timeout_s, e.supervisor.fix_timeout_s);
  EXPECT_EQ(a.supervisor.deadline_miss_streak, e.supervisor.deadline_miss_streak);
  EXPECT_EQ(a.tracker.position_std_m, e.tracker.position_std_m);
  EXPECT_EQ(a.tracker.heading_std_rad, e.tracker.heading_std_rad);
  EXPECT_EQ(a.tracker.latency_s, e.tracker.latency_s);
  EXPECT_EQ(a.sim.drag, e.sim.drag);
  EXPECT_EQ(a.sim.mu_perp, e.sim.mu_perp);
  EXPECT_EQ(a.sim.mu_par, e.sim.mu_par);
  EXPECT_EQ(a.sim.servo.inertia, e.sim.servo.inertia);
  EXPECT_EQ(a.sim.servo.bandwidth_hz, e.sim.servo.bandwidth_hz);
  EXPECT_EQ(a.sim.servo.damping_ratio, e.sim.servo.damping_ratio);
  EXPECT_EQ(a.sim.servo.max_velocity, e.sim.servo.max_velocity);
  EXPECT_EQ(a.sim.servo.max_torque, e.sim.servo.max_torque);
  EXPECT_EQ(a.sim.encoder.noise_std, e.sim.encoder.noise_std);
  EXPECT_EQ(a.sim.encoder.resolution, e.sim.encoder.resolution);
  EXPECT_EQ(a.sim.servo_period_s, e.sim.servo_period_s);
  EXPECT_EQ(a.sim.seed, e.sim.seed);
  EXPECT_EQ(a.dds.domain_id, e.dds.domain_id);
  EXPECT_EQ(a.dds.network, e.dds.network);
  EXPECT_EQ(a.dds.state_rate_hz, e.dds.state_rate_hz);
  EXPECT_EQ(a.teleop.deadman_s, e.teleop.deadman_s);
  EXPECT_EQ(a.teleop.key_deadman_s, e.teleop.key_deadman_s);
  EXPECT_EQ(a.teleop.reach_fraction, e.teleop.reach_fraction);
  EXPECT_EQ(a.cache_dir, e.cache_dir);
  EXPECT_EQ(a.cache_enabled, e.cache_enabled);
}

TEST(RobotConfig, EmbeddedFileEqualsTheStructDefaultsFieldByField) {
  const RobotConfig defaults = default_robot_config();
  expect_same(defaults, RobotConfig{});
  EXPECT_EQ(defaults.source, "reel2.yaml (built in)");
  // The paper's values, stated independently of the struct.
  EXPECT_EQ(defaults.name, "eel");
  EXPECT_EQ(defaults.model.n_links, 5);
  EXPECT_EQ(defaults.gait.period_s, 2.0 * M_PI);
  EXPECT_EQ(defaults.can.counts_per_radian, kCountsPerRadian);
  EXPECT_EQ(defaults.units.metres_per_unit, 1.0);
  EXPECT_EQ(defaults.units.seconds_per_unit, 1.0);
  EXPECT_EQ(defaults.model_period(), 2.0 * M_PI);
}

TEST(RobotConfig, EmbeddedFileStatesEveryKey) {
  const YAML::Node root = YAML::Load(reel2_yaml());
  const std::vector<std::string> keys = robot_config_keys();
  EXPECT_EQ(std::set<std::string>(keys.begin(), keys.end()).size(), keys.size());
  EXPECT_GE(keys.size(), 60u);
  for (const std::string& path : keys) {
    YAML::Node node = root;
    std::size_t begin = 0;
    while (true) {
      const std::size_t dot = path.find('.', begin);
      node.reset(node[path.substr(begin, dot - begin)]);
      if (dot == std::string::npos || !node.IsDefined()) break;
      begin = dot + 1;
    }
    EXPECT_TRUE(node.IsDefined() && !node.IsNull()) << path << " is missing from reel2.yaml";
  }
}

TEST(RobotConfig, UserFileOverridesOnlyItsKeys) {
  const RobotConfig got = parse_robot_config(
      "# my robot\n"
      "name: mini\n"
      "control:\n"
      "  rate_hz: 500\n"
      "can: {interface: vcan0, node_ids: [11, 12, 13, 14], master_node_id: 0x7E}\n"
      "units: {metres_per_unit: 0.05, seconds_per_unit: 0.5}\n",
      "mini.yaml");
  RobotConfig expected = default_robot_config();
  expected.name = "mini";
  expected.control_rate_hz = 500.0;
  expected.can.interface = "vcan0";
  expected.can.node_ids = {11, 12, 13, 14};
  expected.can.master_node_id = 126;
  expected.units.metres_per_unit = 0.05;
  expected.units.seconds_per_unit = 0.5;
  expect_same(got, expected);
  EXPECT_EQ(got.source, "mini.yaml");
  EXPECT_EQ(got.topic_prefix() + "state", "rt/mini/state");
  EXPECT_DOUBLE_EQ(got.model_period(), 2.0 * M_PI / 0.5);
}

TEST(RobotConfig, EmptyFileIsReel2) {
  expect_same(parse_robot_config("# nothing but a comment\n", "empty.yaml"), RobotConfig{});
}

TEST(RobotConfig, ScalarAngleLimitsCoverEveryJointOfAnotherChain) {
  const RobotConfig c =
      parse_robot_config("model: {links: 7}\ncan: {node_ids: [1, 2, 3, 4, 5, 6]}\n", "seven.yaml");
  EXPECT_EQ(c.limits.min_angle, std::vector<double>(6, -1.4));
  EXPECT_EQ(c.limits.max_angle, std::vector<double>(6, 1.4));
  EXPECT_EQ(master_config(c).drives.size(), 6u);
}

TEST(RobotConfig, PerJointAngleListsReachTheDrives) {
  const RobotConfig c = parse_robot_config(
      "joints:\n  min_angle: [-1.0, -1.1, -1.2, -1.3]\n  max_angle: 0.9\n", "lists.yaml");
  const can::MasterConfig m = master_config(c);
  const std::vector<double> lo{-1.0, -1.1, -1.2, -1.3};
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(m.drives[k].min_position_rad, lo[k]);
    EXPECT_EQ(m.drives[k].max_position_rad, 0.9);
  }
}

// --- every class of bad value: file, line, key, why and the value echoed ----------------

struct BadCase {
  std::string name;
  std::string yaml;
  int line;
  std::string key;         ///< "" for syntax errors ("(yaml)" in the message)
  std::string why;         ///< a part of the reason
  std::string got;         ///< the echoed value
  std::string shown = {};  ///< the key as the message shows it, if not `key`
};

/// gtest names a failing case by this instead of its bytes.
void PrintTo(const BadCase& c, std::ostream* os) { *os << c.name; }

class BadConfig : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadConfig, IsRefusedWithFileLineAndKey) {
  const BadCase& c = GetParam();
  try {
    parse_robot_config(c.yaml, "bad.yaml");
    FAIL() << "accepted:\n" << c.yaml;
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_EQ(e.file(), "bad.yaml");
    EXPECT_EQ(e.line(), c.line) << what;
    EXPECT_EQ(e.key(), c.key) << what;
    const std::string head = fmt::format("bad.yaml:{}: {}: ", c.line,
                                         !c.shown.empty() ? c.shown
                                         : c.key.empty()  ? "(yaml)"
                                                          : c.key);
    EXPECT_EQ(what.substr(0, head.size()), head) << what;
    EXPECT_NE(what.find(c.why), std::string::npos) << what;
    const std::string tail = " (got " + c.got + ")";
    ASSERT_GE(what.size(), tail.size()) << what;
    EXPECT_EQ(what.substr(what.size() - tail.size()), tail) << what;
  }
}

const std::string kPreamble = "# a user's file\n\nname: mine   # a comment\n";  // 3 lines

INSTANTIATE_TEST_SUITE_P(
    Rejected, BadConfig,
    ::testing::Values(
        BadCase{"UnknownKey", kPreamble + "control:\n  rate: 200\n", 5, "control.rate",
                "unknown key; did you mean control.rate_hz?", "200"},
        BadCase{"UnknownKeyInAnotherSection", "rate_hz: 200\n", 1, "rate_hz",
                "did you mean control.rate_hz?", "200"},
        BadCase{"UnknownKeyPrefersItsSection", "dds:\n  rate_hz: 50\n", 2, "dds.rate_hz",
                "did you mean dds.state_rate_hz?", "50"},
        BadCase{"UnknownSection", "modle:\n  links: 5\n", 1, "modle", "did you mean model?",
                "{links: 5}"},
        BadCase{"UnknownNestedKey", "sim:\n  servo:\n    bandwith_hz: 10\n", 3,
                "sim.servo.bandwith_hz", "did you mean sim.servo.bandwidth_hz?", "10"},
        BadCase{"DuplicateKey", "gait:\n  harmonics: 5\n  harmonics: 6\n", 3, "gait.harmonics",
                "given twice (first on line 2)", "6"},
        BadCase{"WrongTypeTextForNumber", kPreamble + "control:\n  rate_hz: fast\n", 5,
                "control.rate_hz", "expected a number", "fast"},
        BadCase{"WrongTypeQuotedNumber", "gait:\n  harmonics: \"5\"\n", 2, "gait.harmonics",
                "expected an integer, got quoted text", "\"5\""},
        BadCase{"WrongTypeListForSection", "sim:\n  servo: [1, 2]\n", 2, "sim.servo",
                "expected a section (a map of keys), got a list", "[1, 2]"},
        BadCase{"WrongTypeMapForNumber", "solver:\n  tolerance: {a: 1}\n", 2, "solver.tolerance",
                "expected a number, got a map", "{a: 1}"},
        BadCase{"WrongTypeNumberForList", "can:\n  node_ids: 1\n", 2, "can.node_ids",
                "expected a list, got a single value", "1"},
        BadCase{"WrongTypeListForText", "name: [eel]\n", 1, "name", "expected text, got a list",
                "[eel]"},
        BadCase{"WrongTypeFraction", "model:\n  links: 5.5\n", 2, "model.links",
                "expected an integer (no fraction)", "5.5"},
        BadCase{"WrongTypeYesForBool", "dds:\n  network: yes\n", 2, "dds.network",
                "expected true or false", "yes"},
        BadCase{"WrongTypeTopLevelList", "- 1\n- 2\n", 1, "",
                "expected a section (a map of keys), got a list", "[1, 2]", "(top level)"},
        BadCase{"NanYaml", "solver:\n  tolerance: .nan\n", 2, "solver.tolerance",
                "must be a finite number", ".nan"},
        BadCase{"NanPlain", "model:\n  mass: nan\n", 2, "model.mass", "must be a finite number",
                "nan"},
        BadCase{"Inf", "gait:\n  period_s: .inf\n", 2, "gait.period_s", "must be a finite number",
                ".inf"},
        BadCase{"NegativeInfInAList", "joints:\n  min_angle: [-1, -1, -.inf, -1]\n", 2,
                "joints.min_angle[2]", "must be a finite number", "-.inf"},
        BadCase{"OutOfRangeLow", "control:\n  rate_hz: 0\n", 2, "control.rate_hz",
                "must be in [10, 2000] Hz", "0"},
        BadCase{"OutOfRangeHigh", "gait:\n  harmonics: 13\n", 2, "gait.harmonics",
                "must be an integer in 1..12", "13"},
        BadCase{"OutOfRangeOpenEnd", "gait:\n  period_s: 0.1\n", 2, "gait.period_s",
                "must be in (0.1, 600] s", "0.1"},
        BadCase{"OutOfRangeLinks", "model:\n  links: 13\n", 2, "model.links",
                "must be an integer in 3..12", "13"},
        BadCase{"OutOfRangeAngle", "joints:\n  max_angle: 3.2\n", 2, "joints.max_angle",
                "must be in [-3.14159, 3.14159] rad", "3.2"},
        BadCase{"OutOfRangeNegativeSeed", "sim:\n  seed: -1\n", 2, "sim.seed",
                "must be an integer in 0..2^64-1", "-1"},
        BadCase{"RateWithoutInterpolationPeriod", "control:\n  rate_hz: 300\n", 2,
                "control.rate_hz", "must be m x 10^e s", "300"},
        BadCase{"BadNameUpperCase", "name: Eel-2\n", 1, "name", "must match [a-z][a-z0-9_]{0,31}",
                "Eel-2"},
        BadCase{"BadNameTooLong", "name: " + std::string(33, 'e') + "\n", 1, "name", "must match",
                std::string(33, 'e')},
        BadCase{"BadInterface", "can:\n  interface: \"can 0\"\n", 2, "can.interface",
                "network interface name", "\"can 0\""},
        BadCase{"BadDragLaw", "sim:\n  drag: cubic\n", 2, "sim.drag", "must be linear or quadratic",
                "cubic"},
        BadCase{"NullCacheDir", "cache:\n  dir: ~\n", 2, "cache.dir", "a bare ~: quote it", "null"},
        BadCase{"DuplicateNode", "can:\n  node_ids:\n    - 1\n    - 2\n    - 2\n    - 4\n", 5,
                "can.node_ids[2]", "node id 2 is given twice (also can.node_ids[1])", "2"},
        BadCase{"NodeIdOutOfRange", "can: {node_ids: [1, 2, 3, 128]}\n", 1, "can.node_ids[3]",
                "must be an integer in 1..127", "128"},
        BadCase{"NodeCountNotJoints", "can:\n  node_ids: [1, 2, 3]\n", 2, "can.node_ids",
                "lists 3 drives but model.links = 5 gives 4 joints", "[1, 2, 3]"},
        BadCase{"LinksWithoutNodes", "model:\n  links: 7\n", 2, "model.links",
                "lists 4 drives but model.links = 7 gives 6 joints", "7"},
        BadCase{"MasterIdIsADrive", "can:\n  master_node_id: 3\n", 2, "can.master_node_id",
                "master node id 3 is also a drive's node id", "3"},
        BadCase{"JointListLength", "joints:\n  max_angle: [1, 1, 1]\n", 2, "joints.max_angle",
                "lists 3 angles but model.links = 5 gives 4 joints", "[1, 1, 1]"},
        BadCase{"JointRangeEmpty", "joints:\n  min_angle: 0.5\n  max_angle: 0.5\n", 2,
                "joints.min_angle", "joint 1: min_angle 0.5 rad must be below max_angle", "0.5"},
        BadCase{"JointLimitsBeyondDriveCounts",
                "can:\n  counts_per_radian: 1.0e9\njoints:\n  max_angle: 3.0\n", 2,
                "can.counts_per_radian", "beyond the drives' 32-bit positions", "1.0e9"},
        BadCase{"HeartbeatNotWholeMs", "can:\n  heartbeat_producer_time_s: 0.0505\n", 2,
                "can.heartbeat_producer_time_s", "must be whole milliseconds", "0.0505"},
        BadCase{"HeartbeatTimeoutBelowProducer", "can:\n  heartbeat_timeout_s: 0.05\n", 2,
                "can.heartbeat_timeout_s", "must exceed the drives' heartbeat period", "0.05"},
        BadCase{"MasterWatchTooShort",
                "control:\n  rate_hz: 10\ncan:\n  drive_heartbeat_consumer_time_s: 0.15\n", 4,
                "can.drive_heartbeat_consumer_time_s", "plus one control period", "0.15"},
        BadCase{"FeedbackTimeoutOutOfRange", "control:\n  feedback_timeout_s: 0\n", 2,
                "control.feedback_timeout_s", "must be in [0.001, 10] s", "0"},
        BadCase{"JointSpeedAboveSimDrives", "joints:\n  max_velocity: 3.0\n", 2,
                "joints.max_velocity", "below the simulated drives' own limit", "3.0"},
        BadCase{"UnstableSimServo", "sim:\n  servo_period_s: 0.02\n", 2, "sim.servo_period_s",
                "must be below 1 for a stable servo", "0.02"},
        BadCase{"PhysicsNotAServoMultiple", "sim:\n  physics_period_s: 0.0015\n", 2,
                "sim.physics_period_s",
                "must be a whole multiple (1 to 1000 times) of the servo period", "0.0015"},
        BadCase{"PhysicsTooManyServoSteps",
                "sim:\n  servo_period_s: 0.00001\n  physics_period_s: 0.1\n", 3,
                "sim.physics_period_s", "(1 to 1000 times)", "0.1"},
        BadCase{"PhysicsPeriodOutOfRange", "sim:\n  physics_period_s: 1\n", 2,
                "sim.physics_period_s", "must be in [1e-05, 0.1] s", "1"},
        BadCase{"NumberTooSmallForADouble", "sim:\n  physics_period_s: 1e-400\n", 2,
                "sim.physics_period_s", "is too small for a double", "1e-400"},
        BadCase{"NumberTooLargeForADouble", "sim:\n  physics_period_s: 1e400\n", 2,
                "sim.physics_period_s", "must be a finite number", "1e400"},
        BadCase{"StateFasterThanControl", "dds:\n  state_rate_hz: 500\n", 2, "dds.state_rate_hz",
                "must not exceed control.rate_hz = 200 Hz", "500"},
        BadCase{"DeadmanZero", "teleop:\n  deadman_s: 0\n", 2, "teleop.deadman_s",
                "must be in [0.05, 60] s", "0"},
        BadCase{"KeyDeadmanNan", "teleop:\n  key_deadman_s: .nan\n", 2, "teleop.key_deadman_s",
                "must be a finite number", ".nan"},
        BadCase{"BodyLinkOutsideChain", "model:\n  body_link: 7\n", 2, "model.body_link",
                "body link 7 is not a link of a 5-link chain", "7"},
        BadCase{"TooFewSamplesPerHarmonic",
                "control: {rate_hz: 10}\ndds: {state_rate_hz: 10}\n"
                "gait: {period_s: 1.0, harmonics: 12}\n",
                3, "gait.harmonics", "fewer than 8", "12"},
        BadCase{"LongValueIsCut", "name: " + std::string(100, 'x') + "\n", 1, "name", "must match",
                std::string(57, 'x') + "..."},
        BadCase{"SyntaxError", kPreamble + "can:\n  node_ids: [1, 2\nsim: {}\n", 6, "",
                "YAML syntax error: end of sequence flow not found", "sim: {}"},
        BadCase{"SyntaxErrorBadIndent", "a: 1\n  b: 2\n", 2, "", "YAML syntax error", "b: 2"},
        BadCase{"TwoDocuments", "name: a\n---\nname: b\n", 3, "", "expected one YAML document",
                "name: b"}),
    [](const ::testing::TestParamInfo<BadCase>& info) { return info.param.name; });

// --- files -------------------------------------------------------------------------------

class ConfigFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           fmt::format("robot_config_test_{}", ::testing::UnitTest::GetInstance()->random_seed());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_;
};

TEST_F(ConfigFile, LoadsAFileAndNamesItInErrors) {
  const std::string good = write("good.yaml", "gait:\n  harmonics: 3\n");
  const RobotConfig c = load_robot_config(good);
  EXPECT_EQ(c.gait.harmonics, 3);
  EXPECT_EQ(c.source, good);
  EXPECT_EQ(load_robot_config_or_default(good).gait.harmonics, 3);
  EXPECT_EQ(load_robot_config_or_default("").gait.harmonics, 5);

  const std::string bad = write("bad.yaml", "# comment\ngait:\n  harmonics: 0\n");
  try {
    load_robot_config(bad);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              bad + ":3: gait.harmonics: must be an integer in 1..12 (got 0)");
  }
}

TEST_F(ConfigFile, MissingFileOrFolderNamesThePath) {
  const std::string missing = (dir_ / "nope.yaml").string();
  try {
    load_robot_config(missing);
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()),
              missing + ":0: (file): cannot read: No such file or directory (got " + missing + ")");
    EXPECT_EQ(e.line(), 0);
    EXPECT_EQ(e.key(), "");
  }
  try {
    load_robot_config(dir_.string());
    FAIL() << "accepted a folder";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("it is a folder, not a file"), std::string::npos);
  }
}

// A file without end (/dev/zero) or far too large is refused after 1 MiB, not read for ever.
TEST_F(ConfigFile, EndlessOrHugeFilesAreRefusedNotReadForEver) {
  const std::string big = (dir_ / "big.yaml").string();
  {
    std::ofstream out(big);
    out << "name: eel\n" << std::string((1 << 20) + 10, '#') << "\n";
  }
  for (const std::string& path : {std::string("/dev/zero"), big}) {
    try {
      load_robot_config(path);
      FAIL() << "accepted " << path;
    } catch (const ConfigError& e) {
      EXPECT_EQ(
          std::string(e.what()).find(path + ":0: (file): cannot read: it is larger than 1 MiB"), 0u)
          << e.what();
    }
  }
  // Just under the cap: read and parsed (a comment line of 1 MiB - 100 bytes).
  {
    std::ofstream out(big, std::ios::trunc);
    out << "name: eel2\n#" << std::string((1 << 20) - 100, 'x') << "\n";
  }
  EXPECT_EQ(load_robot_config(big).name, "eel2");
  // A pipe nobody writes to is refused at once, not waited on.
  const std::string fifo = (dir_ / "robot.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  try {
    load_robot_config(fifo);
    FAIL() << "accepted " << fifo;
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file"), std::string::npos) << e.what();
  }
}

// --- the CAN master and the simulated driver ------------------------------------------------

TEST(MasterConfigFromRobot, DefaultsValidateAndCarryTheLimits) {
  const RobotConfig c = default_robot_config();
  const can::MasterConfig m = master_config(c);
  EXPECT_NO_THROW(m.validate());
  ASSERT_EQ(m.drives.size(), 4u);
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(m.drives[k].node_id, static_cast<int>(k) + 1);
    EXPECT_EQ(m.drives[k].scaling.counts_per_radian, kCountsPerRadian);
    EXPECT_EQ(m.drives[k].min_position_rad, -1.4);
    EXPECT_EQ(m.drives[k].max_position_rad, 1.4);
    // 0x607D:02 = round(1.4 rad x 65536 / 2 pi) = round(14602.53) counts.
    bool found = false;
    for (const can::StartupWrite& w : can::startup_writes(m, static_cast<int>(k)))
      if (w.address.index == 0x607D && w.address.subindex == 2) {
        EXPECT_EQ(static_cast<std::int32_t>(w.value), 14603);
        found = true;
      }
    EXPECT_TRUE(found);
  }
  EXPECT_EQ(m.max_joint_velocity, 2.5);
  EXPECT_EQ(m.control_period, 5ms);  // 1 / 200 Hz
  EXPECT_EQ(m.heartbeat_producer_time, 50ms);
  EXPECT_EQ(m.heartbeat_timeout, 150ms);
  EXPECT_EQ(m.master_node_id, 127);
  EXPECT_EQ(m.master_heartbeat_time, 50ms);
  EXPECT_EQ(m.drive_heartbeat_consumer_time, 200ms);
  EXPECT_EQ(m.sdo_timeout, 100ms);
  EXPECT_EQ(m.boot_timeout, 3s);
  EXPECT_EQ(m.following_error_limit, 0.3);
}

TEST(MasterConfigFromRobot, ControlPeriodIsOneOverTheRate) {
  for (const auto& [rate, period] : std::vector<std::pair<double, can::Nanoseconds>>{
           {10.0, 100ms}, {125.0, 8ms}, {400.0, 2500us}, {2000.0, 500us}}) {
    const RobotConfig c = parse_robot_config(
        fmt::format("control: {{rate_hz: {}}}\ndds: {{state_rate_hz: 10}}\n", rate), "rate.yaml");
    EXPECT_EQ(master_config(c).control_period, period) << rate << " Hz";
  }
}

TEST(SimDriverConfigFromRobot, MatchesTheMasterAndThePlantSection) {
  const RobotConfig c = parse_robot_config(
      "can: {node_ids: [21, 22, 23, 24], counts_per_radian: -5000}\n"
      "sim: {drag: linear, mu_perp: 9.0, mu_par: 0.9, seed: 18446744073709551615,\n"
      "      servo: {bandwidth_hz: 20}, encoder: {noise_std: 0.001}, servo_period_s: 0.0005}\n"
      "model: {mass: 2.0}\n",
      "plant.yaml");
  const can::MasterConfig m = master_config(c);
  const sim::SimulatedJointDriverConfig s = sim_driver_config(c);
  ASSERT_EQ(s.node_ids.size(), m.drives.size());
  for (std::size_t k = 0; k < m.drives.size(); ++k) EXPECT_EQ(s.node_ids[k], m.drives[k].node_id);
  EXPECT_EQ(s.scaling.counts_per_radian, m.drives[0].scaling.counts_per_radian);
  EXPECT_EQ(s.scaling.counts_per_radian, -5000.0);
  EXPECT_EQ(s.body.drag, model::DragLaw::kLinear);
  EXPECT_EQ(s.body.mu_perp, 9.0);
  EXPECT_EQ(s.body.mu_par, 0.9);
  EXPECT_EQ(s.body.mass, 2.0);
  EXPECT_EQ(c.model.mu_perp, 18.0);  // the planning model keeps its own coefficients
  EXPECT_EQ(s.servo.bandwidth_hz, 20.0);
  EXPECT_EQ(s.servo.max_velocity, 3.0);
  EXPECT_EQ(s.encoder.noise_std, 0.001);
  EXPECT_EQ(s.servo_period, 500us);
  EXPECT_EQ(s.seed, 18446744073709551615ull);

  // The default plant is REEL II with quadratic drag, as drivers/sim's own default.
  const sim::SimulatedJointDriverConfig d = sim_driver_config(default_robot_config());
  const model::EelParameters plant = sim::default_plant_parameters();
  EXPECT_EQ(d.body.drag, plant.drag);
  EXPECT_EQ(d.body.mu_perp, plant.mu_perp);
  EXPECT_EQ(d.body.n_links, plant.n_links);
  EXPECT_EQ(d.servo_period, 1ms);
}

TEST(SimDriverConfigFromRobot, MasterBringsTheConfiguredDrivesUp) {
  const RobotConfig c = parse_robot_config(
      "can: {node_ids: [8, 9, 10, 11], counts_per_radian: -20000}\njoints: {max_angle: 1.2}\n",
      "bus.yaml");
  sim::InProcessJointsConfig setup;
  setup.master = master_config(c);
  setup.sim = sim_driver_config(c);
  sim::InProcessJoints joints(setup);
  ASSERT_TRUE(joints.bring_up());
  for (std::size_t k = 0; k < 4; ++k) {
    EXPECT_EQ(joints.sim.drive(k).node(), c.can.node_ids[k]);
    // The drive got the limits [-1.4, 1.2] rad in its counts at -20000 counts/rad, ordered
    // low to high (the negative scaling swaps them): 1.2 -> -24000, -1.4 -> 28000.
    const auto& od = joints.sim.drive(k).object_dictionary();
    EXPECT_EQ(static_cast<std::int32_t>(od.get(0x607D, 1)), -24000);
    EXPECT_EQ(static_cast<std::int32_t>(od.get(0x607D, 2)), 28000);
  }
}

TEST(ExpandHome, ReplacesALeadingTildeWithHome) {
  const char* saved = std::getenv("HOME");
  const std::optional<std::string> home = saved ? std::optional<std::string>(saved) : std::nullopt;
  setenv("HOME", "/home/op", 1);
  EXPECT_EQ(expand_home("~/.cache/anguilla/gaits"), "/home/op/.cache/anguilla/gaits");
  EXPECT_EQ(expand_home("~"), "/home/op");
  EXPECT_EQ(expand_home("/var/cache/x"), "/var/cache/x");
  EXPECT_EQ(expand_home("rel/~/x"), "rel/~/x");
  EXPECT_THROW(expand_home("~bob/x"), std::invalid_argument);
  unsetenv("HOME");
  try {
    expand_home("~/x");
    ADD_FAILURE() << "expanded without HOME";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("HOME is not set"), std::string::npos) << e.what();
  }
  if (home) setenv("HOME", home->c_str(), 1);
}

}  // namespace
}  // namespace anguilla::config
