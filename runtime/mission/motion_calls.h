#pragma once
/// \file
/// What the waiting calls of the eel API (the motions in eel_api.cpp, eel.wait_until in
/// wait_until.cpp) share: where they may wait, the -p check before the first motion, and the
/// end of a motion the engine delivered. Internal to runtime/mission.

#include <string>

struct lua_State;

namespace anguilla::mission {

class MissionContext;

namespace motion_calls {

enum class Step { kError, kYield, kDone };

/// True if a call named `fn` at `where` may wait for a motion here: the mission body's
/// thread, yieldable, not in a test file's top level, not while ending. Else error_text.
bool may_wait_here(lua_State* L, MissionContext& c, const std::string& fn,
                   const std::string& where);

/// Before the first motion: an undeclared -p name is an error (error_text).
bool parameters_known(MissionContext& c, const std::string& where);

/// After the engine delivered the pending motion: false (error_text set) if the call must
/// raise (killed, refused, failed with on_fail = "error").
bool finish_motion(lua_State* L) noexcept;

}  // namespace motion_calls

/// eel.wait_until(fn, {timeout=, poll=, on_fail=}) (wait_until.cpp).
int l_wait_until(lua_State* L);

}  // namespace anguilla::mission
