#include "runtime/mission/engine_steps.h"

#include <cstdio>
#include <cstdlib>
#include <regex>

#include <lua.hpp>

#include "runtime/mission/eel_api.h"
#include "runtime/mission/lua_values.h"
#include "runtime/mission/mission_api.h"
#include "runtime/mission/mission_context.h"
#include "runtime/mission/test_api.h"

namespace anguilla::mission::engine_steps {

namespace {
constexpr const char* kBodyKey = "anguilla.body";
constexpr const char* kTestBodyKey = "anguilla.test_body";
constexpr const char* kHandlerKey = "anguilla.handler";
}  // namespace

void budget_hook(lua_State* L, lua_Debug* ar) {
  MissionContext& c = MissionContext::from(L);
  if (ar->event == LUA_HOOKCOUNT && !c.kill.active) {
    c.meter.add_instructions(static_cast<std::uint64_t>(lua_gethookcount(L)));
  }
  if (c.must_die(L, ar)) {
    lua_sethook(L, budget_hook, LUA_MASKCOUNT | LUA_MASKCALL | LUA_MASKRET, 1);
    lua_pushlstring(L, c.kill.reason.data(), c.kill.reason.size());
    lua_error(L);
  }
}

int on_panic(lua_State* L) {
  const char* message = lua_type(L, -1) == LUA_TSTRING ? lua_tostring(L, -1) : "?";
  std::fprintf(stderr, "anguilla mission: Lua panic (unprotected error): %s\n", message);
  try {
    MissionContext::from(L).backend.quick_stop(std::string("Lua panic: ") + message);
  } catch (...) {
  }
  std::abort();
}

int setup_fn(lua_State* L) {
  auto* a = static_cast<SetupArgs*>(lua_touserdata(L, 1));
  open_sandbox(L, a->sandbox);
  install_eel_api(L, *a->limits);
  install_mission_api(L);
  if (a->test_api) install_test_api(L);
  if (load_mission_chunk(L, a->text->data(), a->text->size(), a->chunkname.c_str()) != LUA_OK) {
    a->syntax_error = true;
    return lua_error(L);
  }
  lua_State* body = lua_newthread(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kBodyKey);
  lua_xmove(L, body, 1);
  a->body = body;
  return 0;
}

int count_handlers_fn(lua_State* L) {
  auto* a = static_cast<ThreadArgs*>(lua_touserdata(L, 1));
  push_abort_handlers(L);
  a->count = lua_rawlen(L, -1);
  return 0;
}

int start_handler_fn(lua_State* L) {
  auto* a = static_cast<ThreadArgs*>(lua_touserdata(L, 1));
  lua_State* thread = lua_newthread(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kHandlerKey);
  push_abort_handlers(L);
  lua_rawgeti(L, -1, static_cast<lua_Integer>(a->index));
  lua_pushstring(L, a->reason);
  lua_xmove(L, thread, 2);
  a->thread = thread;
  return 0;
}

int start_test_fn(lua_State* L) {
  auto* a = static_cast<ThreadArgs*>(lua_touserdata(L, 1));
  push_registered_tests(L);
  if (lua_rawgeti(L, -1, static_cast<lua_Integer>(a->index)) != LUA_TTABLE) return 0;
  lua_State* thread = lua_newthread(L);
  lua_setfield(L, LUA_REGISTRYINDEX, kTestBodyKey);
  lua_getfield(L, -1, "fn");
  lua_xmove(L, thread, 1);
  a->thread = thread;
  return 0;
}

int collect_garbage_fn(lua_State* L) {
  lua_gc(L, LUA_GCCOLLECT);
  return 0;
}

int describe_fn(lua_State* L) {
  auto* thread = static_cast<lua_State*>(lua_touserdata(L, 1));
  auto* out = static_cast<Described*>(lua_touserdata(L, 2));
  try {
    if (lua_type(thread, -1) == LUA_TSTRING) {
      std::size_t n = 0;
      const char* s = lua_tolstring(thread, -1, &n);
      out->message.assign(s, n);
    } else if (lua_type(thread, -1) == LUA_TNUMBER) {
      out->message = format_number(lua_tonumber(thread, -1));
    } else {
      out->message = std::string("(error object is a ") +
                     lua_typename(thread, lua_type(thread, -1)) + " value)";
    }
  } catch (...) {
  }
  luaL_traceback(L, thread, nullptr, 0);
  try {
    out->traceback = lua_tostring(L, -1);
  } catch (...) {
  }
  return 0;
}

bool split_where(const std::string& message, std::string& where, std::string& rest) {
  static const std::regex kPrefix(R"(^([^\s:][^:\n]*):(\d+): ([\s\S]*)$)");
  std::smatch m;
  if (!std::regex_match(message, m, kPrefix)) return false;
  where = m[1].str() + ":" + m[2].str();
  rest = m[3].str();
  std::string inner_where, inner_rest;
  if (split_where(rest, inner_where, inner_rest)) {
    where = inner_where;
    rest = inner_rest;
  }
  return true;
}

nlohmann::json budgets_json(const Budgets& b) {
  return {{"instructions", b.instructions},
          {"wall_s", b.wall_s},
          {"memory_bytes", b.memory_bytes},
          {"pattern_steps", b.pattern_steps},
          {"abort_instructions", b.abort_instructions},
          {"abort_wall_s", b.abort_wall_s},
          {"abort_memory_bytes", b.abort_memory_bytes}};
}

}  // namespace anguilla::mission::engine_steps
