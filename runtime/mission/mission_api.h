#pragma once
/// \file
/// The `mission` and `log` tables of a mission (read-only), and print:
///   mission.param(name, default, {min=, max=})  a parameter, set with -p name=value (params.h)
///   mission.on_abort(fn)    fn(reason) runs if the mission fails or is aborted, before the
///                           controlled stop; handlers run in registration order, with their
///                           own budget (Budgets::abort_*), and may not move (but eel.stop())
///   mission.checkpoint(name)  marks progress (terminal, DDS mission status, transcript)
///   log.info(...), log.warn(...), log.error(...)  values joined by spaces (tostring)
///   print(...)              = log.info, values joined by tabs
///
/// Example (Lua):
///   local side = mission.param("side", 1.0, {min = 0.2, max = 3.0})
///   mission.on_abort(function(reason) log.warn("square aborted: " .. reason) end)
///   mission.checkpoint("first corner")

struct lua_State;

namespace anguilla::mission {

/// Installs `mission`, `log` and `print` in the sandbox of L. Raises on memory errors.
void install_mission_api(lua_State* L);

/// Pushes the on_abort handler list (a Lua array of functions, in registration order).
void push_abort_handlers(lua_State* L);

}  // namespace anguilla::mission
