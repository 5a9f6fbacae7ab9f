// The executor's drive steps (teleop, step.h and executor.h): open-ended one-period gaits, each
// towards the drive command's displacement when it is planned; halt at once.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "runtime/control/body_predictor.h"
#include "runtime/control/executor.h"
#include "runtime/control/executor_active.h"
#include "runtime/gait/basis_solver.h"
#include "runtime/gait/travelling_wave.h"

namespace anguilla::control {

namespace si = model::state_index;

DriveCommand wave_displacement_per_period(const model::EelParameters& params,
                                          const gait::FourierBasis& basis,
                                          const model::Units& units) {
  auto reach = [&](gait::Primitive p) {
    const gait::TravellingWave wave =
        gait::travelling_wave(params, p, basis.harmonics(), basis.period(), false);
    return gait::simulate_gait(params, wave.gait, gait::rest_state(params, wave.shape0));
  };
  const Eigen::VectorXd f = reach(gait::Primitive::kForward);
  const Eigen::VectorXd p = reach(gait::Primitive::kParallel);
  const Eigen::VectorXd t = reach(gait::Primitive::kTurn);
  return {units.length_to_si(f.head<2>().norm()), units.length_to_si(p.head<2>().norm()),
          std::abs(t[si::kTheta])};
}

gait::GaitQuery drive_query(const Eigen::VectorXd& z0, const DriveCommand& command,
                            const DriveCommand& reach, const model::Units& units) {
  gait::GaitQuery q;
  const double f = std::abs(command.forward) / reach.forward;
  const double s = std::abs(command.sideways) / reach.sideways;
  const double r = std::abs(command.turn) / reach.turn;
  q.primitive = f >= s && f >= r ? gait::Primitive::kForward
                : s >= r         ? gait::Primitive::kParallel
                                 : gait::Primitive::kTurn;
  // Body frame at z0: the head is -x, the eel's right +y (eel_parameters.h).
  const double bx = units.length_from_si(-command.forward);
  const double by = units.length_from_si(command.sideways);
  const double c = std::cos(z0[si::kTheta]), sn = std::sin(z0[si::kTheta]);
  q.z0 = z0;
  q.z_target = z0;
  q.z_target.segment<3>(si::kP).setZero();
  q.z_target[si::kX] = z0[si::kX] + c * bx - sn * by;
  q.z_target[si::kY] = z0[si::kY] + sn * bx + c * by;
  q.z_target[si::kTheta] = z0[si::kTheta] + command.turn;
  q.weights = Eigen::VectorXd::Zero(z0.size());
  q.weights.head<3>().setOnes();
  return q;
}

void Executor::set_drive_command(const DriveCommand& command) {
  for (const auto& [name, v] :
       {std::pair{"forward", command.forward}, std::pair{"sideways", command.sideways},
        std::pair{"turn", command.turn}})
    if (!std::isfinite(v))
      throw std::invalid_argument(fmt::format("drive command: {} = {} is not finite", name, v));
  std::lock_guard lock(mutex_);
  if (command == drive_command_) return;
  drive_command_ = command;
  ++drive_seq_;
}

DriveCommand Executor::drive_command() const {
  std::lock_guard lock(mutex_);
  return drive_command_;
}

void Executor::halt_drive(const std::string& reason) {
  std::lock_guard lock(mutex_);
  drive_halt_below_ = next_id_;
  drive_halt_reason_ = reason;
}

void Executor::begin_drive(Active& a, double start) {
  if (!wave_per_period_)
    wave_per_period_ =
        wave_displacement_per_period(options_.planning_model, gaits_.basis(), options_.units);
  a.phase = Active::Phase::kSwim;
  a.primitive = gait::Primitive::kForward;
  a.periods = a.completed;  // open-ended: counts the periods queued so far
  a.started = a.completed;
  a.first_period = a.completed;
  a.target = estimate_pose();
  a.ticket.reset();
  // The first gait starts as soon as its solve is ready (joints held meanwhile; real time:
  // at most first_gait_wait, then a fallback): no fixed start delay, the operator waits.
  a.next_boundary = start;
  a.first_deadline = start + options_.first_gait_wait;
  DriveCommand command;
  std::uint64_t seq = 0;
  {
    std::lock_guard lock(mutex_);
    command = drive_command_;
    seq = drive_seq_;
  }
  if (!command.zero()) schedule_drive_period(a, command, seq);
}

void Executor::schedule_drive_period(Active& a, const DriveCommand& command, std::uint64_t seq) {
  if (a.ticket) gaits_.cancel(*a.ticket);
  const Eigen::VectorXd z0 = predicted_start(a, a.next_boundary);
  a.query = drive_query(z0, command, *wave_per_period_, options_.units);
  a.primitive = a.query.primitive;
  const model::Units& u = options_.units;
  a.period_target = {u.length_to_si(a.query.z_target[si::kX]),
                     u.length_to_si(a.query.z_target[si::kY]), a.query.z_target[si::kTheta]};
  a.drive_planned = command;
  a.drive_planned_seq = seq;
  a.ticket = gaits_.submit(a.query);
}

void Executor::advance_drive(Active& a) {
  const double t_sp = t_ + period_s_;
  DriveCommand command;
  std::uint64_t seq = 0;
  bool halted = false;
  std::string halt_reason;
  {
    std::lock_guard lock(mutex_);
    command = drive_command_;
    seq = drive_seq_;
    halted = a.id < drive_halt_below_;
    halt_reason = drive_halt_reason_;
  }
  if (halted) {
    timeline_->hold_at(t_sp);
    if (a.ticket) gaits_.cancel(*a.ticket);
    a.ticket.reset();
    finish(a, StepOutcome::kAborted, "stopped: " + halt_reason);
    return;
  }
  if (a.phase == Active::Phase::kPaused) return;

  // A changed command replaces the planned solve while there is time for a new one (before the
  // first gait: always; stepped runs wait for solves anyway).
  if (a.ticket && seq != a.drive_planned_seq &&
      (joints_.stepped() || a.started == a.first_period ||
       a.next_boundary - t_ > options_.drive_resubmit_lead)) {
    if (command.zero()) {
      gaits_.cancel(*a.ticket);
      a.ticket.reset();
    } else {
      schedule_drive_period(a, command, seq);
    }
  }
  if (a.ticket && t_sp >= a.next_boundary - 1e-9) {
    const std::optional<gait::GaitPlan> plan = take_period_plan(a, t_sp);
    if (!plan) return;  // the first gait may still come: the joints are held meanwhile
    a.target = a.period_target;
    play_period(a, *plan, StepKind::kDrive);
    a.periods = a.started;
    a.replan_at = a.next_boundary + options_.replan_fraction * gait_period_s_;
    a.next_boundary = a.last_end;
  }
  // The next period is planned replan_fraction into this one, from the command then (a zero
  // command plans nothing; one that comes later is still planned while there is time).
  const bool planning_time = t_ < a.replan_at + 1.5 * period_s_;
  if (!a.ticket && a.started > a.first_period && t_ >= a.replan_at && !command.zero() &&
      (joints_.stepped() || planning_time || a.next_boundary - t_ > options_.drive_resubmit_lead))
    schedule_drive_period(a, command, seq);
  {
    const PeriodProgress progress = period_progress(a);
    a.completed = progress.completed;
    const double in_period = progress.in_period;
    std::lock_guard lock(mutex_);
    status_.progress = in_period;
  }
  // Nothing planned and the last gait played (or none ever, for a zero command): the step ends;
  // the timeline holds the shape where the last gait ended.
  const bool playing = a.started > a.first_period && t_ < a.last_end;
  if (!a.ticket && !playing) finish(a, StepOutcome::kSucceeded, "");
}

void Executor::take_over_paused() {
  if (suspended_) return;
  {
    std::lock_guard lock(mutex_);
    if (requests_.empty() || requests_.front().second.kind != StepKind::kDrive) return;
  }
  suspended_ = std::move(active_);
  take_requests();
}

void Executor::restore_suspended(const std::string& why) {
  if (!suspended_) return;
  if (active_) {
    timeline_->hold_at(t_ + period_s_);
    if (active_->ticket) gaits_.cancel(*active_->ticket);
    active_->ticket.reset();
    finish(*active_, StepOutcome::kAborted, "stopped: " + why);
  }
  active_ = std::move(suspended_);
  std::lock_guard lock(mutex_);
  status_.state = ExecutorState::kPaused;
  status_.step = active_->id;
  status_.step_label = active_->request.label;
  status_.kind = active_->request.kind;
}

}  // namespace anguilla::control
