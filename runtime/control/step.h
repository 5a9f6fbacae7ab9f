#pragma once
/// \file
/// Steps: what a mission, `--do` or teleop asks the executor for, and how each one ended.
///
/// Units SI (m, rad, s), world frame (ROS REP 103). Swimming steps are relative to the pose
/// where the step begins: forward towards the head (negative = tail first), turn
/// counter-clockwise positive (|angle| <= pi), parallel towards +y of the middle link's frame
/// (the eel's right: the frame's x axis points to the tail, so the eel faces theta + pi; see
/// eel_parameters.h). Each swims one or more gait periods (eel parameters: the period of the
/// robot's configuration); `periods` unset lets the runtime choose (executor.h).
///
///   StepRequest{StepKind::kForward, 3.0}             // 3 m ahead, periods chosen
///   StepRequest{StepKind::kTurn, M_PI / 2, 4}        // a quarter turn in 4 periods
///   StepRequest{StepKind::kHold, 2.0}                // joints held 2 s, the body glides
///   StepRequest{StepKind::kDrive}                    // teleop: periods from the drive command
///
/// A drive step (teleop) is open-ended: one gait period after another, each period's SE(2)
/// displacement (forward, sideways and turn at once) read from the executor's drive command
/// (Executor::set_drive_command) when that period's gait is planned. It ends when the command
/// is zero at a period's planning time (the joints then hold the shape where the last gait
/// ended) or at once on Executor::halt_drive (joints held where they are, the body glides).

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace anguilla::control {

enum class StepKind { kForward, kTurn, kParallel, kHold, kStop, kDrive };
const char* to_string(StepKind kind);

struct StepRequest {
  StepKind kind = StepKind::kHold;
  double amount = 0.0;  ///< forward/parallel [m], turn [rad], hold [s]; unused for stop, drive
  std::optional<int> periods;
  std::optional<double> timeout;  ///< [s] from the step's start; nullopt = none
  std::string label;              ///< how the user wrote it ("forward:3.0", "mission.lua:7")
};

enum class StepOutcome { kSucceeded, kFailed, kAborted };
const char* to_string(StepOutcome outcome);

using Pose2 = std::array<double, 3>;  ///< x [m], y [m], theta [rad], world frame

/// A simulated fault or disturbance as the executor applied it (Executor::schedule_injection).
struct Injection {
  double t = 0.0;    ///< run time [s] of the control cycle that applied it
  std::string kind;  ///< a fault kind (drivers/sim/fault_injection.h) or "disturb"
  int joint = 0;     ///< 1-based; 0 for a disturbance
};

struct StepResult {
  std::uint64_t id = 0;
  StepRequest request;
  StepOutcome outcome = StepOutcome::kFailed;
  std::string reason;  ///< "" when succeeded
  Pose2 target{}, estimate{};
  std::optional<Pose2> truth;         ///< simulated runs only
  double position_error = 0.0;        ///< [m]: truth-to-target when known, else estimate-to-target
  double heading_error = 0.0;         ///< [rad], wrapped to (-pi, pi]
  int periods = 0;                    ///< gait periods played
  double energy = 0.0;                ///< sum of the played gaits' |alpha|^2 (model units)
  double t_start = 0.0, t_end = 0.0;  ///< run time [s]
  /// The simulated faults and disturbances applied while the step ran, in order.
  std::vector<Injection> injections;
  /// Run time [s] at which the fault that ended the step was detected (a failed step only).
  std::optional<double> fault_detected_at;
};

}  // namespace anguilla::control
