#pragma once
/// \file
/// `require` for missions: loads mission helpers from a search path of library folders, the
/// first that has the module wins (`anguilla run`: the mission's own folder's lib/, then the
/// installed or source tree's missions/lib), sandboxed like the mission (text only, the
/// mission's environment). The path is the folders joined with ':' ("/home/op/m/lib:/usr/share/
/// anguilla/missions/lib"); a folder that does not exist is skipped.
/// A module name is dot-separated identifiers: require("geometry") loads
/// <lib>/geometry.lua, require("nav.legs") <lib>/nav/legs.lua. Anything else (a
/// path, "..", a name outside the folder through a symbolic link, a file over 1 MiB) is an
/// error naming the module. Each module runs once; its result is cached; a module requiring
/// itself (directly or not) is an error. A module's top level cannot wait for a motion.
///
/// Example (Lua):
///   local geometry = require("geometry")
///   for _, leg in ipairs(geometry.legs(7.5, eel.limits.forward)) do ... end

#include <filesystem>
#include <string>
#include <vector>

struct lua_State;

namespace anguilla::mission {

/// The folders of a ':'-separated library path, in order (empty parts dropped).
std::vector<std::string> library_folders(const std::string& lib_path);

/// The file module `name` resolves to in the first folder of `lib_path` that has it. Throws
/// std::invalid_argument naming the module and the reason (invalid name, no such module in any
/// folder (each named), outside its folder, too large).
std::filesystem::path resolve_module(const std::string& lib_path, const std::string& name);

/// Pushes the sandbox's `require` function for `lib_dir` ("" = require is disabled).
/// Raises on memory errors (call in protected mode).
void install_require(lua_State* L, const std::string& lib_dir);

}  // namespace anguilla::mission
