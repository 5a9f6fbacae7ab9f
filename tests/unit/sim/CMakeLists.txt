foreach(unit servo_axis drive_object_dictionary simulated_drive simulated_eel)
  anguilla_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_sim LABELS unit)
endforeach()
