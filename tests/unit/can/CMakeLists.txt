# Targets are <folder>_<unit>_test (as in the other folders), sources <unit>_test.cpp.
foreach(unit frame canopen_frames sdo_frames sdo_client cia402_power_state virtual_can_bus
             master_config cia402_master socket_send_error)
  set(source ${unit}_test.cpp)
  if(unit STREQUAL "frame")
    set(source can_frame_test.cpp)
  endif()
  anguilla_add_test(can_${unit}_test SOURCES ${source} DEPS anguilla_can LABELS unit)
endforeach()
