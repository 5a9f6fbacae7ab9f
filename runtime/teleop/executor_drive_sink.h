#pragma once
/// \file
/// ExecutorDriveSink: TeleopController's DriveSink on the runtime core's Executor. drive() sets
/// Executor::set_drive_command and starts a drive step (StepKind::kDrive, label "teleop") when
/// none runs; halt() zeroes the command and calls Executor::halt_drive. Thread-safe.

#include <cstdint>
#include <mutex>
#include <optional>
#include <string>

#include "runtime/control/executor.h"
#include "runtime/teleop/teleop_controller.h"

namespace anguilla::teleop {

class ExecutorDriveSink final : public DriveSink {
 public:
  explicit ExecutorDriveSink(control::Executor& executor) : executor_(executor) {}
  std::string drive(const control::DriveCommand& command) override;
  void halt(const std::string& reason) override;
  /// Whether a drive step of ours is queued or running (its result not in yet).
  bool running();
  /// The last drive step's result, once it ended.
  std::optional<control::StepResult> last_result() const;

 private:
  void poll_locked();
  control::Executor& executor_;
  mutable std::mutex mutex_;
  std::uint64_t step_ = 0;  ///< our drive step (0: none)
  std::optional<control::StepResult> last_;
};

}  // namespace anguilla::teleop
