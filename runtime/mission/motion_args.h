#pragma once
/// \file
/// The arguments of the motion calls (eel.forward{...}, eel.turn{...}, ...): read from the
/// Lua argument table with raw access (a mission's metatables never run), checked, and turned
/// into a MotionRequest. A bad argument gives a message naming the call, the argument and its
/// value; nothing reaches the backend.
///
///   call          required            optional
///   eel.forward   distance [m]        periods, timeout [s], on_fail
///   eel.turn      angle [rad, ccw +]  periods, timeout, on_fail
///   eel.parallel  distance [m, left+] periods, timeout, on_fail
///   eel.hold      seconds [s]         timeout, on_fail
///   eel.stop      (none; () or {})    timeout, on_fail
///   eel.go_to     x, y [m, world]     heading [rad, world], timeout, on_fail
///   eel.wait      seconds [s]         on_fail
///
/// on_fail is "error" (default: a failed motion raises a Lua error) or "return" (the result
/// table comes back with ok = false). Numbers must be finite; ranges come from MotionLimits.
///
/// Example:
///   MotionCall call;
///   std::string error = parse_motion_call(L, MotionKind::kForward, limits, call);
///   if (!error.empty()) ...  // "eel.forward: distance=nan is not a finite number"

#include <string>

#include "runtime/mission/mission_backend.h"

struct lua_State;

namespace anguilla::mission {

/// What one motion call may ask for (per step: longer paths are several calls).
struct MotionLimits {
  double max_forward_m = 3.0;               ///< |distance| of eel.forward
  double max_turn_rad = 3.141592653589793;  ///< |angle| of eel.turn
  double max_parallel_m = 1.0;              ///< |distance| of eel.parallel
  double max_hold_s = 3600.0;               ///< seconds of eel.hold and eel.wait
  int max_periods = 50;                     ///< periods of one motion
  double max_timeout_s = 86400.0;           ///< timeout of one motion
  double max_go_to_m = 100.0;               ///< |x|, |y| of eel.go_to (the working area)

  /// Throws std::invalid_argument naming the field if a limit is not finite and > 0.
  void validate() const;
};

struct MotionCall {
  MotionRequest request;
  bool raise_on_fail = true;  ///< on_fail = "error"
};

/// "eel.forward", "eel.go_to", ...
std::string motion_call_name(MotionKind kind);

/// Reads the call's arguments (Lua stack 1..top of L) into `out`. Returns "" or the error
/// text ("eel.turn: angle=7 is out of range: 0 < |angle| <= 3.14159 rad"). Never raises.
std::string parse_motion_call(lua_State* L, MotionKind kind, const MotionLimits& limits,
                              MotionCall& out);

}  // namespace anguilla::mission
