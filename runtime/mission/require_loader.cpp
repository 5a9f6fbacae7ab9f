#include "runtime/mission/require_loader.h"

#include <algorithm>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <vector>

#include <fmt/format.h>

#include <lua.hpp>

#include "runtime/mission/sandbox.h"

namespace anguilla::mission {

namespace fs = std::filesystem;

namespace {

constexpr std::uintmax_t kMaxModuleBytes = 1 << 20;

bool valid_module_name(const std::string& name) {
  if (name.empty() || name.size() > 128) return false;
  bool start = true;
  for (char c : name) {
    const bool alpha = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (c == '.') {
      if (start) return false;
      start = true;
    } else if (alpha || (digit && !start)) {
      start = false;
    } else {
      return false;
    }
  }
  return !start;
}

/// True if `inner` is `outer` or below it (both canonical).
bool is_within(const fs::path& outer, const fs::path& inner) {
  auto o = outer.begin();
  auto i = inner.begin();
  for (; o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *o != *i) return false;
  }
  return true;
}

}  // namespace

namespace {

/// The module in one library folder: its file, or nullopt when the folder has no such file.
std::optional<fs::path> module_in(const std::string& lib_dir, const std::string& name,
                                  const std::string& relative) {
  std::error_code ec;
  const fs::path root = fs::canonical(lib_dir, ec);
  if (ec) {
    throw std::invalid_argument("require(\"" + name + "\"): the mission library folder " + lib_dir +
                                " cannot be opened: " + ec.message());
  }
  const fs::path candidate = root / relative;
  if (!fs::exists(fs::symlink_status(candidate, ec))) return std::nullopt;
  const fs::path file = fs::canonical(candidate, ec);
  if (ec) {
    throw std::invalid_argument("require(\"" + name + "\"): " + candidate.string() +
                                " cannot be opened: " + ec.message());
  }
  if (!is_within(root, file)) {
    throw std::invalid_argument("require(\"" + name + "\"): " + candidate.string() +
                                " leads outside the mission library folder " + root.string());
  }
  if (!fs::is_regular_file(file, ec)) {
    throw std::invalid_argument("require(\"" + name + "\"): " + file.string() +
                                " is not a regular file");
  }
  if (fs::file_size(file, ec) > kMaxModuleBytes) {
    throw std::invalid_argument("require(\"" + name + "\"): " + file.string() +
                                " is larger than 1 MiB");
  }
  return file;
}

}  // namespace

std::vector<std::string> library_folders(const std::string& lib_path) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from <= lib_path.size()) {
    const std::size_t colon = std::min(lib_path.find(':', from), lib_path.size());
    if (colon > from) out.push_back(lib_path.substr(from, colon - from));
    from = colon + 1;
  }
  return out;
}

fs::path resolve_module(const std::string& lib_path, const std::string& name) {
  const std::vector<std::string> folders = library_folders(lib_path);
  if (folders.empty()) {
    throw std::invalid_argument("require(\"" + name +
                                "\"): require is disabled (no mission library folder is set)");
  }
  if (!valid_module_name(name)) {
    throw std::invalid_argument(
        "require(\"" + name +
        "\"): not a module name (dot-separated identifiers such as \"geometry\" or "
        "\"nav.legs\"; paths and \"..\" are not allowed)");
  }
  std::string relative = name;
  for (char& c : relative) {
    if (c == '.') c = '/';
  }
  relative += ".lua";
  std::string searched;
  for (const std::string& folder : folders) {
    std::error_code ec;
    const bool there = fs::exists(folder, ec);
    if (there)
      if (auto file = module_in(folder, name, relative)) return *file;
    searched += (searched.empty() ? "" : ", ") +
                (there ? fs::canonical(folder, ec).string() : folder + " (not there)");
  }
  throw std::invalid_argument("require(\"" + name + "\"): no module " + relative + " in " +
                              searched);
}

namespace {

// Scratch owned by the thread, so that no C++ object lives in the lua_CFunction's frame
// (a Lua error is a longjmp). A module's own require runs after its text was loaded.
thread_local std::string tl_text;
thread_local std::string tl_chunkname;
thread_local std::string tl_error;

/// Reads module `name` into tl_text / tl_chunkname; false with tl_error set on failure.
bool read_module(const std::string& lib_dir, const std::string& name) noexcept {
  try {
    const fs::path file = resolve_module(lib_dir, name);
    std::ifstream in(file, std::ios::binary);
    std::ostringstream text;
    text << in.rdbuf();
    if (!in.good() && !in.eof()) throw std::invalid_argument("cannot read " + file.string());
    tl_text = text.str();
    std::string relative = name;
    for (char& c : relative) {
      if (c == '.') c = '/';
    }
    // "@lib/geometry.lua": the name of the library folder it was found in, then its path there.
    fs::path folder_path = file;
    for (std::size_t k = 0, n = static_cast<std::size_t>(
                                std::count(relative.begin(), relative.end(), '/')) + 1;
         k < n; ++k)
      folder_path = folder_path.parent_path();
    std::string folder = folder_path.filename().string();
    if (folder.empty()) folder = "lib";
    tl_chunkname = fmt::format("@{}/{}.lua", folder, relative);
    return true;
  } catch (const std::exception& e) {
    tl_error = e.what();
    return false;
  }
}

bool read_module_from_lua(lua_State* L) {
  std::size_t n = 0;
  const char* name = lua_tolstring(L, 1, &n);
  const char* dir = lua_tostring(L, lua_upvalueindex(1));
  return read_module(dir, std::string(name, n));
}

int loading_sentinel = 0;  // its address marks a module being loaded

/// require(name). Upvalues: 1 = lib_dir, 2 = the cache table.
int sandbox_require(lua_State* L) {
  luaL_checkstring(L, 1);
  lua_settop(L, 1);
  lua_pushvalue(L, 1);
  const int cached = lua_rawget(L, lua_upvalueindex(2));  // 2
  if (cached == LUA_TLIGHTUSERDATA && lua_touserdata(L, 2) == &loading_sentinel) {
    return luaL_error(L, "require(\"%s\"): circular require (the module is still loading)",
                      lua_tostring(L, 1));
  }
  if (cached != LUA_TNIL) return 1;
  lua_pop(L, 1);
  if (!read_module_from_lua(L)) return luaL_error(L, "%s", tl_error.c_str());
  if (load_mission_chunk(L, tl_text.data(), tl_text.size(), tl_chunkname.c_str()) != LUA_OK) {
    return lua_error(L);  // the syntax error, "lib/geometry.lua:3: ..."
  }
  lua_pushvalue(L, 1);
  lua_pushlightuserdata(L, &loading_sentinel);
  lua_rawset(L, lua_upvalueindex(2));
  lua_pushvalue(L, 1);
  const int status = lua_pcall(L, 1, 1, 0);
  if (status != LUA_OK) {
    lua_pushvalue(L, 1);
    lua_pushnil(L);
    lua_rawset(L, lua_upvalueindex(2));
    return lua_error(L);  // the module's error, unchanged
  }
  if (lua_isnil(L, -1)) {
    lua_pop(L, 1);
    lua_pushboolean(L, 1);
  }
  lua_pushvalue(L, 1);
  lua_pushvalue(L, -2);
  lua_rawset(L, lua_upvalueindex(2));
  return 1;
}

}  // namespace

void install_require(lua_State* L, const std::string& lib_dir) {
  lua_pushlstring(L, lib_dir.data(), lib_dir.size());
  lua_newtable(L);
  lua_pushcclosure(L, sandbox_require, 2);
}

}  // namespace anguilla::mission
