#pragma once
/// \file
/// The table of every key of a robot file (internal to runtime/config): for each key its
/// type, its range and the RobotConfig field it fills. The ranges here are the ones listed
/// in robots/reel2.yaml's comments. Checks that need two keys (one node id per joint, limits
/// within the drives' counts, heartbeat timing) run after the whole file is read, in
/// robot_config.cpp.
///
/// Example:
///   RobotConfig config = default_robot_config();
///   ParseState state = ParseState::from(config);
///   std::vector<KeySpec> keys = robot_key_table(config, state);
///   read_section(root, keys, key_paths(keys), record);   // yaml_reader.h

#include <map>
#include <string>
#include <vector>

#include "runtime/config/robot_config.h"
#include "runtime/config/yaml_reader.h"

namespace anguilla::config {

/// `joints.min_angle` / `joints.max_angle` as written: one number for every joint, or a list.
/// Kept apart until the file is read, because model.links (the joint count) may come later.
struct AngleLimitInput {
  bool scalar = true;
  double value = 0.0;        ///< scalar: every joint [rad]
  std::vector<double> list;  ///< otherwise: per joint [rad]
};

/// What a parse collects besides the RobotConfig.
struct ParseState {
  AngleLimitInput min_angle;
  AngleLimitInput max_angle;
  /// Every key path the file gave (sections too), with its line and value as written.
  struct Seen {
    int line = 0;
    std::string echo;
  };
  std::map<std::string, Seen> seen;

  /// The angle inputs of `base` (a list whose entries are all equal reads as one number, so
  /// a file that changes model.links alone keeps REEL II's limits for every joint).
  static ParseState from(const RobotConfig& base);
};

/// The key table of a robot file, reading into `config` and `state` (both must outlive it).
std::vector<KeySpec> robot_key_table(RobotConfig& config, ParseState& state);

/// The control period 1 / rate in ns if it is a valid CiA 402 interpolation period
/// (m x 10^e s, m 1..255, e -3..-6), else 0.
std::int64_t control_period_ns(double rate_hz);

/// Seconds -> nanoseconds, rounded to the nearest.
std::int64_t to_ns(double seconds);

}  // namespace anguilla::config
