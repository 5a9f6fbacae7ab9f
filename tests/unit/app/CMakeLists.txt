# runtime/app: the command line's shared pieces (the commands themselves are tested end to end
# in tests/integration).
anguilla_add_test(app_cli_common_test SOURCES cli_common_test.cpp DEPS anguilla_app LABELS unit)
# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
foreach(unit step_syntax run_log bus_cli)
  anguilla_add_test(app_${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_app Threads::Threads
    LABELS unit)
endforeach()
