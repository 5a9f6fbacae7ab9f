# runtime/mission: the Lua 5.4 mission engine (sandbox, budgets, the eel/mission/log API,
# the coroutine runner, the transcript, parameters, the test API and JUnit reports).
# It drives the robot only through MissionBackend (mission_backend.h).
anguilla_add_library(mission
  SOURCES
    mission_backend.cpp budgets.cpp pattern_guard.cpp lua_values.cpp sandbox.cpp
    require_loader.cpp motion_args.cpp params.cpp transcript.cpp mission_context.cpp
    eel_api.cpp wait_until.cpp mission_api.cpp test_api.cpp mission_types.cpp engine_steps.cpp engine.cpp
    engine_end.cpp test_runner.cpp test_report.cpp
    dry_run_backend.cpp executor_backend.cpp
  DEPS anguilla_model anguilla_control anguilla_sim PkgConfig::LUA nlohmann_json::nlohmann_json fmt::fmt)
