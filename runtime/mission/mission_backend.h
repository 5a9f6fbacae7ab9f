#pragma once
/// \file
/// MissionBackend: what a Lua mission drives. The mission engine (runtime/mission) talks only
/// to this interface; the runtime implements it over the executor (runtime/control: the
/// control loop, gait service, estimator and joints, simulated or real), and unit tests
/// implement it with a scripted stand-in.
///
/// Units are SI (m, rad, s) and the world frame (ROS REP 103). Motions are relative to the
/// pose where they begin, except go_to (absolute world pose).
///
/// The engine runs the mission body as a Lua coroutine. A motion call (eel.forward, ...)
/// validates its arguments, calls start_motion() and yields; the engine then calls
/// wait_motion() in slices until the motion's result arrives and resumes the coroutine with
/// it. Between slices it checks pause / abort requests and its budgets.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace anguilla::mission {

enum class MotionKind { kForward, kTurn, kParallel, kHold, kStop, kGoTo, kWait };
const char* to_string(MotionKind kind);

struct MotionRequest {
  MotionKind kind = MotionKind::kHold;
  double distance = 0.0;  ///< forward, parallel [m]
  double angle = 0.0;     ///< turn [rad], counter-clockwise positive
  double seconds = 0.0;   ///< hold, wait [s]
  double x = 0.0, y = 0.0;         ///< go_to [m], world frame
  std::optional<double> heading;   ///< go_to [rad], world frame; nullopt = keep the approach
  std::optional<int> periods;      ///< gait periods; nullopt = the runtime chooses
  std::optional<double> timeout;   ///< [s] of mission time; nullopt = none
  std::string where;               ///< "mission.lua:12", for the records
};

/// The outcome of one motion; the Lua result table {ok, reason, position_error,
/// heading_error, periods, energy}.
struct MotionResult {
  bool ok = false;
  std::string reason;            ///< "" when ok; else why (timeout, fault: ..., aborted: ...)
  double position_error = 0.0;   ///< [m], truth-to-target when known, else estimate-to-target
  double heading_error = 0.0;    ///< [rad], wrapped to (-pi, pi]
  int periods = 0;               ///< gait periods played
  double energy = 0.0;           ///< sum of the played gaits' costs |alpha|^2 (model units)
  /// Mission time [s] of the first simulated fault (sim.fault, --fault) applied while the
  /// motion ran, and of the fault's detection when it ended the motion (nullopt: none).
  std::optional<double> injected_at, detected_at;
};

/// eel.state(): {t, x, y, theta, p = {px, py, ptheta}, shape = {...}, covariance = {...}}.
struct EelState {
  double t = 0.0;  ///< mission time [s]
  double x = 0.0, y = 0.0, theta = 0.0;
  double px = 0.0, py = 0.0, ptheta = 0.0;
  std::vector<double> shape;       ///< joint angles [rad], phi1, phi2, phi4, phi5
  std::vector<double> covariance;  ///< row-major, (6 + joints)^2, SI
};

/// sim.fault{kind=, joint=, at=}: the simulated driver's fault injection (test API only).
struct FaultRequest {
  std::string kind;  ///< drop-heartbeat, stuck, refuse-sdo, bus-off, corrupt, emcy, fault
  int joint = 1;     ///< 1-based joint (phi1 = 1, ...)
  double at = 0.0;   ///< mission time [s] (now if in the past)
};

/// sim.disturb{...}: a water current or a push on the simulated body (test API only).
struct DisturbRequest {
  double current_x = 0.0, current_y = 0.0;  ///< steady current [m/s], world frame
  double push_x = 0.0, push_y = 0.0;        ///< impulse [N s], world frame, applied once
  double push_yaw = 0.0;                    ///< angular impulse [N m s]
  bool sets_current = false;  ///< current_x or current_y given: the current is replaced
};

class MissionBackend {
 public:
  virtual ~MissionBackend() = default;

  /// Starts a motion and returns its id. Throws std::invalid_argument if the runtime refuses
  /// the request (the engine turns that into a Lua error naming the argument).
  virtual std::uint64_t start_motion(const MotionRequest& request) = 0;
  /// Runs or waits for at most `slice_s` of wall time (a stepped simulation advances as far
  /// as it gets in that time; real time waits). Returns the result once motion `id` ended.
  virtual std::optional<MotionResult> wait_motion(std::uint64_t id, double slice_s) = 0;
  /// Controlled stop of whatever moves: the running motion ends with `reason` (aborted), the
  /// shape straightens at limited speed and the joints are held. Returns once stopped.
  virtual void stop(const std::string& reason) = 0;
  /// Quick stop of every drive at once (a second Ctrl-C, a budget blown inside on_abort).
  virtual void quick_stop(const std::string& reason) = 0;
  /// Pause: joints held within one period; resume re-plans from the estimate.
  virtual void pause() = 0;
  virtual void resume() = 0;

  virtual EelState state() = 0;
  /// Mission time [s] (simulated or wall).
  virtual double now() = 0;

  /// Log lines, checkpoints and status changes, for the terminal / DDS mission status /
  /// transcript (the runtime decides where they go).
  virtual void log(const std::string& level, const std::string& message,
                   const std::string& where) = 0;
  virtual void checkpoint(const std::string& name, const std::string& where) = 0;

  // Test API (anguilla test). A backend without a simulator returns nullopt / throws
  // std::logic_error("... needs the simulated driver").
  virtual std::optional<EelState> truth() { return std::nullopt; }
  virtual void inject_fault(const FaultRequest&);
  virtual void disturb(const DisturbRequest&);
};

}  // namespace anguilla::mission
