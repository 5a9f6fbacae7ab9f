#pragma once
/// \file
/// ExecutorBackend: the MissionBackend over the runtime core (control::Executor): a Lua
/// mission drives the real control loop, gait service and estimator, on the simulated eel or
/// the robot. Motions become executor steps (step.h): forward, turn, parallel, hold and stop
/// one step each, wait a hold, go_to three (turn to face the goal, forward, turn to `heading`),
/// planned from the estimate when it starts. A motion's result is its last step's errors, the
/// sum of its periods and energy; it fails with the first step that fails.
/// The test API's sim.fault{kind=, joint=, at=} goes to the simulated driver (fault kinds:
/// drivers/sim/fault_injection.h) at mission time `at`; sim.disturb{...} sets the simulated
/// body's water current and/or pushes it (SimulatedEel::set_current, push) at once.
///
/// Example:
///   app::RunSession session(options);
///   mission::ExecutorBackend backend(session.executor());
///   mission::MissionOutcome o = mission::run_mission(mission_options, backend, &transcript);

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "runtime/control/executor.h"
#include "runtime/mission/mission_backend.h"

namespace anguilla::mission {

class ExecutorBackend final : public MissionBackend {
 public:
  /// `log_sink` (optional) receives log lines and checkpoints (terminal, run log, DDS status).
  explicit ExecutorBackend(
      control::Executor& executor,
      std::function<void(const std::string& level, const std::string& text)> log_sink = {});

  std::uint64_t start_motion(const MotionRequest& request) override;
  std::optional<MotionResult> wait_motion(std::uint64_t id, double slice_s) override;
  void stop(const std::string& reason) override;
  void quick_stop(const std::string& reason) override;
  void pause() override { executor_.pause(); }
  void resume() override { executor_.resume(); }
  EelState state() override;
  double now() override { return executor_.now(); }
  void log(const std::string& level, const std::string& message, const std::string& where) override;
  void checkpoint(const std::string& name, const std::string& where) override;
  std::optional<EelState> truth() override;
  void inject_fault(const FaultRequest& request) override;
  void disturb(const DisturbRequest& request) override;

 private:
  struct Motion {
    MotionRequest request;
    std::deque<control::StepRequest> pending;  ///< steps not yet started (go_to)
    std::optional<std::uint64_t> step;         ///< the running step
    MotionResult result;
    bool go_to_forward_planned = false;
    std::optional<std::string> not_run;  ///< the executor was stopped: why (no step started)
  };
  void start_next(Motion& m);

  control::Executor& executor_;
  std::function<void(const std::string&, const std::string&)> log_sink_;
  std::map<std::uint64_t, Motion> motions_;
  std::uint64_t next_id_ = 1;
};

}  // namespace anguilla::mission
