# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
foreach(unit servo_axis drive_object_dictionary simulated_drive simulated_eel simulated_tracker)
  anguilla_add_test(sim_${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_sim anguilla_gait anguilla_can
    anguilla_clock LABELS unit)
endforeach()
