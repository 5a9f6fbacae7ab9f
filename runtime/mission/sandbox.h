#pragma once
/// \file
/// The Lua sandbox a mission runs in. One lua_State per mission; every chunk (the mission,
/// its `require`d helpers, text given to `load`) runs with the same environment table, the
/// mission's globals. What that environment offers:
///
///   base     assert error ipairs next pairs pcall xpcall select type tostring tonumber
///            getmetatable setmetatable rawequal rawget rawlen rawset _VERSION _G
///            load (text chunks only, in the mission's environment)
///            collectgarbage ("collect", "count", "step", "isrunning" only)
///            require (the project's mission helpers only, require_loader.h)
///            print (= log.info, installed by the mission API)
///   string   without string.dump; find/match/gmatch/gsub bounded (pattern_guard.h)
///   table math utf8 coroutine
///   os       os.clock only
/// Absent: io, os (but clock), package, debug, dofile, loadfile, string.dump, warn.
///
/// Library and API tables (string, table, math, utf8, coroutine, os, eel, mission, log, ...)
/// are read-only proxies: assignment raises, rawset raises, their metatables are protected
/// (__metatable), pairs() still lists them. Their names are reserved globals (`eel = 1`
/// raises). The string metatable is protected too, so getmetatable("").__index cannot be
/// replaced.
///
/// Example (in protected mode, on a fresh state):
///   open_sandbox(L, {"scripts/missions/lib", 1e8});
///   lua_newtable(L); ... ; make_read_only(L, "eel"); set_reserved_global(L, "eel");
///   load_mission_chunk(L, text, size, "@square.lua");  // function with _ENV = mission env

#include <cstddef>
#include <string>

struct lua_State;

namespace anguilla::mission {

struct SandboxConfig {
  std::string lib_dir;         ///< folder `require` loads from; "" disables require
  double pattern_steps = 1e8;  ///< Budgets::pattern_steps
};

/// Opens the sandboxed libraries in the fresh state L and creates the mission environment.
/// Raises (lua_error) on memory errors: call it in protected mode. Leaves the stack as is.
void open_sandbox(lua_State* L, const SandboxConfig& config);

/// Pushes the mission environment (the _ENV of every mission chunk).
void push_mission_env(lua_State* L);

/// Replaces the table at the top of the stack by a read-only proxy named `name` (used in
/// messages: "eel.forward is read-only").
void make_read_only(lua_State* L, const char* name);

/// Pops the value at the top and makes it the reserved global `name`.
void set_reserved_global(lua_State* L, const char* name);

/// Loads a text chunk (never bytecode) and sets its _ENV to the mission environment.
/// Returns the lua_load status; pushes the function, or the error message.
int load_mission_chunk(lua_State* L, const char* text, std::size_t size, const char* chunkname);

}  // namespace anguilla::mission
