#include "runtime/teleop/teleop_controller.h"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace anguilla::teleop {

const char* to_string(CommandSource source) {
  switch (source) {
    case CommandSource::kNone:
      return "none";
    case CommandSource::kKeys:
      return "keys";
    case CommandSource::kDds:
      return "dds";
  }
  return "?";
}

TeleopController::TeleopController(DriveSink& sink, TeleopOptions options,
                                   std::function<void(const CommandEvent&)> on_event)
    : sink_(sink), options_(std::move(options)), on_event_(std::move(on_event)) {
  if (!(options_.key_deadman_s > 0.0) || !(options_.dds_deadman_s > 0.0))
    throw std::invalid_argument("teleop: deadman times must be > 0");
  if (options_.initial_level < 1 || options_.initial_level > 10)
    throw std::invalid_argument(
        fmt::format("teleop: initial speed level {} is not in 1..10", options_.initial_level));
  state_.level = options_.initial_level;
}

void TeleopController::emit(const CommandEvent& e) {
  if (on_event_) on_event_(e);
}

std::optional<CommandEvent> TeleopController::apply(CommandSource source, const std::string& what,
                                                    const Velocity& requested, double now) {
  if (!state_.gate_open) {
    ++state_.refused;
    return std::nullopt;
  }
  const MappedCommand m = to_drive_command(requested, options_.limits);
  CommandEvent e;
  e.t = now;
  e.source = source;
  e.what = what;
  e.requested = requested;
  e.velocity = m.velocity;
  e.drive = m.drive;
  e.clamped = m.clamped;
  if (m.drive.zero()) {
    // A zero velocity is a stop request: the playing period ends, nothing more is planned.
    sink_.drive(m.drive);
  } else if (std::string why = sink_.drive(m.drive); !why.empty()) {
    state_.last_error = why;
    ++state_.refused;
    return std::nullopt;
  }
  state_.last_error.clear();
  state_.velocity = m.velocity;
  state_.drive = m.drive;
  state_.source = source;
  state_.last_command_t = now;
  state_.deadman_s =
      source == CommandSource::kKeys ? options_.key_deadman_s : options_.dds_deadman_s;
  ++state_.accepted;
  return e;
}

std::optional<CommandEvent> TeleopController::key(Key key, double now) {
  std::optional<CommandEvent> e;
  {
    std::lock_guard lock(mutex_);
    auto motion = [&](double f, double l, double r) {
      direction_ = {f, l, r};
      const Velocity top = options_.limits.max_velocity();
      const double k = state_.level / 10.0;
      return apply(CommandSource::kKeys, to_string(key),
                   {f * k * top.forward, l * k * top.left, r * k * top.yaw_rate}, now);
    };
    switch (key) {
      case Key::kForward:
        e = motion(1, 0, 0);
        break;
      case Key::kBackward:
        e = motion(-1, 0, 0);
        break;
      case Key::kTurnLeft:
        e = motion(0, 0, 1);
        break;
      case Key::kTurnRight:
        e = motion(0, 0, -1);
        break;
      case Key::kParallelLeft:
        e = motion(0, 1, 0);
        break;
      case Key::kParallelRight:
        e = motion(0, -1, 0);
        break;
      case Key::kFaster:
      case Key::kSlower: {
        state_.level = std::clamp(state_.level + (key == Key::kFaster ? 1 : -1), 1, 10);
        if (state_.source == CommandSource::kKeys && !state_.velocity.zero()) {
          e = motion(direction_.forward, direction_.left, direction_.yaw_rate);
        } else {
          CommandEvent level;
          level.t = now;
          level.source = CommandSource::kKeys;
          level.what = to_string(key);
          e = level;
        }
        break;
      }
      case Key::kStop:
        e = stop_locked("space", CommandSource::kKeys, "stop", now);
        break;
      case Key::kQuit:
        e = stop_locked("quit", CommandSource::kKeys, "quit", now);
        break;
      case Key::kMission:  // the app's (the mission engine's pause and resume)
      case Key::kRecover:  // the app's (the executor's recovery)
      case Key::kOther:
        return std::nullopt;
    }
  }
  if (e) emit(*e);
  return e;
}

std::optional<CommandEvent> TeleopController::velocity(const Velocity& v, double now) {
  std::optional<CommandEvent> e;
  {
    std::lock_guard lock(mutex_);
    e = apply(CommandSource::kDds, "cmd_vel", v, now);
  }
  if (e) emit(*e);
  return e;
}

CommandEvent TeleopController::stop_locked(const std::string& reason, CommandSource source,
                                           const std::string& what, double now) {
  sink_.halt(reason);
  state_.velocity = {};
  state_.drive = {};
  state_.source = source;
  state_.last_command_t = now;
  state_.last_stop = reason;
  ++state_.stops;
  CommandEvent e;
  e.t = now;
  e.source = source;
  e.what = what;
  e.stop = true;
  e.reason = reason;
  return e;
}

CommandEvent TeleopController::stop(const std::string& reason, CommandSource source, double now) {
  CommandEvent e;
  {
    std::lock_guard lock(mutex_);
    e = stop_locked(reason, source, "stop", now);
  }
  emit(e);
  return e;
}

std::optional<CommandEvent> TeleopController::tick(double now) {
  std::optional<CommandEvent> e;
  {
    std::lock_guard lock(mutex_);
    if (state_.velocity.zero() || now - state_.last_command_t <= state_.deadman_s)
      return std::nullopt;
    const std::string reason = fmt::format("deadman: no {} command for {:g} s",
                                           to_string(state_.source), state_.deadman_s);
    e = stop_locked(reason, state_.source, "deadman", now);
    ++state_.deadman_stops;
  }
  emit(*e);
  return e;
}

void TeleopController::set_gate(bool open, const std::string& reason, double now) {
  std::optional<CommandEvent> e;
  {
    std::lock_guard lock(mutex_);
    if (open == state_.gate_open) {
      state_.gate_reason = reason;
      return;
    }
    state_.gate_open = open;
    state_.gate_reason = reason;
    if (!open && !state_.velocity.zero())
      e = stop_locked("a mission took over: " + reason, state_.source, "stop", now);
  }
  if (e) emit(*e);
}

TeleopState TeleopController::state() const {
  std::lock_guard lock(mutex_);
  return state_;
}

}  // namespace anguilla::teleop
