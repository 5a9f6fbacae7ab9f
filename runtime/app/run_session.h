#pragma once
/// \file
/// RunSession: everything `anguilla run` (and later `check`, `test`, teleop) wires together,
/// built from the robot's configuration and the command line:
///   joints (simulated in-process, stepped `--fast` or real time; or SocketCAN `--can`),
///   the state estimator, the gait service (solver worker + cache), the executor, the DDS bus
///   (state, odometry, mission status out; pose fixes and mission commands in), the run log,
///   the progress line and Ctrl-C handling.
/// With `--sim` (real time) the simulated tracker's fixes travel over DDS like a camera's;
/// with `--sim --fast` they go straight into the estimator (simulated time runs ahead of the
/// wall clock, so DDS timestamps would be meaningless and the run would not be deterministic).

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "runtime/app/cli_common.h"
#include "runtime/bus/command_subscriber.h"
#include "runtime/bus/participant.h"
#include "runtime/bus/samples.h"
#include "runtime/config/robot_config.h"
#include "runtime/control/executor.h"
#include "runtime/control/step.h"
#include "runtime/gait/gait_service.h"

namespace anguilla::app {

struct RunSessionOptions {
  bool sim = false;           ///< --sim (the default when --can is not given)
  bool fast = false;          ///< --fast: stepped simulation, as fast as the CPU allows
  std::string can_interface;  ///< --can IFACE
  bool robot = false;         ///< --robot: --can with the robot file's can.interface
  std::string state_dir;      ///< --state-dir (safety_state_file.h; "" = $STATE_DIRECTORY)
  std::string config_path;    ///< --config FILE ("" = REEL II's built-in file)
  std::string name;           ///< --name (overrides the config's)
  bool open_loop = false;
  bool no_cache = false;
  std::optional<double> fixes_hz;  ///< --fixes HZ (sim tracker rate; 0 = none)
  std::string log_path;
  double log_rate_hz = 10.0;
  std::string plot_path;
  std::optional<std::uint64_t> seed;
  bool no_dds = false;
  bus::ParticipantOptions participant;
  bool quiet = false;  ///< no progress line
  /// --fault KIND:JOINT@SECONDS (simulated driver only; kinds: drivers/sim/fault_injection.h)
  std::vector<std::string> faults;
  /// The command, for the DDS participant's name ("anguilla <program> <robot>").
  std::string program = "run";
};

/// What a command built on the session (teleop) adds to it. Each is optional; the observers
/// run on the control thread and must only queue, on_cmd_vel on the DDS listener thread.
struct RunSessionHooks {
  std::function<void(const bus::VelocityCommand&)> on_cmd_vel;  ///< validated rt/<name>/cmd_vel
  /// Validated rt/<name>/mission/command; when set, it replaces the default (the executor's
  /// pause, resume, abort), e.g. to pause a mission engine instead.
  std::function<void(const bus::MissionCommand&)> on_mission_command;
  std::function<void(const control::CycleSample&)> on_cycle;
  std::function<void(const control::PeriodEvent&)> on_period;
  std::function<void(const control::StepResult&)> on_step_end;
};

/// One drive as the control loop last saw it (a snapshot taken at most 10 times a second).
struct DriveHealth {
  std::string state;  ///< CiA 402 power state, or the node's phase before the first statusword
  double position = 0.0, setpoint = 0.0;  ///< [rad]
  bool heartbeat_lost = false;
  int missed_syncs = 0;
};

struct SessionHealth {
  std::vector<DriveHealth> drives;
  bool dds = false;
  int dds_peers = 0;                        ///< other participants on the domain
  std::vector<bus::InboundCounts> inbound;  ///< cmd_vel, pose_fix, mission command
  gait::GaitServiceStats gaits;
  std::string last_fault;  ///< "" if none
  std::string mode;        ///< "sim", "sim fast", "can IFACE"
};

/// Adds the shared options of `anguilla run` (and friends) to `cmd`; numbers are parsed
/// strictly (cli_common.h: NaN, inf, trailing junk and out-of-range values are refused).
void add_session_options(CLI::App* cmd, RunSessionOptions& options);
/// Checks the output files (--log, --plot and the command's own `outputs`) up front
/// (cli_common.h check_output_path), before any work: a run must not end in an error about a
/// file it could have refused at once; and that none of them is --config, one of the
/// command's `inputs` (the mission) or another output (check_files_apart).
void check_session_outputs(const RunSessionOptions& options,
                           const std::vector<NamedFile>& inputs = {},
                           const std::vector<NamedFile>& outputs = {});

class RunSession {
 public:
  /// Loads the configuration, opens the joints and the bus, brings the drives up. Throws with
  /// a one-line message naming the offending value on bad input.
  explicit RunSession(const RunSessionOptions& options, RunSessionHooks hooks = {});
  ~RunSession();

  /// Runs the steps in order; returns the exit code (0: every step succeeded). Writes the
  /// summary event and the plot.
  int run_steps(const std::vector<control::StepRequest>& steps);

  /// Writes the summary event ("outcome": succeeded | failed | aborted), closes the log and
  /// draws the plot. run_steps() calls it; a mission run calls it at its end.
  void finish(const std::string& outcome, std::size_t steps, int succeeded);
  /// Publishes a mission status on rt/<name>/mission/status (if the bus is on) when it changed.
  void publish_status(const bus::MissionStatusSample& status);
  /// Appends an event to the run log (if any); any thread.
  void log_event(const nlohmann::json& event);

  control::Executor& executor();
  const config::RobotConfig& config() const;
  /// Drives, DDS peers and inbound counts, solver counts (any thread).
  SessionHealth health() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace anguilla::app
