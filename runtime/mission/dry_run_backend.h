#pragma once
/// \file
/// DryRunBackend: a MissionBackend with no robot, for `anguilla check` (and the engine's own
/// tests and benchmarks): every motion ends at once exactly at its target, by planar
/// kinematics, so a mission's arguments, parameters, sandbox use and path can be checked
/// without the gait solver or a simulator. It is not a model of the eel: no dynamics, no
/// gaits (periods and energy are nominal), no errors.
///
/// Kinematics (world frame, REP 103; pose (x, y, theta) of the middle link):
///   forward d    x -= d cos(theta), y -= d sin(theta)   (the eel faces theta + pi: the
///                middle link's frame has x towards the tail, eel_parameters.h)
///   parallel d   x -= d sin(theta), y += d cos(theta)   (+y of the frame: the eel's right)
///   turn a       theta += a (wrapped to (-pi, pi])
///   go_to        turn to the bearing, forward, turn to `heading` (if given)
///   hold/wait s  time only
/// Mission time advances at `speed_m_s` for distances, `turn_rate_rad_s` for angles and one
/// second per second for holds and waits.
///
/// Example:
///   DryRunBackend dry;
///   MissionOutcome o = run_mission(options, dry);
///   std::printf("ends at (%.2f, %.2f)\n", dry.state().x, dry.state().y);

#include <string>
#include <vector>

#include "runtime/mission/mission_backend.h"
#include "runtime/mission/mission_types.h"
namespace anguilla::mission {

class DryRunBackend : public MissionBackend {
 public:
  struct Options {
    double speed_m_s = 0.3;               ///< nominal swimming speed (REEL II: ~1.9 m per 6.3 s)
    double turn_rate_rad_s = 0.3;         ///< nominal turning rate
    double period_s = 6.283185307179586;  ///< gait period, for the nominal `periods`
    int joints = 4;
  };
  DryRunBackend() : DryRunBackend(Options{}) {}
  explicit DryRunBackend(Options options);

  std::uint64_t start_motion(const MotionRequest& request) override;
  std::optional<MotionResult> wait_motion(std::uint64_t id, double slice_s) override;
  void stop(const std::string& reason) override;
  void quick_stop(const std::string& reason) override;
  void pause() override {}
  void resume() override {}
  EelState state() override;
  double now() override { return t_; }
  void log(const std::string&, const std::string&, const std::string&) override {}
  void checkpoint(const std::string&, const std::string&) override {}

  /// Every request, in order (for checks and tests).
  const std::vector<MotionRequest>& requests() const { return requests_; }
  int stops() const { return stops_; }
  int quick_stops() const { return quick_stops_; }

 private:
  void forward(double d);
  void turn(double a);

  Options options_;
  double t_ = 0.0, x_ = 0.0, y_ = 0.0, theta_ = 0.0;
  std::uint64_t next_id_ = 1;
  std::optional<MotionResult> last_;
  std::vector<MotionRequest> requests_;
  int stops_ = 0, quick_stops_ = 0;
};

/// `anguilla check`: runs the mission against a DryRunBackend. The outcome says whether it
/// loads, its parameters and every motion's arguments are valid and it runs to its end within
/// its budgets; `plan` lists the motions it would ask for, `end` where it would end.
///
/// Example:
///   MissionCheck c = check_mission(options);
///   if (c.outcome.status != OutcomeStatus::kCompleted) report(c.outcome);
struct MissionCheck {
  MissionOutcome outcome;
  std::vector<MotionRequest> plan;
  EelState end;
};
MissionCheck check_mission(const MissionOptions& options);

}  // namespace anguilla::mission
