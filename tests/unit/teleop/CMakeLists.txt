# Targets are <folder>_<unit>_test, sources <unit>_test.cpp.
foreach(unit velocity_mapping key_decoder teleop_controller teleop_screen)
  anguilla_add_test(teleop_${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_teleop
    LABELS unit)
endforeach()
