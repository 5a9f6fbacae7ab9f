// Lua overhead of the mission engine:
//   BM_MotionCall         one eel.forward round trip (argument checks, the yield, the engine's
//                         hand-over, the result table) against a backend that completes at once
//   BM_MotionCallTranscript  the same with every line written to a transcript file
//   BM_MissionSetup       a fresh sandboxed state with the API, an empty mission, teardown
//   BM_LuaLoop*           a pure Lua loop: bare Lua 5.4, bare Lua with the same count hook,
//                         and inside the engine; time per 1000 VM instructions (counted
//                         exactly with a count-1 hook beforehand)
// Run: build/bin/mission_benchmark
#include <benchmark/benchmark.h>

#include <lua.hpp>

#include "runtime/mission/engine.h"

namespace anguilla::mission {
namespace {

/// Completes every motion at once and records nothing: the engine's cost alone.
class InstantBackend : public MissionBackend {
 public:
  std::uint64_t start_motion(const MotionRequest&) override { return ++id_; }
  std::optional<MotionResult> wait_motion(std::uint64_t, double) override {
    return MotionResult{true, "", 0.0, 0.0, 1, 0.0, {}, {}};
  }
  void stop(const std::string&) override {}
  void quick_stop(const std::string&) override {}
  void pause() override {}
  void resume() override {}
  EelState state() override { return EelState{}; }
  double now() override { return 0.0; }
  void log(const std::string&, const std::string&, const std::string&) override {}
  void checkpoint(const std::string&, const std::string&) override {}

 private:
  std::uint64_t id_ = 0;
};

MissionOptions options(const std::string& source) {
  MissionOptions o;
  o.path = "bench.lua";
  o.source = source;
  o.budgets.instructions = 1'000'000'000'000;
  o.budgets.wall_s = 1e6;
  return o;
}

constexpr int kMotions = 10000;

void BM_MotionCall(benchmark::State& state) {
  const MissionOptions o =
      options("for i = 1, " + std::to_string(kMotions) + " do eel.forward{distance = 1} end");
  InstantBackend backend;
  for (auto _ : state) {
    const MissionOutcome out = run_mission(o, backend);
    if (out.status != OutcomeStatus::kCompleted) state.SkipWithError(out.reason.c_str());
  }
  state.counters["per_motion"] =
      benchmark::Counter(static_cast<double>(kMotions) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MotionCall)->Unit(benchmark::kMillisecond);

void BM_MotionCallTranscript(benchmark::State& state) {
  const MissionOptions o =
      options("for i = 1, " + std::to_string(kMotions) + " do eel.forward{distance = 1} end");
  InstantBackend backend;
  Transcript transcript("/dev/null");
  for (auto _ : state) {
    const MissionOutcome out = run_mission(o, backend, &transcript);
    if (out.status != OutcomeStatus::kCompleted) state.SkipWithError(out.reason.c_str());
  }
  state.counters["per_motion"] =
      benchmark::Counter(static_cast<double>(kMotions) * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_MotionCallTranscript)->Unit(benchmark::kMillisecond);

void BM_MissionSetup(benchmark::State& state) {
  const MissionOptions o = options("local x = 1");
  InstantBackend backend;
  for (auto _ : state) benchmark::DoNotOptimize(run_mission(o, backend));
}
BENCHMARK(BM_MissionSetup)->Unit(benchmark::kMicrosecond);

const std::string kLoop = "local x = 0 for i = 1, 5000000 do x = x + i end";

long long g_counted = 0;
void count_every(lua_State*, lua_Debug*) { ++g_counted; }
void every_1000(lua_State*, lua_Debug*) { ++g_counted; }

/// The loop's VM instruction count, counted one by one.
double loop_instructions() {
  static const double n = [] {
    lua_State* L = luaL_newstate();
    luaL_openlibs(L);
    g_counted = 0;
    lua_sethook(L, count_every, LUA_MASKCOUNT, 1);
    luaL_dostring(L, kLoop.c_str());
    lua_close(L);
    return static_cast<double>(g_counted);
  }();
  return n;
}

void per_1000(benchmark::State& state) {
  state.counters["instructions"] = loop_instructions();
  state.counters["per_1000_instr"] =
      benchmark::Counter(loop_instructions() / 1000.0 * static_cast<double>(state.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_LuaLoopBare(benchmark::State& state) {
  lua_State* L = luaL_newstate();
  luaL_openlibs(L);
  for (auto _ : state) luaL_dostring(L, kLoop.c_str());
  lua_close(L);
  per_1000(state);
}
BENCHMARK(BM_LuaLoopBare)->Unit(benchmark::kMillisecond);

void BM_LuaLoopBareWithCountHook(benchmark::State& state) {
  lua_State* L = luaL_newstate();
  luaL_openlibs(L);
  lua_sethook(L, every_1000, LUA_MASKCOUNT, 1000);
  for (auto _ : state) luaL_dostring(L, kLoop.c_str());
  lua_close(L);
  per_1000(state);
}
BENCHMARK(BM_LuaLoopBareWithCountHook)->Unit(benchmark::kMillisecond);

void BM_LuaLoopInEngine(benchmark::State& state) {
  const MissionOptions o = options(kLoop);
  InstantBackend backend;
  for (auto _ : state) {
    const MissionOutcome out = run_mission(o, backend);
    if (out.status != OutcomeStatus::kCompleted) state.SkipWithError(out.reason.c_str());
  }
  per_1000(state);
}
BENCHMARK(BM_LuaLoopInEngine)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace anguilla::mission

BENCHMARK_MAIN();
