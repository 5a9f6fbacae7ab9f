#include "runtime/mission/sandbox.h"

#include <cstring>

#include <lua.hpp>

#include "runtime/mission/pattern_guard.h"
#include "runtime/mission/require_loader.h"

namespace anguilla::mission {

namespace {

// Registry keys.
constexpr const char* kEnvKey = "anguilla.env";            // the mission environment E
constexpr const char* kBaseKey = "anguilla.base";          // reserved globals B (E's __index)
constexpr const char* kReadOnlyKey = "anguilla.readonly";  // proxy -> name

constexpr const char* kProtected = "read-only";  // what getmetatable returns

// Every function below is a lua_CFunction or is called from one: no C++ object with a
// destructor lives in these frames, because Lua errors are longjmps.

int readonly_newindex(lua_State* L) {
  const char* name = lua_tostring(L, lua_upvalueindex(1));
  if (lua_type(L, 2) == LUA_TSTRING) {
    return luaL_error(L, "%s.%s is read-only (the mission API cannot be changed)", name,
                      lua_tostring(L, 2));
  }
  return luaL_error(L, "%s is read-only (the mission API cannot be changed)", name);
}

int readonly_next(lua_State* L) {  // upvalue 1: the real table
  lua_settop(L, 2);
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushvalue(L, 2);
  if (lua_next(L, 3) == 0) {
    lua_pushnil(L);
    return 1;
  }
  return 2;
}

int readonly_pairs(lua_State* L) {  // upvalue 1: the real table; never hands it out
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_pushcclosure(L, readonly_next, 1);
  lua_pushvalue(L, 1);
  lua_pushnil(L);
  return 3;
}

/// E's __newindex: globals are the mission's, except the reserved names.
int env_newindex(lua_State* L) {  // upvalue 1: B
  if (lua_type(L, 2) == LUA_TSTRING) {
    lua_pushvalue(L, 2);
    if (lua_rawget(L, lua_upvalueindex(1)) != LUA_TNIL) {
      return luaL_error(L,
                        "cannot assign to global '%s': it is part of the mission API or the "
                        "standard library (read-only; use a local of another name)",
                        lua_tostring(L, 2));
    }
    lua_pop(L, 1);
  }
  lua_settop(L, 3);
  lua_rawset(L, 1);
  return 0;
}

/// rawset that refuses read-only proxies and reserved globals.
int sandbox_rawset(lua_State* L) {  // upvalue 1: original rawset
  if (lua_type(L, 1) == LUA_TTABLE) {
    lua_getfield(L, LUA_REGISTRYINDEX, kReadOnlyKey);
    lua_pushvalue(L, 1);
    if (lua_rawget(L, -2) == LUA_TSTRING) {
      return luaL_error(L, "rawset: %s is read-only (the mission API cannot be changed)",
                        lua_tostring(L, -1));
    }
    lua_pop(L, 2);
    lua_getfield(L, LUA_REGISTRYINDEX, kEnvKey);
    const bool is_env = lua_rawequal(L, 1, -1) != 0;
    lua_pop(L, 1);
    if (is_env && lua_type(L, 2) == LUA_TSTRING) {
      lua_getfield(L, LUA_REGISTRYINDEX, kBaseKey);
      lua_pushvalue(L, 2);
      if (lua_rawget(L, -2) != LUA_TNIL) {
        return luaL_error(L, "rawset: global '%s' is reserved (read-only)", lua_tostring(L, 2));
      }
      lua_pop(L, 2);
    }
  }
  return lua_tocfunction(L, lua_upvalueindex(1))(L);
}

/// load(chunk [, chunkname [, mode]]): text only, always in the mission environment.
int sandbox_load(lua_State* L) {  // upvalue 1: original load
  const int top = lua_gettop(L);
  if (top >= 3 && !lua_isnil(L, 3)) {
    const char* mode = lua_type(L, 3) == LUA_TSTRING ? lua_tostring(L, 3) : nullptr;
    if (mode == nullptr || std::strcmp(mode, "t") != 0) {
      return luaL_error(L,
                        "load: mode must be \"t\": missions may load text chunks only, "
                        "never bytecode");
    }
  }
  if (top >= 4) {
    return luaL_error(L,
                      "load: the env argument is not available in missions (loaded chunks "
                      "run in the mission's environment)");
  }
  lua_settop(L, 2);
  lua_pushliteral(L, "t");
  push_mission_env(L);
  return lua_tocfunction(L, lua_upvalueindex(1))(L);
}

int sandbox_collectgarbage(lua_State* L) {  // upvalue 1: original collectgarbage
  const char* option = luaL_optstring(L, 1, "collect");
  for (const char* allowed : {"collect", "count", "step", "isrunning"}) {
    if (std::strcmp(option, allowed) == 0) return lua_tocfunction(L, lua_upvalueindex(1))(L);
  }
  return luaL_error(L,
                    "collectgarbage(\"%s\") is not available in missions (only \"collect\", "
                    "\"count\", \"step\", \"isrunning\")",
                    option);
}

/// Copies field `name` of the table at `from` into the table at `to` (absolute indices).
void copy_field(lua_State* L, int from, int to, const char* name) {
  lua_getfield(L, from, name);
  lua_setfield(L, to, name);
}

/// Wraps the C function field `name` of table `from` in `wrapper` (upvalue 1 = original)
/// and stores it in table `to`.
void wrap_field(lua_State* L, int from, int to, const char* name, lua_CFunction wrapper) {
  lua_getfield(L, from, name);
  lua_pushcclosure(L, wrapper, 1);
  lua_setfield(L, to, name);
}

/// Opens library `name` with `open` (not as a global), leaves its table on the stack.
void open_library(lua_State* L, const char* name, lua_CFunction open) {
  luaL_requiref(L, name, open, 0);
}

}  // namespace

void push_mission_env(lua_State* L) { lua_getfield(L, LUA_REGISTRYINDEX, kEnvKey); }

void make_read_only(lua_State* L, const char* name) {
  const int real = lua_gettop(L);
  lua_newtable(L);  // the proxy
  const int proxy = lua_gettop(L);
  lua_createtable(L, 0, 4);
  lua_pushvalue(L, real);
  lua_setfield(L, -2, "__index");
  lua_pushstring(L, name);
  lua_pushcclosure(L, readonly_newindex, 1);
  lua_setfield(L, -2, "__newindex");
  lua_pushvalue(L, real);
  lua_pushcclosure(L, readonly_pairs, 1);
  lua_setfield(L, -2, "__pairs");
  lua_pushstring(L, kProtected);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, proxy);
  lua_getfield(L, LUA_REGISTRYINDEX, kReadOnlyKey);
  lua_pushvalue(L, proxy);
  lua_pushstring(L, name);
  lua_rawset(L, -3);
  lua_pop(L, 1);
  lua_replace(L, real);  // the proxy takes the real table's slot
}

void set_reserved_global(lua_State* L, const char* name) {
  lua_getfield(L, LUA_REGISTRYINDEX, kBaseKey);
  lua_insert(L, -2);
  lua_setfield(L, -2, name);
  lua_pop(L, 1);
}

void open_sandbox(lua_State* L, const SandboxConfig& config) {
  const int top = lua_gettop(L);
  lua_newtable(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kReadOnlyKey);

  // B: the reserved globals, reached through E's __index.
  lua_newtable(L);
  const int base = lua_gettop(L);
  lua_pushvalue(L, base);
  lua_setfield(L, LUA_REGISTRYINDEX, kBaseKey);

  // E: the mission's globals.
  lua_newtable(L);
  const int env = lua_gettop(L);
  lua_pushvalue(L, env);
  lua_setfield(L, LUA_REGISTRYINDEX, kEnvKey);
  lua_pushvalue(L, env);
  lua_setfield(L, env, "_G");
  lua_createtable(L, 0, 3);
  lua_pushvalue(L, base);
  lua_setfield(L, -2, "__index");
  lua_pushvalue(L, base);
  lua_pushcclosure(L, env_newindex, 1);
  lua_setfield(L, -2, "__newindex");
  lua_pushstring(L, kProtected);
  lua_setfield(L, -2, "__metatable");
  lua_setmetatable(L, env);

  // The base library opens into the real global table, which no mission chunk ever sees
  // (every chunk gets E as _ENV); take what is allowed, then strip the real table too.
  luaL_requiref(L, "_G", luaopen_base, 1);
  const int real_globals = lua_gettop(L);
  for (const char* name : {"assert", "error", "ipairs", "next", "pairs", "pcall", "xpcall",
                           "select", "type", "tostring", "tonumber", "getmetatable", "setmetatable",
                           "rawequal", "rawget", "rawlen", "_VERSION"}) {
    copy_field(L, real_globals, base, name);
  }
  wrap_field(L, real_globals, base, "rawset", sandbox_rawset);
  wrap_field(L, real_globals, base, "load", sandbox_load);
  wrap_field(L, real_globals, base, "collectgarbage", sandbox_collectgarbage);
  for (const char* name :
       {"dofile", "loadfile", "load", "rawset", "collectgarbage", "warn", "print", "require"}) {
    lua_pushnil(L);
    lua_setfield(L, real_globals, name);
  }
  lua_settop(L, env);

  // string: no dump, bounded patterns, and a protected string metatable.
  open_library(L, LUA_STRLIBNAME, luaopen_string);
  const int string_table = lua_gettop(L);
  lua_pushnil(L);
  lua_setfield(L, string_table, "dump");
  guard_pattern_functions(L, string_table, config.pattern_steps);
  lua_pushliteral(L, "");
  lua_getmetatable(L, -1);
  lua_pushstring(L, kProtected);
  lua_setfield(L, -2, "__metatable");
  lua_pop(L, 2);
  make_read_only(L, "string");
  set_reserved_global(L, "string");

  const struct {
    const char* name;
    lua_CFunction open;
  } libraries[] = {{LUA_TABLIBNAME, luaopen_table},
                   {LUA_MATHLIBNAME, luaopen_math},
                   {LUA_UTF8LIBNAME, luaopen_utf8},
                   {LUA_COLIBNAME, luaopen_coroutine}};
  for (const auto& lib : libraries) {
    open_library(L, lib.name, lib.open);
    make_read_only(L, lib.name);
    set_reserved_global(L, lib.name);
  }

  // os: a clock only.
  open_library(L, LUA_OSLIBNAME, luaopen_os);
  lua_createtable(L, 0, 1);
  copy_field(L, lua_gettop(L) - 1, lua_gettop(L), "clock");
  make_read_only(L, "os");
  set_reserved_global(L, "os");
  lua_pop(L, 1);

  install_require(L, config.lib_dir);
  set_reserved_global(L, "require");
  lua_settop(L, top);
}

int load_mission_chunk(lua_State* L, const char* text, std::size_t size, const char* chunkname) {
  // A UTF-8 byte order mark (editors on Windows save one) is skipped, as plain Lua's
  // luaL_loadfile does: it was "syntax error near '<\239>'".
  if (size >= 3 && static_cast<unsigned char>(text[0]) == 0xEF &&
      static_cast<unsigned char>(text[1]) == 0xBB && static_cast<unsigned char>(text[2]) == 0xBF) {
    text += 3;
    size -= 3;
  }
  const int status = luaL_loadbufferx(L, text, size, chunkname, "t");
  if (status != LUA_OK) return status;
  push_mission_env(L);
  lua_setupvalue(L, -2, 1);
  return LUA_OK;
}

}  // namespace anguilla::mission
