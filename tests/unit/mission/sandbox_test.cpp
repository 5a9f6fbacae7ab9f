// The sandbox: what a mission can reach (and cannot), read-only API tables, text-only load,
// require from the mission library folder only.
#include "runtime/mission/sandbox.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "runtime/mission/require_loader.h"
#include "tests/support/mission_runs.h"

namespace anguilla::mission {
namespace {

namespace fs = std::filesystem;
using testing::MissionRun;
using testing::run_source;
using testing::ScriptedBackend;

// Lua helper: refuses(f, text) passes if f() raises an error containing text.
const char* kRefuses = R"(
local function refuses(f, text)
  local ok, err = pcall(f)
  assert(not ok, "no error for: " .. text)
  assert(tostring(err):find(text, 1, true), "wrong error: " .. tostring(err) .. " / " .. text)
end
)";

MissionRun run_checked(const std::string& body, ScriptedBackend& b) {
  return run_source(std::string(kRefuses) + body, b);
}

TEST(Sandbox, OffersOnlyTheAllowedLibraries) {
  ScriptedBackend b;
  const MissionRun run = run_checked(R"(
assert(io == nil and debug == nil and package == nil, "io/debug/package")
assert(dofile == nil and loadfile == nil and warn == nil, "dofile/loadfile/warn")
assert(string.dump == nil, "string.dump")
assert(os.execute == nil and os.getenv == nil and os.remove == nil and os.exit == nil, "os")
assert(type(os.clock()) == "number", "os.clock")
assert(type(string.format) == "function" and type(table.concat) == "function", "string/table")
assert(math.floor(2.5) == 2 and utf8.char(72) == "H", "math/utf8")
assert(type(coroutine.wrap) == "function", "coroutine")
assert(type(collectgarbage("count")) == "number", "collectgarbage count")
refuses(function() collectgarbage("stop") end, 'collectgarbage("stop") is not available')
x = 1
function f() return x + 1 end
assert(f() == 2 and _G.x == 1, "globals")
)",
                                     b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
}

TEST(Sandbox, ApiAndLibraryTablesAreReadOnly) {
  ScriptedBackend b;
  const MissionRun run = run_checked(R"(
refuses(function() eel.forward = nil end, "eel.forward is read-only")
refuses(function() eel.fly = function() end end, "eel.fly is read-only")
refuses(function() eel.limits.forward = 10 end, "eel.limits.forward is read-only")
refuses(function() rawset(eel, "forward", print) end, "rawset: eel is read-only")
refuses(function() rawset(eel.limits, "forward", 10) end, "rawset: eel.limits is read-only")
refuses(function() setmetatable(eel, {}) end, "cannot change a protected metatable")
assert(getmetatable(eel) == "read-only", "eel's metatable is hidden")
assert(getmetatable("") == "read-only", "the string metatable is hidden")
refuses(function() getmetatable("").__index = {} end, "attempt to index a string value")
refuses(function() string.rep = nil end, "string.rep is read-only")
refuses(function() rawset(string, "rep", print) end, "rawset: string is read-only")
refuses(function() math.pi = 3 end, "math.pi is read-only")
refuses(function() mission.param = nil end, "mission.param is read-only")
refuses(function() log.info = print end, "log.info is read-only")
refuses(function() table.insert(eel, 1) end, "eel is read-only")
refuses(function() eel = {} end, "cannot assign to global 'eel'")
refuses(function() string = {} end, "cannot assign to global 'string'")
refuses(function() rawset(_G, "eel", {}) end, "rawset: global 'eel' is reserved")
refuses(function() setmetatable(_G, nil) end, "cannot change a protected metatable")
local names = {}
for k in pairs(eel) do names[#names + 1] = k end
table.sort(names)
assert(table.concat(names, ",") ==
       "forward,go_to,hold,limits,parallel,state,stop,turn,wait,wait_until", table.concat(names, ","))
assert(("abc"):upper() == "ABC", "string methods still work")
eel.forward{distance = 1}
)",
                                     b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  ASSERT_EQ(b.motions().size(), 1u);  // the real eel.forward, untouched
}

TEST(Sandbox, LoadRunsTextInTheMissionsEnvironmentOnly) {
  ScriptedBackend b;
  const MissionRun run = run_checked(R"(
x = 5
assert(load("return x")() == 5, "sees the mission's globals")
load("y = 7")()
assert(y == 7, "writes the mission's globals")
assert(load("return _ENV")() == _G, "same environment")
assert(load("return eel")() == eel, "same API")
local f, err = load("\27LuaT\0\25\147\13\10\26\10")
assert(f == nil and err:find("attempt to load a binary chunk", 1, true), err)
refuses(function() load("return 1", "x", "b") end, "missions may load text chunks only")
refuses(function() load("return 1", "x", "bt") end, "missions may load text chunks only")
refuses(function() load("return 1", "x", "t", {}) end, "the env argument is not available")
local g, syntax = load("return +", "=snippet")
assert(g == nil and syntax:find("snippet:1:", 1, true), syntax)
local parts = {"return ", "40 + 2"}
local i = 0
assert(load(function() i = i + 1; return parts[i] end)() == 42, "reader function")
)",
                                     b);
  EXPECT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
}

TEST(Sandbox, MotionsOnlyFromTheMissionBody) {
  ScriptedBackend b;
  const MissionRun run = run_checked(R"(
refuses(function() coroutine.wrap(eel.forward)({distance = 1}) end,
        "motions run in the mission body only")
refuses(function()
  local co = coroutine.wrap(function() coroutine.yield(1); eel.turn{angle = 1} end)
  co(); co()
end, "eel.turn: motions run in the mission body only")
refuses(function() table.sort({3, 2, 1}, function(a, b) eel.forward{distance = 1}; return a < b end) end,
        "eel.forward cannot be called here")
refuses(function() string.gsub("ab", ".", function() eel.hold{seconds = 1} end) end,
        "eel.hold cannot be called here")
refuses(function() eel.wait_until(function() coroutine.wrap(eel.stop)() end, {timeout = 1}) end,
        "eel.stop: motions run in the mission body only")
-- A metamethod called from Lua code may wait (Lua 5.4 metamethods can yield).
local lazy = setmetatable({}, {__index = function(_, k) eel.hold{seconds = 1}; return k end})
assert(lazy.anything == "anything")
)",
                                     b);
  ASSERT_EQ(run.outcome.status, OutcomeStatus::kCompleted) << run.outcome.reason;
  ASSERT_EQ(b.motions().size(), 1u);
  EXPECT_EQ(b.motions()[0].kind, MotionKind::kHold);
}

class RequireTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("anguilla_require_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    lib_ = root_ / "lib";
    fs::create_directories(lib_ / "nav");
    write(lib_ / "geometry.lua",
          "loads = (loads or 0) + 1\nlocal M = {}\nfunction M.double(x) return 2 * x end\n"
          "return M\n");
    write(lib_ / "nav" / "legs.lua",
          "local g = require('geometry')\nreturn {four = function() return g.double(2) end}\n");
    write(lib_ / "broken.lua", "local x = = 1\n");
    write(lib_ / "moves.lua", "eel.forward{distance = 1}\nreturn true\n");
    write(lib_ / "loop_a.lua", "return require('loop_b')\n");
    write(lib_ / "loop_b.lua", "return require('loop_a')\n");
    write(lib_ / "fails.lua", "error('module failed')\n");
    write(root_ / "secret.lua", "return 'outside'\n");
    fs::create_symlink(root_ / "secret.lua", lib_ / "link.lua");
  }
  void TearDown() override { fs::remove_all(root_); }
  static void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }
  MissionRun run(const std::string& body, ScriptedBackend& b) {
    MissionOptions o = testing::source_options(std::string(kRefuses) + body);
    o.lib_dir = lib_.string();
    return testing::run_options(o, b);
  }
  fs::path root_, lib_;
};

TEST_F(RequireTest, LoadsHelpersOnceAndSandboxed) {
  ScriptedBackend b;
  const MissionRun r = run(R"(
local geometry = require("geometry")
assert(geometry.double(3) == 6, "geometry")
assert(require("nav.legs").four() == 4, "nested module using another")
assert(require("geometry") == geometry and loads == 1, "cached, ran once")
)",
                           b);
  EXPECT_EQ(r.outcome.status, OutcomeStatus::kCompleted) << r.outcome.reason;
}

TEST_F(RequireTest, RefusesAnythingButModulesOfTheFolder) {
  ScriptedBackend b;
  const MissionRun r = run(R"(
refuses(function() require("../secret") end, "not a module name")
refuses(function() require("nav/legs") end, "not a module name")
refuses(function() require("/etc/passwd") end, "not a module name")
refuses(function() require("os") end, "no module os.lua in")
refuses(function() require("missing") end, "no module missing.lua in")
refuses(function() require("link") end, "leads outside the mission library folder")
refuses(function() require("broken") end, "lib/broken.lua:1:")
refuses(function() require("fails") end, "lib/fails.lua:1: module failed")
refuses(function() require("fails") end, "lib/fails.lua:1: module failed")
refuses(function() require("loop_a") end, "circular require")
refuses(function() require("moves") end, "eel.forward cannot be called here")
)",
                           b);
  EXPECT_EQ(r.outcome.status, OutcomeStatus::kCompleted) << r.outcome.reason;
  EXPECT_TRUE(b.motions().empty());
}

TEST(Require, DisabledWithoutAFolder) {
  ScriptedBackend b;
  const MissionRun r = run_source("require('geometry')", b);
  EXPECT_EQ(r.outcome.status, OutcomeStatus::kFailed);
  EXPECT_NE(r.outcome.reason.find("require is disabled"), std::string::npos);
  EXPECT_EQ(r.outcome.where, "mission.lua:1");
}

TEST(Require, ResolveModuleNamesTheProblem) {
  EXPECT_THROW(resolve_module("/nonexistent_folder_xyz", "geometry"), std::invalid_argument);
  try {
    resolve_module(ANGUILLA_SOURCE_DIR "/scripts/missions/lib", "geo..metry");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not a module name"), std::string::npos);
  }
}

// The library path: the first folder that has the module wins (a mission's own lib/ before
// the shipped one), folders that are not there are skipped, and a module in none is an error
// naming every folder searched.
TEST(Require, TheFirstFolderOfThePathThatHasTheModuleWins) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("anguilla_require_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "own");
  std::ofstream(dir / "own" / "geometry.lua") << "return {own = true}\n";
  const std::string shipped = ANGUILLA_SOURCE_DIR "/scripts/missions/lib";
  const std::string own = (dir / "own").string();
  EXPECT_EQ(library_folders(own + ":" + shipped), (std::vector<std::string>{own, shipped}));
  EXPECT_EQ(library_folders("::a::b:"), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(resolve_module(own + ":" + shipped, "geometry"), fs::canonical(dir / "own" / "geometry.lua"));
  EXPECT_EQ(resolve_module(shipped + ":" + own, "geometry"), fs::canonical(shipped + "/geometry.lua"));
  // A folder that is not there is skipped (a mission without a lib/ of its own).
  const std::string missing = (dir / "missing").string();
  EXPECT_EQ(resolve_module(missing + ":" + shipped, "geometry"), fs::canonical(shipped + "/geometry.lua"));
  try {
    resolve_module(missing + ":" + own, "nav.legs");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("no module nav/legs.lua in"), std::string::npos) << what;
    EXPECT_NE(what.find(missing + " (not there)"), std::string::npos) << what;
    EXPECT_NE(what.find(fs::canonical(own).string()), std::string::npos) << what;
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace anguilla::mission
