#pragma once
/// \file
/// Executor: the runtime core. It runs the fixed-rate control loop (joint feedback -> state
/// estimate -> gait playback -> joint setpoints), turns steps into one-period gaits solved on
/// demand, and is the C++ API that `--do`, Lua missions and teleop call.
///
/// One control cycle (cycle(), at the CiA 402 SYNC rate):
///   0. apply the simulated faults and disturbances scheduled for this run time or before
///      (schedule_injection: a fault strikes at its time, to the cycle, on any host);
///   1. drain the CAN feedback; a master event that requires a safe stop quick-stops every
///      drive now (before this cycle's RPDOs go out) and ends the running step failed;
///   2. propagate the estimator with the measured joint angles and velocities (and pose fixes);
///   3. advance the running step (below), sample the setpoint timeline at t + one period;
///   4. check the setpoint against the joint limits (outside: safe stop, step failed);
///   5. send it (master.cycle(): RPDOs then SYNC); report the cycle to the observer.
/// The loop never waits on a solve, a file or DDS: solves run on the GaitService's worker,
/// observers must only queue. In real time (`run_realtime()`), cycle() runs in a thread of its
/// own on the SteadyClock; with a stepped backend (`--sim --fast`) cycles run in the caller's
/// thread inside wait(), and simulated time waits for a solve still running at a period's
/// start (deterministic; in real time the loop would fall back instead).
///
/// A swimming step (forward, turn, parallel): its target is fixed in the world frame when it
/// starts (relative to the pose there). If the shape differs from the primitive wave's
/// starting shape, a smooth move gets there first. Then n one-period gaits play back to back;
/// the gait of period k is solved from the state predicted at its start (the estimate, pushed
/// along the planned joint motion with the estimator's model; body_predictor.h), towards
/// (remaining target)/(n - k) of the way: model error and disturbances are corrected period
/// by period. The solve for period k+1 is submitted `replan_fraction` into period k, with the
/// start of period k+1 as its deadline; a late or failed solve falls back (gait_service.h).
/// With `open_loop` every gait is solved from the nominal state instead (the planning model's
/// own prediction), without the estimator: the baseline that shows what feedback buys.
/// The step ends when its last period does: succeeded if the pose is within
/// position_tolerance / heading_tolerance of the target (truth when simulated, else estimate).
///
/// pause(): joints held (velocity blended to zero); resume(): the step goes on from the
/// estimate with its remaining periods; abort(reason): the step ends aborted, the shape
/// straightens at limited speed and the joints are held. quick_stop(reason): every drive at
/// once (a fault, a second Ctrl-C).
///
/// A drive step (teleop, step.h) plays one-period gaits back to back, each towards the
/// displacement of the drive command current when the period is planned (replan_fraction into
/// the period before; the first period at once). A command that changes after that replaces
/// the planned solve while at least drive_resubmit_lead remains before the period boundary
/// (stepped runs: always), so a change takes effect at the next boundary, with the blended,
/// continuous joint motion of any gait change. A zero command ends the step when the playing
/// period ends; halt_drive() ends it at once, joints held where they are.
/// A drive step queued while another step is paused takes over from it (teleop during a paused
/// mission): the paused step is set aside and the drive step runs; resume() halts the drive
/// step and resumes the paused one from the estimate; abort() and a fault end both.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "drivers/sim/simulated_tracker.h"
#include "runtime/control/cycle_histogram.h"
#include "runtime/control/joints.h"
#include "runtime/control/setpoint_timeline.h"
#include "runtime/control/step.h"
#include "runtime/control/supervisor.h"
#include "runtime/estimate/state_estimator.h"
#include "runtime/gait/gait_service.h"
#include "runtime/model/joint_limits.h"
#include "runtime/model/units.h"

namespace anguilla::control {

struct ExecutorOptions {
  model::EelParameters planning_model;  ///< the solver's model (linear drag)
  model::Units units;
  model::JointLimits limits;
  double replan_fraction = 0.5;  ///< when in a period the next period's solve starts
  double start_delay = 0.3;      ///< [s] from a step's start to its first gait (its solve)
  /// Real time: how much longer a step's first gait may wait for its solve, joints held,
  /// before the fallback is played (later periods never wait: they follow a moving body).
  double first_gait_wait = 2.0;
  double position_tolerance = 0.5;  ///< [m] step success (justified in docs/design.md)
  double heading_tolerance = 0.15;  ///< [rad]
  double bring_up_timeout = 5.0;    ///< [s] drives to operation enabled
  /// Consecutive SYNCs a drive may leave unanswered before it counts as silent (a safe stop).
  /// One late answer is not a fault on a loaded host (user-mode Linux delays frames by
  /// milliseconds); a dead drive is also caught by its heartbeat. `anguilla run` sets it from
  /// the robot file's control.feedback_timeout_s (0.05 s = 10 SYNCs at 200 Hz).
  int max_missed_syncs = 10;
  /// Safety supervisor thresholds (supervisor.h; the robot file's `supervisor` section).
  SupervisorOptions supervisor;
  /// A safe stop kept from before this process (the service's StateDirectory: a crash, a
  /// restart, a reboot): bring_up() does not enable the drives (it waits only for their
  /// feedback) and the supervisor starts STOPPED with this reason, until recover(). "" = none.
  std::string start_stopped;
  /// SCHED_FIFO priority of the real-time control thread (realtime_priority.h).
  int realtime_priority = 80;
  bool open_loop = false;
  /// Model-error feedforward gain: after each period, bias += gain * (estimate - intended end)
  /// (body frame), and the next period aims at its intended end minus the bias. 0 = off.
  double bias_gain = 0.7;
  /// Drive steps: a changed drive command replaces the next period's planned solve only while
  /// at least this much time [s] remains before the period boundary (the solve's time).
  double drive_resubmit_lead = 1.0;
  /// Pose fixes from the simulated tracker (sim backends): where they go. Default: straight
  /// into the estimator; the app may route them over DDS instead.
  std::function<void(double t_stamp, const Eigen::Vector3d& pose_si)> fix_sink;
  struct Tracker {
    double rate_hz = 0.0;  ///< 0 = no simulated fixes
    double position_std = 0.02, heading_std = 0.02, latency = 0.1;
    std::uint64_t seed = 1;
  } tracker;
};

/// One period's gait as it started (the run log's "period" event).
struct PeriodEvent {
  std::uint64_t step = 0;
  StepKind kind = StepKind::kForward;
  int period = 0;  ///< 0-based within the step
  gait::GaitSource source = gait::GaitSource::kWave;
  double solve_ms = 0.0, j = 0.0;
  std::string note;
  double t = 0.0;
  Pose2 estimate{}, target{};
  std::optional<Pose2> truth;
};

/// Every cycle (the run log's "state" lines are decimated from these).
/// Stored inline (model/inline_vectors.h): the cycle builds one without allocating.
struct CycleSample {
  double t = 0.0;
  model::StateVectorXd z_estimate;  ///< SI
  model::StateMatrixXd covariance;  ///< SI
  Eigen::Vector3d body_velocity;    ///< (vx, vy, omega) of the middle link, its body frame, SI
  /// Its covariance, SI: I(r)^-1 P_p I(r)^-T from the momentum's (xi = I^-1 (p - I_A u); the
  /// joints' own velocity noise is left out).
  Eigen::Matrix3d body_velocity_covariance = Eigen::Matrix3d::Zero();
  std::optional<Pose2> truth;
  model::JointVector joints, joint_velocities, setpoints, setpoint_velocities;
};

/// What the app listens to; called on the control thread: must only queue.
struct ExecutorObserver {
  std::function<void(const CycleSample&)> on_cycle;
  std::function<void(const PeriodEvent&)> on_period;
  std::function<void(const StepResult&)> on_step_end;
  std::function<void(double t, const std::string& reason)> on_fault;
  /// The safety status changed (state or reasons); also once at bring-up.
  std::function<void(double t, const SafetyStatus& status)> on_safety;
  /// A scheduled fault or disturbance was applied (schedule_injection).
  std::function<void(const Injection& injection)> on_injection;
};

/// A simulated fault or disturbance to apply at a run time (Executor::schedule_injection).
struct ScheduledInjection {
  double at = 0.0;   ///< run time [s]: applied by the first control cycle at or after it
  std::string kind;  ///< reported as Injection::kind
  int joint = 0;     ///< 1-based; 0 for a disturbance
  /// What it does to the simulated driver (run between two of its servo steps).
  std::function<void(sim::SimulatedJointDriver&)> apply;
};

/// A drive step's displacement per gait period, in the middle link's body frame at the
/// period's start: forward [m] towards the head (negative: tail first), sideways [m] towards
/// +y of the middle link's frame (the eel's right, step.h), turn [rad] counter-clockwise.
struct DriveCommand {
  double forward = 0.0, sideways = 0.0, turn = 0.0;
  bool zero() const { return forward == 0.0 && sideways == 0.0 && turn == 0.0; }
  bool operator==(const DriveCommand&) const = default;
};

enum class ExecutorState { kIdle, kRunning, kPaused, kStopping, kFaulted };
const char* to_string(ExecutorState state);

struct ExecutorStatus {
  ExecutorState state = ExecutorState::kIdle;
  std::uint64_t step = 0;  ///< running step id (0: none)
  std::string step_label;
  StepKind kind = StepKind::kHold;
  double progress = 0.0;  ///< of the running step, [0, 1]
  std::string last_error;
  double t = 0.0;
  SafetyStatus safety;  ///< the supervisor's (supervisor.h); safety.recovering: a recovery runs
};

struct ExecutorCounters {
  std::uint64_t cycles = 0, deadline_misses = 0, periods = 0, fallbacks = 0, faults = 0;
  double max_velocity_jump = 0.0;    ///< [rad/s] largest setpoint velocity change at a gait change
  double max_velocity_change = 0.0;  ///< [rad/s] largest cycle-to-cycle change anywhere
};

class Executor {
 public:
  Executor(Joints& joints, estimate::StateEstimator& estimator, gait::GaitService& gaits,
           ExecutorOptions options, ExecutorObserver observer = {});
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  /// Starts the drives and cycles until every drive is operation enabled; then the estimate
  /// starts at rest at the world origin with the measured shape. Throws std::runtime_error
  /// (with the master's events) if that takes longer than bring_up_timeout. With
  /// ExecutorOptions::start_stopped, the drives are left disabled (every one has reported its
  /// position) and the executor starts STOPPED.
  void bring_up();
  /// Real time: starts the control thread (cycles at the master's control period).
  void run_realtime();
  void stop_realtime();

  /// Queues a step (it starts after the steps before it). Thread-safe. Throws
  /// std::invalid_argument naming the value for a malformed request (NaN, |turn| > pi, ...),
  /// std::runtime_error if the executor is faulted.
  std::uint64_t start_step(const StepRequest& request);
  /// The step's result once it ended (handed out once).
  std::optional<StepResult> result(std::uint64_t id);
  /// Stepped: runs cycles for at most `slice_s` of wall time or until step `id` ended.
  /// Real time: waits on the control thread for at most `slice_s`.
  std::optional<StepResult> wait(std::uint64_t id, double slice_s);
  /// Runs (stepped) or waits (real time) for `seconds` of run time.
  void wait_for(double seconds);

  void pause();
  void resume();
  void abort(const std::string& reason);
  void quick_stop(const std::string& reason);
  /// The operator's explicit recovery after a safe stop: resets the drives' faults and
  /// re-enables them through CiA 402 (fault reset, then shutdown / switch on / enable
  /// operation), holding the joints where they are. When every drive is operation enabled
  /// (within bring_up_timeout) the supervisor leaves STOPPED and steps are taken again;
  /// otherwise the executor stays stopped with "recovery failed: ..." as its last error.
  /// Nothing happens unless stopped. Thread-safe (runs on the control thread).
  void recover(const std::string& reason);

  /// Drive steps (teleop): the displacement of every period planned from now on. Thread-safe;
  /// a command with a non-finite component throws std::invalid_argument naming it.
  void set_drive_command(const DriveCommand& command);
  DriveCommand drive_command() const;
  /// Simulated runs: `injection.apply` runs on the simulated driver at the first control
  /// cycle whose run time is at or after `injection.at`, before that cycle reads the drives'
  /// feedback: a fault strikes at the time it is scheduled for, to the control cycle, on the
  /// stepped clock and in real time alike, whatever the host's speed. The step running then
  /// lists it in its result (StepResult::injections); the observer hears of it. Thread-safe.
  /// Throws std::logic_error without a simulated driver.
  void schedule_injection(ScheduledInjection injection);

  /// Ends the running drive step, and any queued before this call, at once: the joints are held
  /// where they are (velocity blended to zero), the body glides; the step ends aborted with
  /// "stopped: <reason>". Steps of other kinds are not touched. Thread-safe.
  void halt_drive(const std::string& reason);

  ExecutorStatus status() const;
  ExecutorCounters counters() const;
  /// Real-time loop only: the CPU time per cycle [us] so far (a copy: call it rarely).
  CycleHistogram cycle_cpu() const;
  /// The latest cycle's sample (SI).
  CycleSample latest() const;
  /// Run time [s] of the latest cycle.
  double now() const;
  bool stepped() const { return joints_.stepped(); }
  /// The model's physical scale (SI conversions of the simulated body, the estimate).
  const model::Units& units() const { return options_.units; }
  Joints& joints() { return joints_; }

  /// One control cycle (the control thread, or the stepped caller).
  void cycle();

 private:
  struct Active;
  enum class Command { kNone, kPause, kResume, kAbort, kQuickStop, kRecover };
  void apply_command(Command command, const std::string& reason);
  void feed_tracker();
  sim::TrackerOptions tracker_options() const;
  void handle_master_events();
  void fault(const std::string& reason);
  void advance_recovery();
  void report_safety();
  /// Ends every queued step (not started) with `outcome` and "not run: <reason>".
  void drop_queued(StepOutcome outcome, const std::string& reason);
  void take_requests();
  /// Applies the scheduled injections due at t_ (cycle(), before the feedback is read).
  void apply_due_injections();
  void begin(Active& a);
  void advance(Active& a);
  void begin_drive(Active& a, double start);
  void advance_drive(Active& a);
  void schedule_drive_period(Active& a, const DriveCommand& command, std::uint64_t seq);
  /// A paused active step and a drive step first in the queue: the drive step takes over.
  void take_over_paused();
  /// Halts a drive step that took over (ended aborted "stopped: <why>") and makes the paused
  /// step it took over from active again (still paused). No-op without one.
  void restore_suspended(const std::string& why);
  void schedule_period(Active& a);
  /// The gait of the period starting at a.next_boundary (swim and drive steps): the solve's,
  /// or a fallback when it missed its deadline; nullopt while the step's first gait may still
  /// wait (the joints held one more control period).
  std::optional<gait::GaitPlan> take_period_plan(Active& a, double t_sp);
  /// Appends `plan` at a.next_boundary and reports the period: counters, the supervisor's
  /// fallback streak, the observer's "period" event.
  void play_period(Active& a, const gait::GaitPlan& plan, StepKind kind);
  void finish(Active& a, StepOutcome outcome, const std::string& reason);
  /// The periods of `a` ended by now, and how far the playing one is (0..1; 0 when none
  /// plays). Swim and drive steps report their progress from it.
  struct PeriodProgress {
    int completed;
    double in_period;
  };
  PeriodProgress period_progress(const Active& a) const;
  Pose2 estimate_pose() const;
  std::optional<Pose2> truth_pose() const;
  Eigen::VectorXd predicted_start(const Active& a, double t_start);
  gait::GaitQuery period_query(const Active& a, const Eigen::VectorXd& z0) const;
  void publish_status();

  Joints& joints_;
  can::Cia402Master& master_;
  estimate::StateEstimator& estimator_;
  gait::GaitService& gaits_;
  ExecutorOptions options_;
  ExecutorObserver observer_;
  double period_s_;       ///< control period [s]
  double gait_period_s_;  ///< gait period [s]
  Nanoseconds t0_{0};     ///< clock time of run time 0
  double t_ = 0.0;        ///< run time of the current cycle
  std::unique_ptr<SetpointTimeline> timeline_;
  std::unique_ptr<Active> active_;
  std::unique_ptr<Active> suspended_;  ///< a paused step a drive step took over from
  Eigen::VectorXd z_nominal_;          ///< open loop: the planning model's own state
  double t_nominal_ = 0.0;
  model::JointVector last_setpoint_, last_setpoint_velocity_;
  double last_setpoint_time_ = 0.0;  ///< run time the last setpoint was sampled for
  model::JointVector r_previous_;    ///< measured joint angles of the previous cycle
  double t_previous_joints_ = 0.0;
  bool have_previous_joints_ = false;
  bool faulted_ = false;
  std::string fault_reason_;
  Supervisor supervisor_;
  std::optional<double> recovery_deadline_;  ///< run time; set while a recovery runs
  bool recovery_enabling_ = false;           ///< the drives are off: enable() was called
  std::uint64_t fixes_seen_ = 0;             ///< estimator fixes applied, at the last cycle
  bool last_cycle_late_ = false;             ///< set by the real-time loop after a cycle
  std::unique_ptr<sim::SimulatedTracker> tracker_;
  double next_fix_time_ = 0.0;
  std::optional<DriveCommand> wave_per_period_;  ///< drive steps: the waves' reach (lazily)

  mutable std::mutex mutex_;  // guards everything below
  std::condition_variable changed_;
  std::deque<std::pair<std::uint64_t, StepRequest>> requests_;
  std::map<std::uint64_t, StepResult> results_;
  std::uint64_t next_id_ = 1;
  std::vector<std::pair<Command, std::string>> commands_;
  /// cycle()'s copy of commands_ (both keep their capacity: no allocation per cycle).
  std::vector<std::pair<Command, std::string>> commands_taken_;
  /// schedule_injection's queue, in the order of their times (equal times: as scheduled).
  std::vector<ScheduledInjection> injections_;
  std::vector<ScheduledInjection> injections_due_;  ///< cycle()'s, capacity kept
  std::atomic<bool> injections_pending_{false};
  ExecutorStatus status_;
  ExecutorCounters counters_;
  CycleHistogram cycle_cpu_;
  CycleSample latest_;
  DriveCommand drive_command_;
  std::uint64_t drive_seq_ = 0;         ///< counts set_drive_command calls that changed it
  std::uint64_t drive_halt_below_ = 0;  ///< drive steps with a smaller id are halted
  std::string drive_halt_reason_;

  std::atomic<bool> loop_stop_{false};
  std::thread loop_;
};

/// The number of periods the runtime chooses for a step of `amount` (m or rad) when none is
/// given: enough that each period asks for at most `fraction` of what the primitive's wave
/// does in one period from rest (so each per-period target is comfortably reachable).
int default_periods(const model::EelParameters& params, const gait::FourierBasis& basis,
                    const model::Units& units, StepKind kind, double amount, double fraction = 0.8);

/// What each primitive's travelling wave does in one period from rest at its own starting
/// shape, as magnitudes (SI): forward [m], sideways [m] (parallel), turn [rad]. Teleop scales
/// its commands to a fraction of these (what a one-period gait can reach, as default_periods).
DriveCommand wave_displacement_per_period(const model::EelParameters& params,
                                          const gait::FourierBasis& basis,
                                          const model::Units& units);

/// The one-period gait query of a drive step: from `z0` (model units, world frame) to z0's pose
/// displaced by `command` (SI, body frame at z0; DriveCommand), pose weighted, momentum free.
/// Its primitive (warm start and fallback wave) is the command's largest component relative to
/// `reach` (wave_displacement_per_period).
gait::GaitQuery drive_query(const Eigen::VectorXd& z0, const DriveCommand& command,
                            const DriveCommand& reach, const model::Units& units);

}  // namespace anguilla::control
