#pragma once
/// \file
/// The `eel` table of a mission (read-only):
///   motions   eel.forward{distance=, periods=}   eel.turn{angle=}   eel.parallel{distance=}
///             eel.hold{seconds=}   eel.stop()   eel.go_to{x=, y=, heading=}
///             each also takes timeout= and on_fail = "error" | "return", waits until the
///             step ends and returns {ok, reason, position_error, heading_error, periods,
///             energy}
///   state     eel.state() -> {t, x, y, theta, p = {px, py, ptheta}, shape, covariance}
///             eel.wait{seconds=}   eel.wait_until(fn, {timeout=, poll=, on_fail=})
///   limits    eel.limits.forward, .turn, .parallel, .hold, .periods, .timeout, .go_to
/// Arguments are checked by motion_args.h. A motion waits by yielding the mission's coroutine
/// (mission_context.h), so it can be called from the mission body only: not from a
/// coroutine of the mission's own, a metamethod, an iterator, a table.sort comparator, a
/// string.gsub callback or a module's top level (each is a clear Lua error).
///
/// Example (Lua):
///   local r = eel.forward{distance = 1.5, timeout = 60, on_fail = "return"}
///   if not r.ok then log.warn("forward failed: " .. r.reason) end

struct lua_State;

namespace anguilla::mission {

struct MotionLimits;

/// Installs `eel` in the sandbox of L (sandbox.h). Raises on memory errors (protected mode).
void install_eel_api(lua_State* L, const MotionLimits& limits);

/// Raises the Lua error held in the context's error_text (for the bindings).
int raise_context_error(lua_State* L);

}  // namespace anguilla::mission
