#pragma once
/// \file
/// Executor internals: the running step's state (executor.h describes the life cycle).
/// Not a public header.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "runtime/control/executor.h"

namespace anguilla::control {

struct Executor::Active {
  std::uint64_t id = 0;
  StepRequest request;
  enum class Phase { kTimed, kSwim, kPaused } phase = Phase::kTimed;
  double t_start = 0.0;
  double t_end = 0.0;  ///< kTimed: when the hold / stop ends
  // Swimming steps.
  gait::Primitive primitive = gait::Primitive::kForward;
  Pose2 target{};               ///< SI, world frame
  Eigen::VectorXd shape0;       ///< the primitive wave's starting shape
  int periods = 1;              ///< in total
  int started = 0;              ///< periods whose gait has been queued
  int completed = 0;            ///< periods played to their end (pause/resume keeps count)
  double next_boundary = 0.0;   ///< start time of the next period's gait
  double replan_at = 0.0;       ///< when to submit the next period's solve
  double first_deadline = 0.0;  ///< real time: the latest start of the first gait before a fallback
  int first_period = 0;         ///< the period the step (or its resume) began with
  double last_end = 0.0;        ///< end of the last queued gait
  std::vector<double> period_ends;  ///< end time of each queued period's gait
  std::optional<gait::GaitService::Ticket> ticket;
  gait::GaitQuery query;   ///< of the ticket, for its fallback
  Pose2 period_target{};   ///< the queued solve's period: its intended end pose (SI, world)
  Pose2 playing_target{};  ///< the same for the period now playing
  /// Model-error feedforward (executor.h): the accumulated miss of this step's periods, in the
  /// body frame (dx, dy [m], dtheta [rad]); subtracted from the next targets.
  Pose2 bias{};
  double energy = 0.0;
  std::vector<Injection> injections;  ///< applied while the step ran (StepResult::injections)
  // Drive steps (teleop): the command the pending solve was planned for.
  DriveCommand drive_planned{};
  std::uint64_t drive_planned_seq = 0;
};

}  // namespace anguilla::control
