# Tests of runtime/mission. The engine runs against ScriptedBackend (tests/support), the
# tests' edge; the example missions also against the library's DryRunBackend.
set(MISSION_TEST_DEFS
  ANGUILLA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
foreach(unit engine motion_args params sandbox budgets pattern_guard transcript control test_runner examples bad_missions)
  anguilla_add_test(mission_${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_mission Threads::Threads)
  target_compile_definitions(mission_${unit}_test PRIVATE ${MISSION_TEST_DEFS})
  # A broken budget shows as a hang; the timeout turns it into a failure.
  set_tests_properties(mission_${unit}_test PROPERTIES TIMEOUT 300)
endforeach()
