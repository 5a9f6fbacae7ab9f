# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
foreach(unit setpoint_timeline body_predictor supervisor cycle_histogram)
  anguilla_add_test(control_${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_control
    LABELS unit)
endforeach()
