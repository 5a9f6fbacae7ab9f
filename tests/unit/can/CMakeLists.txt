foreach(unit can_frame canopen_frames sdo_frames sdo_client cia402_power_state virtual_can_bus
             master_config cia402_master)
  anguilla_add_test(${unit}_test SOURCES ${unit}_test.cpp DEPS anguilla_can LABELS unit)
endforeach()
