#include "runtime/teleop/executor_drive_sink.h"

#include <stdexcept>

namespace anguilla::teleop {

void ExecutorDriveSink::poll_locked() {
  if (step_ == 0) return;
  if (auto r = executor_.result(step_)) {
    last_ = std::move(r);
    step_ = 0;
  }
}

std::string ExecutorDriveSink::drive(const control::DriveCommand& command) {
  std::lock_guard lock(mutex_);
  executor_.set_drive_command(command);
  poll_locked();
  if (command.zero() || step_ != 0) return "";
  control::StepRequest r;
  r.kind = control::StepKind::kDrive;
  r.label = "teleop";
  try {
    step_ = executor_.start_step(r);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

void ExecutorDriveSink::halt(const std::string& reason) {
  std::lock_guard lock(mutex_);
  executor_.set_drive_command({});
  executor_.halt_drive(reason);
}

bool ExecutorDriveSink::running() {
  std::lock_guard lock(mutex_);
  poll_locked();
  return step_ != 0;
}

std::optional<control::StepResult> ExecutorDriveSink::last_result() const {
  std::lock_guard lock(mutex_);
  return last_;
}

}  // namespace anguilla::teleop
