#pragma once
/// \file
/// `require` for missions: loads the project's own mission helpers from one configured folder
/// (scripts/missions/lib), sandboxed like the mission (text only, the mission's environment).
/// A module name is dot-separated identifiers: require("geometry") loads
/// <lib_dir>/geometry.lua, require("nav.legs") <lib_dir>/nav/legs.lua. Anything else (a
/// path, "..", a name outside the folder through a symbolic link, a file over 1 MiB) is an
/// error naming the module. Each module runs once; its result is cached; a module requiring
/// itself (directly or not) is an error. A module's top level cannot wait for a motion.
///
/// Example (Lua):
///   local geometry = require("geometry")
///   for _, leg in ipairs(geometry.legs(7.5, eel.limits.forward)) do ... end

#include <filesystem>
#include <string>

struct lua_State;

namespace anguilla::mission {

/// The file module `name` resolves to inside `lib_dir`. Throws std::invalid_argument naming
/// the module and the reason (invalid name, no such module, outside the folder, too large).
std::filesystem::path resolve_module(const std::string& lib_dir, const std::string& name);

/// Pushes the sandbox's `require` function for `lib_dir` ("" = require is disabled).
/// Raises on memory errors (call in protected mode).
void install_require(lua_State* L, const std::string& lib_dir);

}  // namespace anguilla::mission
