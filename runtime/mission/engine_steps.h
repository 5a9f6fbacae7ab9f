#pragma once
/// \file
/// The engine's steps that touch Lua (internal to runtime/mission): the count hook, the
/// panic handler, and the small lua_CFunctions the engine runs in protected mode
/// (MissionEngine::protected_call) to build the state, start threads and describe errors.
/// Anything that may allocate Lua memory runs inside one of these, never bare on the
/// engine's thread (an unprotected Lua error would be a panic).

#include <cstddef>
#include <string>

#include <nlohmann/json.hpp>

#include "runtime/mission/budgets.h"
#include "runtime/mission/motion_args.h"
#include "runtime/mission/sandbox.h"

struct lua_State;
struct lua_Debug;

namespace anguilla::mission::engine_steps {

constexpr std::size_t kMaxMissionBytes = 4 << 20;

/// The count hook: budgets and abort requests. Once the mission must die it raises at every
/// instruction, call and return, so no pcall or xpcall handler can run on.
void budget_hook(lua_State* L, lua_Debug* ar);
/// lua_atpanic: quick-stops the backend, then aborts the process (never expected).
int on_panic(lua_State* L);

/// setup_fn(SetupArgs*): sandbox, APIs, the mission chunk, its body thread.
struct SetupArgs {
  SandboxConfig sandbox;
  const MotionLimits* limits = nullptr;
  bool test_api = false;
  const std::string* text = nullptr;
  std::string chunkname;
  bool syntax_error = false;  ///< out: the chunk did not load
  lua_State* body = nullptr;  ///< out
};
int setup_fn(lua_State* L);

/// The on_abort handler list and registered tests, as threads to resume.
struct ThreadArgs {
  std::size_t index = 0;  ///< 1-based entry of the list
  const char* reason = nullptr;
  lua_State* thread = nullptr;  ///< out
  std::size_t count = 0;        ///< out (count_handlers_fn)
};
int count_handlers_fn(lua_State* L);  ///< ThreadArgs::count = number of on_abort handlers
int start_handler_fn(lua_State* L);   ///< a thread running handler `index` with `reason`
int start_test_fn(lua_State* L);      ///< a thread running registered test `index`
int collect_garbage_fn(lua_State* L);

/// describe_fn(thread, Described*): the error object of a dead thread and its traceback.
struct Described {
  std::string message;
  std::string traceback;
};
int describe_fn(lua_State* L);

/// Splits "file.lua:12: message" into ("file.lua:12", "message"). An error re-raised on its
/// way out (coroutine.wrap prefixes its caller's position) keeps the innermost position:
/// "a.lua:13: a.lua:9: why" gives ("a.lua:9", "why").
bool split_where(const std::string& message, std::string& where, std::string& rest);

nlohmann::json budgets_json(const Budgets& b);

}  // namespace anguilla::mission::engine_steps
