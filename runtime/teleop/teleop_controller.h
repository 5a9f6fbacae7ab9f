#pragma once
/// \file
/// TeleopController: keys and DDS velocity commands -> the executor's drive step, with the
/// deadman and the mission gate. Time is passed in (seconds on any monotonic clock), so the
/// rules are tested without waiting.
///
/// Rules:
/// - A motion key sets the whole command to that motion at the current speed level (level/10
///   of the axis' largest speed, DriveLimits::max_velocity); +/- change the level (1..10,
///   start 5) and re-apply it to the motion in progress. A DDS velocity replaces the command.
/// - A non-zero command starts a drive step if none runs, and sets the executor's drive command
///   (velocity_mapping.h); the change takes effect at the next period boundary.
/// - Stop (space, the deadman, a lost terminal, quit): command zero and Executor::halt_drive at
///   once: the joints are held where they are and the body glides.
/// - Deadman: while the command is not zero, no new command from its source for that source's
///   deadman time (keys repeat while held; a DDS publisher streams) means stop.
/// - Gate: while a mission runs (set_gate(false, why)), commands are refused and counted; the
///   screen and the mission status say so.
/// Thread-safe: keys, DDS samples (listener thread) and tick() may come from different threads.
///
///   TeleopController teleop(sink, options);
///   teleop.key(Key::kForward, now);        // starts swimming
///   teleop.tick(now + 2.0);                // no repeat: the deadman stops

#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>

#include "runtime/teleop/key_decoder.h"
#include "runtime/teleop/velocity_mapping.h"

namespace anguilla::teleop {

/// What the controller drives (the executor in the app; a fake in tests).
class DriveSink {
 public:
  virtual ~DriveSink() = default;
  /// Sets the drive command and makes sure a drive step runs (starts one if not). Returns ""
  /// or why it cannot (the executor is faulted).
  virtual std::string drive(const control::DriveCommand& command) = 0;
  /// Command zero and the running drive step halted at once.
  virtual void halt(const std::string& reason) = 0;
};

enum class CommandSource { kNone, kKeys, kDds };
const char* to_string(CommandSource source);

/// One accepted command or stop, for the run log's "command" event and the screen.
struct CommandEvent {
  double t = 0.0;  ///< the controller's clock
  CommandSource source = CommandSource::kNone;
  std::string what;  ///< the key ("forward", "faster", "stop"...), "cmd_vel", "deadman", ...
  Velocity requested, velocity;  ///< as asked, and as clamped
  control::DriveCommand drive;   ///< per period
  bool clamped = false;
  bool stop = false;
  std::string reason;  ///< stops: why
};

struct TeleopOptions {
  DriveLimits limits;
  double key_deadman_s = 1.0;
  double dds_deadman_s = 0.5;
  int initial_level = 5;  ///< 1..10
};

struct TeleopState {
  Velocity velocity;  ///< commanded (clamped)
  control::DriveCommand drive;
  int level = 5;
  CommandSource source = CommandSource::kNone;
  double last_command_t = 0.0;
  double deadman_s = 0.0;  ///< of the current source
  bool gate_open = true;
  std::string gate_reason;
  std::string last_stop;   ///< reason of the last stop
  std::string last_error;  ///< the sink's refusal, if any
  std::uint64_t accepted = 0, refused = 0, stops = 0, deadman_stops = 0;
};

class TeleopController {
 public:
  TeleopController(DriveSink& sink, TeleopOptions options,
                   std::function<void(const CommandEvent&)> on_event = {});

  /// A key; kQuit stops (the caller then quits), kOther is ignored. Returns the event, if any.
  std::optional<CommandEvent> key(Key key, double now);
  /// A validated DDS velocity command (runtime/bus validated it: finite, in range, fresh).
  std::optional<CommandEvent> velocity(const Velocity& v, double now);
  /// Stops now (space, a lost terminal, quit, ...).
  CommandEvent stop(const std::string& reason, CommandSource source, double now);
  /// The deadman: call often (each UI refresh). Returns the stop it caused, if any.
  std::optional<CommandEvent> tick(double now);
  /// Mission gate: closed while a mission runs (stops teleop if it was moving).
  void set_gate(bool open, const std::string& reason, double now);

  TeleopState state() const;
  const TeleopOptions& options() const { return options_; }

 private:
  std::optional<CommandEvent> apply(CommandSource source, const std::string& what,
                                    const Velocity& requested, double now);
  CommandEvent stop_locked(const std::string& reason, CommandSource source, const std::string& what,
                           double now);
  void emit(const CommandEvent& e);

  DriveSink& sink_;
  TeleopOptions options_;
  std::function<void(const CommandEvent&)> on_event_;
  mutable std::mutex mutex_;
  TeleopState state_;
  Velocity direction_;  ///< the key motion in progress, unit speeds (-1, 0, 1 per axis)
};

}  // namespace anguilla::teleop
