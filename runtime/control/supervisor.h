#pragma once
/// \file
/// Supervisor: the safety state of a running robot, OK / DEGRADED / STOPPED, each with its
/// reasons. The executor owns one and reports every change (the run log's "safety" event,
/// rt/<name>/safety on DDS, the teleop screen).
///
///   STOPPED   every drive quick-stopped; the executor takes no step until an operator's
///             explicit recovery (teleop key, `anguilla recover`, the DDS mission command
///             RECOVER) reset the drives' faults and re-enabled them through CiA 402.
///             Entered on: drive fault, EMCY, heartbeat loss, bus-off, master stall, a drive
///             silent for control.feedback_timeout_s, a streak of control-loop deadline misses,
///             estimator divergence (NaN, covariance blow-up), a setpoint outside the limits,
///             an operator's quick stop. Each is acted on within one control period.
///   DEGRADED  the loop goes on, worse: the solver fell back (nearest cached gait or the wave)
///             several periods in a row, or pose fixes are missing for longer than configured
///             (the estimate dead-reckons). Clears by itself when the cause does.
///   OK        none of the above.
///
/// The class is plain logic (no clock, no threads): the executor calls it from its control
/// thread with run time t. Thresholds come from the robot file's `supervisor` section.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace anguilla::control {

enum class SafetyState : std::uint8_t { kOk = 0, kDegraded = 1, kStopped = 2 };
const char* to_string(SafetyState state);

struct SafetyStatus {
  SafetyState state = SafetyState::kOk;
  /// Why the state is what it is: the stop reasons when STOPPED (oldest first), else the
  /// active degradations; empty when OK.
  std::vector<std::string> reasons;
  double since = 0.0;       ///< run time [s] the state was entered
  std::uint64_t stops = 0;  ///< times STOPPED was entered since start
  std::uint64_t recoveries = 0;
  bool recovering = false;  ///< STOPPED, and an operator's recovery runs
  bool operator==(const SafetyStatus&) const = default;
};

struct SupervisorOptions {
  /// Solver fallbacks in a row that make the state DEGRADED; 0 = never.
  int fallback_streak = 3;
  /// Pose fixes missing for longer than this [s] make the state DEGRADED; 0 = never. The watch
  /// starts at the first fix, or at start when fixes are expected (expect_fixes).
  double fix_timeout_s = 2.0;
  bool expect_fixes = false;
  /// Control cycles in a row that end after the next SYNC was due: STOPPED; 0 = never.
  int deadline_miss_streak = 10;
};

class Supervisor {
 public:
  explicit Supervisor(SupervisorOptions options = {});

  /// Starts (or restarts) the watch at run time t: OK, the fix watch from t.
  void start(double t);
  /// STOPPED with `reason` (kept if already stopped: every reason is listed).
  void stop(double t, const std::string& reason);
  /// An operator's recovery started (drives being reset and re-enabled). No effect unless
  /// STOPPED.
  void recovery_started(double t);
  /// An operator's recovery succeeded (the drives are enabled again): leaves STOPPED; the
  /// degradations are re-evaluated. No effect unless STOPPED.
  void recovered(double t);
  /// A gait period started: `fallback` when it is not a fresh solve or a cached gait.
  void period_started(double t, bool fallback);
  void fix_received(double t);
  /// Every control cycle: re-evaluates the time-based degradations. Returns a reason to stop
  /// when the deadline-miss streak reached its limit (the caller stops).
  std::optional<std::string> cycle(double t, bool deadline_missed);

  const SafetyStatus& status() const { return status_; }
  bool stopped() const { return status_.state == SafetyState::kStopped; }
  /// True once after every change of the status (state or reasons).
  bool take_changed();
  const SupervisorOptions& options() const { return options_; }

 private:
  void reevaluate(double t);

  SupervisorOptions options_;
  SafetyStatus status_;
  bool changed_ = true;
  int fallbacks_in_a_row_ = 0;
  int late_in_a_row_ = 0;
  std::optional<double> last_fix_;  ///< or the watch's start when fixes are expected
  int reported_streak_ = 0;         ///< the fallback streak status_.reasons names (0: none)
  bool reported_no_fixes_ = false;  ///< status_.reasons names missing fixes
  double now_ = 0.0;
};

}  // namespace anguilla::control
