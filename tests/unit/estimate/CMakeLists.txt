# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
foreach(unit state_estimator state_estimator_fixes)
  anguilla_add_test(estimate_${unit}_test SOURCES ${unit}_test.cpp
    DEPS anguilla_estimate anguilla_sim anguilla_gait Threads::Threads LABELS unit)
endforeach()
