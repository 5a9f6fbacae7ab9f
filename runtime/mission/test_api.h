#pragma once
/// \file
/// The test API of `anguilla test FILE.lua...` (MissionOptions::test_api), read-only:
///   test(name, fn)              registers a test (a test file's top level only); each test
///                               runs in a fresh Lua state on a fresh backend (test_runner.h)
///   expect.near(a, b, tol, what)  passes if |a - b| <= tol; else the test fails here
///   expect.that(cond, what)     passes if cond is truthy
///   expect.truth()              the simulator's true state (backend.truth()), like eel.state()
///   sim.fault{kind=, joint=, at=}  fault injection in the simulated driver; kind is one of
///                               drop-heartbeat, stuck, refuse-sdo, bus-off, corrupt, emcy,
///                               fault; joint 1-based; at = mission time [s] (default now)
///   sim.disturb{current_x=, current_y=, push_x=, push_y=, push_yaw=}  a steady current [m/s]
///                               and/or a one-off push [N s, N m s], world frame
/// A failed expectation raises a Lua error (file:line, the values) and marks the test failed
/// even if a pcall catches it.
///
/// Example (Lua):
///   test("a square closes", function()
///     for _ = 1, 4 do eel.forward{distance = 1}; eel.turn{angle = math.pi / 2} end
///     local s = expect.truth()
///     expect.near(s.x, 0, 0.3, "x back at the start")
///   end)

struct lua_State;

namespace anguilla::mission {

/// Installs test, expect and sim in the sandbox of L. Raises on memory errors.
void install_test_api(lua_State* L);

/// Pushes the registered tests: an array of {name = ..., fn = ...}.
void push_registered_tests(lua_State* L);

}  // namespace anguilla::mission
